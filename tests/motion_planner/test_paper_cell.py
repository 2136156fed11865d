"""The paper's cell (examples/paper_profiles/cell.json): the world builds from it, home is free,
both arms reach the assembly jig, and a pick-retreat-place round with a held profile works."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from abilities.motion_planner import CellState, MotionPlanner, PartState, PlannerOptions
from fcm.loaders import load_cell
from fcm.pose import Pose

CELL = Path(__file__).resolve().parents[2] / "examples" / "paper_profiles" / "cell.json"
DOWN = Pose.from_xyz_rpy(0, 0, 0, math.pi, 0, 0)
"""TCP +z pointing down."""

pytestmark = pytest.mark.skipif(not CELL.exists(), reason=f"{CELL} is not there (the paper cell is written elsewhere)")


@pytest.fixture(scope="module")
def paper() -> tuple[MotionPlanner, CellState]:
    cell = load_cell(CELL)
    return MotionPlanner(cell, PlannerOptions(seed=3)), CellState.at_home(cell)


def test_home_is_collision_free(paper: tuple[MotionPlanner, CellState]) -> None:
    planner, home = paper
    assert planner.check_state(home) == []


@pytest.mark.parametrize("robot", ["ur_left", "ur_right"])
def test_both_arms_reach_the_assembly_jig(paper: tuple[MotionPlanner, CellState], robot: str) -> None:
    planner, home = paper
    jig = planner.cell.jig("assembly_jig")
    target = Pose.translation(*jig.pose.position) * Pose.translation(0, 0, 0.12) * DOWN
    traj = planner.plan(home, robot, target)
    assert planner.fk(robot, traj.end).is_close(target, 1e-6, 1e-6)
    world = planner.world(home, robot)
    assert all(world.is_valid(np.asarray(q)) for q in traj.positions[::4])


def test_carry_a_part_from_its_jig(paper: tuple[MotionPlanner, CellState], cube_mesh: str) -> None:
    planner, home = paper
    jig = planner.cell.jig("jig_b")
    grasp = Pose.translation(*jig.pose.position) * Pose.translation(0, 0, 0.03) * DOWN
    q_grasp = planner.ik("ur_right", grasp, home)[0]
    part = PartState(id="B", mesh=cube_mesh, pose=Pose.translation(*grasp.position), attached_to="gripper", held_in="jig_b")
    picked = home.with_joints("ur_right", q_grasp).model_copy(update={"parts": [part]})
    up = planner.plan_linear(picked, "ur_right", Pose.translation(0, 0, 0.1) * grasp)
    # once out of the jig, the part is carried: it no longer sits in the jig
    lifted_part = part.model_copy(update={"pose": Pose.translation(0, 0, 0.1) * part.pose, "held_in": None})
    lifted = picked.with_joints("ur_right", up.end).model_copy(update={"parts": [lifted_part]})
    over = Pose.translation(*planner.cell.jig("assembly_jig").pose.position) * Pose.translation(0, 0, 0.15) * DOWN
    carry = planner.plan(lifted, "ur_right", over)
    assert planner.fk("ur_right", carry.end).is_close(over, 1e-6, 1e-6)
    world = planner.world(lifted, "ur_right")
    assert "B" in [m.name for m in world.moving]
    assert all(world.is_valid(np.asarray(q)) for q in carry.positions[::4])
