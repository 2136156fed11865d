"""Planning: collision-free paths re-checked densely, exact endpoints, limits, cache, NoPlan."""

from __future__ import annotations

import math
from dataclasses import replace
from itertools import pairwise

import numpy as np
import pytest

from abilities.motion_planner import (
    CellState,
    GoalInCollision,
    MotionPlanner,
    NoPlan,
    PartState,
    PlannerOptions,
    Trajectory,
)
from abilities.motion_planner.trajectory import (
    UR5E_MAX_ACCELERATION,
    UR5E_MAX_VELOCITY,
    UR_CONTROL_RATE,
)
from fcm.cell import Cell
from fcm.pose import Pose

DOWN = Pose.from_xyz_rpy(0, 0, 0, math.pi, 0, 0)
"""TCP +z pointing down."""
DENSE = 0.004
"""[rad] re-check resolution, 5x finer than the planner's."""


def dense_free(planner: MotionPlanner, state: CellState, robot: str, path: np.ndarray) -> bool:
    world = planner.world(state, robot)
    for a, b in pairwise(path):
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / DENSE))
        for k in range(n + 1):
            if not world.is_valid(a + (b - a) * k / n):
                return False
    return True


def check_trajectory(traj: Trajectory, start: list[float], end: list[float]) -> None:
    q = traj.array()
    assert traj.joint_names[0] == "shoulder_pan_joint" and q.shape[1] == 6
    assert np.allclose(q[0], start, atol=1e-12) and np.allclose(q[-1], end, atol=1e-12)
    t = np.asarray(traj.times)
    dt = np.diff(t)
    assert t[0] == 0.0 and math.isclose(traj.duration, t[-1])
    assert np.all(dt > 0) and np.all(dt <= 1 / UR_CONTROL_RATE + 1e-12)
    v = np.diff(q, axis=0) / dt[:, None]
    assert np.all(np.abs(v) <= np.asarray(UR5E_MAX_VELOCITY) * 1.001)
    full = dt[:-1] > 0.999 / UR_CONTROL_RATE  # finite differences on full-length steps
    acc = np.diff(v, axis=0)[full] / dt[:-1][full, None]
    assert np.all(np.abs(acc) <= np.asarray(UR5E_MAX_ACCELERATION) * 1.05)


# jig tops are at z 0.75 (assembly_jig) and 0.79 (jig_a)
TARGETS = {
    "above jig_a": Pose.translation(0.25, 0.3, 0.90) * DOWN,
    "above assembly_jig": Pose.translation(0.0, -0.3, 0.86) * DOWN,
    "far side": Pose.translation(-0.1, 0.35, 1.0) * DOWN,
}


@pytest.mark.parametrize("name", list(TARGETS))
@pytest.mark.parametrize("robot", ["ur_left", "ur_right"])
def test_plan_to_pose(planner: MotionPlanner, home: CellState, robot: str, name: str) -> None:
    target = TARGETS[name]
    traj = planner.plan(home, robot, target)
    check_trajectory(traj, home.robots[robot], traj.end)
    assert planner.fk(robot, traj.end).is_close(target, 1e-6, 1e-6)
    path = planner.last_path
    assert path is not None and dense_free(planner, home, robot, path)
    # every 500 Hz sample is free too
    world = planner.world(home, robot)
    assert all(world.is_valid(np.asarray(q)) for q in traj.positions[::5])


def test_plan_around_an_obstacle(cell: Cell, home: CellState, tmp_path) -> None:
    """A wall between start and goal: the straight segment is blocked, OMPL finds a way."""
    import trimesh

    wall = tmp_path / "wall.stl"
    trimesh.creation.box(extents=(0.02, 0.5, 0.35)).export(wall)
    planner = MotionPlanner(cell, PlannerOptions(seed=3, timeout=5.0))
    robot = "ur_right"
    start = home.with_joints(robot, [0.9, -1.2, 1.5, -1.87, -1.57, 0.0])
    goal = [-0.9, -1.2, 1.5, -1.87, -1.57, 0.0]
    state = start.model_copy(update={"parts": [PartState(id="wall", mesh=str(wall), pose=Pose.translation(0.0, 0.0, 0.95))]})
    world = planner.world(state, robot)
    a, b = np.asarray(start.robots[robot]), np.asarray(goal)
    assert world.is_valid(a) and world.is_valid(b)
    assert not all(world.is_valid(a + (b - a) * k / 50) for k in range(51)), "the wall must block the straight move"
    traj = planner.plan_joints(state, robot, goal)
    check_trajectory(traj, start.robots[robot], goal)
    assert planner.last_path is not None and len(planner.last_path) >= 3
    assert dense_free(planner, state, robot, planner.last_path)


def test_plan_joints_home_and_cache(cell: Cell, home: CellState) -> None:
    planner = MotionPlanner(cell, PlannerOptions(seed=3))
    start = home.with_joints("ur_left", [0.4, -1.2, 1.4, -1.8, -1.57, 0.2])
    t1 = planner.plan_joints(start, "ur_left", list(cell.robot("ur_left").home))
    check_trajectory(t1, start.robots["ur_left"], cell.robot("ur_left").home)
    t2 = planner.plan_joints(start, "ur_left", list(cell.robot("ur_left").home))
    assert t2 is t1 and planner.cache.hits == 1
    # another robot moved: the world changed, so no hit
    moved = start.with_joints("ur_right", [0.3, -1.4, 1.4, -1.57, -1.57, 0.0])
    t3 = planner.plan_joints(moved, "ur_left", list(cell.robot("ur_left").home))
    assert t3 is not t1 and planner.cache.hits == 1 and planner.cache.misses == 2


def test_goal_in_collision(planner: MotionPlanner, home: CellState) -> None:
    with pytest.raises(GoalInCollision) as e:
        planner.plan_joints(home, "ur_right", [0.0, 0.6, 0.0, -1.57, -1.57, 0.0])
    assert any("table" in p for p in e.value.pairs)


def test_no_plan_carries_time_spent(cell: Cell, home: CellState) -> None:
    """A free goal the arm cannot get to: the upper arm points backwards (shoulder lift 3.05
    rad) and from home (-pi/2) every way to it sweeps the upper arm through the table."""
    planner = MotionPlanner(cell, PlannerOptions(seed=3, timeout=0.3))
    goal = [2.42, 3.05, 1.99, -1.55, -1.94, 0.16]
    assert planner.world(home, "ur_right").is_valid(np.asarray(goal))
    with pytest.raises(NoPlan) as e:
        planner.plan_joints(home, "ur_right", goal)
    assert e.value.robot == "ur_right" and e.value.target == tuple(goal)
    assert 0.25 < e.value.time_spent < 1.0
    assert "RRTConnect" in e.value.reason


def test_other_planners_by_option(cell: Cell, home: CellState) -> None:
    planner = MotionPlanner(cell, PlannerOptions(seed=3, planner="RRT", try_direct=False, timeout=5.0))
    goal = [0.9, -1.2, 1.5, -1.87, -1.57, 0.0]
    traj = planner.plan_joints(home, "ur_right", goal)
    check_trajectory(traj, home.robots["ur_right"], goal)
    with pytest.raises(ValueError, match="available"):
        MotionPlanner(cell, replace(planner.options, planner="Nope")).plan_joints(home, "ur_right", goal)
