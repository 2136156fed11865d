"""The collision world: built from the cell state, named pairs, allowed contacts, typed failures."""

from __future__ import annotations

import math

import numpy as np
import pytest

from abilities.motion_planner import (
    CellState,
    MotionPlanner,
    PartState,
    StartInCollision,
    Unreachable,
)
from fcm.pose import Pose

DOWN = Pose.from_xyz_rpy(0, 0, 0, math.pi, 0, 0)
"""TCP +z pointing down."""


def test_home_is_free(planner: MotionPlanner, home: CellState) -> None:
    assert planner.check_state(home) == []


@pytest.mark.parametrize("with_parts", [False, True])
def test_coal_and_fcl_broad_phase_agree_with_naive_check(planner: MotionPlanner, home: CellState, cube_mesh: str,
                                                         with_parts: bool) -> None:
    """The coal check (`is_valid`), python-fcl's broad phase (`is_valid_fcl`) and python-fcl's
    all-pairs loop give the same answer, also with a held part and a part on the table."""
    state = home
    if with_parts:
        flange = planner.kin["ur_right"].flange(home.robots["ur_right"])
        held = PartState(id="held", mesh=cube_mesh, pose=Pose.from_matrix(flange) * Pose.translation(0, 0, 0.17),
                         attached_to="gripper")
        loose = PartState(id="loose", mesh=cube_mesh, pose=Pose.translation(0.3, -0.1, 0.79))
        state = home.model_copy(update={"parts": [held, loose]})
    world = planner.world(state, "ur_right")
    rng = np.random.default_rng(5)
    answers, hits = [], set()
    for q in rng.uniform(-math.pi, math.pi, (300, 6)):
        fast, fcl_bp, naive = world.is_valid(q), world.is_valid_fcl(q), world.is_valid_naive(q)
        pairs = world.colliding_pairs(q)
        assert fast == fcl_bp == naive == (pairs == []), pairs
        answers.append(fast)
        hits.update(n for p in pairs for n in p)
    assert 0 < sum(answers) < len(answers)  # both outcomes exercised
    if with_parts:
        assert "held" in hits  # the held part's placement is exercised


def test_arm_into_table_names_the_table(planner: MotionPlanner, home: CellState) -> None:
    # shoulder lift pointing the upper arm down into the table
    state = home.with_joints("ur_right", [0.0, 0.6, 0.0, -1.57, -1.57, 0.0])
    pairs = planner.check_state(state)
    assert ("ur_right/upper_arm_link", "table") in pairs or ("ur_right/forearm_link", "table") in pairs
    with pytest.raises(StartInCollision) as e:
        planner.plan_joints(state, "ur_right", list(planner.cell.robot("ur_right").home))
    assert e.value.robot == "ur_right"
    assert any("table" in p for p in e.value.pairs)


def test_two_robots_colliding_are_named(planner: MotionPlanner, home: CellState) -> None:
    # both arms stretched horizontally towards each other (bases 1 m apart, reach 0.9 m)
    reach = [0.0, -0.2, 0.0, -1.37, -1.57, 0.0]
    state = home.with_joints("ur_left", reach).with_joints("ur_right", reach)
    pairs = planner.check_state(state)
    assert any(a.startswith("ur_left/") or a == "screwdriver" for a, _ in pairs)
    assert any(("ur_right/" in a + b) or ("gripper" in (a, b)) for a, b in pairs)
    with pytest.raises(StartInCollision):
        planner.plan_joints(state, "ur_left", list(planner.cell.robot("ur_left").home))


def test_target_out_of_reach(planner: MotionPlanner, home: CellState) -> None:
    target = Pose.translation(-0.5, 0.0, 2.2) * DOWN
    with pytest.raises(Unreachable) as e:
        planner.plan(home, "ur_right", target)
    assert e.value.robot == "ur_right" and e.value.target == target
    assert "out of reach" in e.value.reason
    assert e.value.colliding == ()


def test_target_inside_table(planner: MotionPlanner, home: CellState) -> None:
    target = Pose.translation(0.2, 0.1, 0.70) * DOWN  # 5 cm under the table top
    with pytest.raises(Unreachable) as e:
        planner.plan(home, "ur_right", target)
    assert "in collision" in e.value.reason
    assert any("table" in p for p in e.value.colliding)
    assert "ur_right" in str(e.value) and "table" in str(e.value)


def test_part_on_table_blocks_and_moves_with_gripper(planner: MotionPlanner, home: CellState, cube_mesh: str) -> None:
    # a cube in the gripper's body (7 cm from the flange; the TCP, between the open fingers,
    # is at 15 cm): the world sees it
    inside = planner.fk("ur_right", home.robots["ur_right"]) * Pose.translation(0, 0, -0.08)
    cube = PartState(id="cube", mesh=cube_mesh, pose=inside)
    state = home.model_copy(update={"parts": [cube]})
    assert ("gripper", "cube") in planner.check_state(state)
    # attached to the gripper it is an allowed contact and rides with the flange
    held = state.model_copy(update={"parts": [cube.model_copy(update={"attached_to": "gripper"})]})
    assert planner.check_state(held) == []
    world = planner.world(held, "ur_right")
    body = next(m for m in world.moving if m.name == "cube")
    q = np.array([0.5, -1.3, 1.2, -1.4, -1.57, 0.3])
    world.set_q(q)
    got = body.obj.getTranslation()
    expected = planner.fk("ur_right", q.tolist()) * Pose.translation(0, 0, -0.08)
    assert np.allclose(got, expected.position, atol=1e-9)


def test_held_part_may_touch_the_jig_it_leaves(planner: MotionPlanner, home: CellState, cube_mesh: str) -> None:
    jig = planner.cell.jig("jig_a")
    cube_pose = Pose.translation(jig.pose.position[0], jig.pose.position[1], jig.pose.position[2] + 0.019)
    sols = planner.ik("ur_right", cube_pose * DOWN, home)
    assert sols
    base = home.with_joints("ur_right", sols[0])
    cube = PartState(id="cube", mesh=cube_mesh, pose=cube_pose, attached_to="gripper")
    touching = base.model_copy(update={"parts": [cube]})
    assert ("cube", "jig_a") in planner.world(touching, "ur_right").colliding_pairs(np.asarray(sols[0]))
    leaving = base.model_copy(update={"parts": [cube.model_copy(update={"held_in": "jig_a"})]})
    assert planner.check_state(leaving) == []


def test_allowed_contacts_from_state(planner: MotionPlanner, home: CellState, cube_mesh: str) -> None:
    inside = planner.fk("ur_right", home.robots["ur_right"]) * Pose.translation(0, 0, -0.08)
    cube = PartState(id="cube", mesh=cube_mesh, pose=inside)
    state = home.model_copy(update={"parts": [cube]})
    assert planner.check_state(state) == [("gripper", "cube")]
    allowed = state.model_copy(update={"allowed_contacts": [("cube", "gripper")]})
    assert planner.check_state(allowed) == []


def test_bad_attachment_is_named(planner: MotionPlanner, home: CellState, cube_mesh: str) -> None:
    state = home.model_copy(update={"parts": [PartState(id="cube", mesh=cube_mesh, attached_to="nobody")]})
    with pytest.raises(KeyError, match="nobody"):
        planner.check_state(state)


def test_missing_robot_joints_are_named(planner: MotionPlanner) -> None:
    with pytest.raises(KeyError, match="ur_left"):
        planner.check_state(CellState(robots={"ur_right": [0.0] * 6}))


def test_world_key_changes_with_world_not_with_moving_robot(home: CellState, cube_mesh: str) -> None:
    moved = home.with_joints("ur_right", [0.1] * 6)
    assert moved.world_key("ur_right") == home.world_key("ur_right")
    assert moved.world_key("ur_left") != home.world_key("ur_left")
    with_part = home.model_copy(update={"parts": [PartState(id="c", mesh=cube_mesh)]})
    assert with_part.world_key("ur_right") != home.world_key("ur_right")


def test_coal_check_leaves_openmp_thread_count_alone(planner: MotionPlanner, home: CellState) -> None:
    """pinocchio's batch collision sets OpenMP's process-wide thread count; ours restores it."""
    import ctypes
    import ctypes.util

    name = ctypes.util.find_library("gomp")
    if name is None:
        pytest.skip("libgomp not found: nothing to restore")
    gomp = ctypes.CDLL(name)
    gomp.omp_set_num_threads(3)
    world = planner.world(home, "ur_right")
    world.is_valid(np.asarray(home.robots["ur_right"]))
    world.states_valid(np.tile(np.asarray(home.robots["ur_right"]), (4, 1)))
    assert gomp.omp_get_max_threads() == 3


def test_moved_robot_world_equals_a_fresh_one(planner: MotionPlanner, home: CellState, cube_mesh: str) -> None:
    """A world whose other robot (and the part it carries) is moved in place (`move_robot`)
    answers like one built from the state with those joints, one state at a time and in
    batches (row by row and through the pool), and names the same colliding pairs."""
    rng = np.random.default_rng(11)
    flange = planner.kin["ur_left"].flange(home.robots["ur_left"])
    offset = Pose.translation(0, 0, 0.25)
    carried = PartState(id="carried", mesh=cube_mesh, pose=Pose.from_matrix(flange) * offset, attached_to="screwdriver")
    loose = PartState(id="loose", mesh=cube_mesh, pose=Pose.translation(0.0, 0.0, 0.79))
    start = home.model_copy(update={"parts": [carried, loose]})
    moved = planner.world(start, "ur_right", cached=False)
    qs = rng.uniform(-math.pi, math.pi, (400, 6))
    for _ in range(3):
        q_left = (np.asarray(home.robots["ur_left"]) + rng.uniform(-0.6, 0.6, 6)).tolist()
        pose = Pose.from_matrix(planner.kin["ur_left"].flange(q_left)) * offset
        state = start.with_joints("ur_left", q_left).model_copy(
            update={"parts": [carried.model_copy(update={"pose": pose}), loose]})
        fresh = planner.world(state, "ur_right", cached=False)
        moved.move_robot("ur_left", q_left, {"carried": pose.matrix()})
        for rows in (qs[:50], qs[50:]):  # row by row, then (past the pool threshold) in one call
            expected = next((i for i, q in enumerate(rows) if not fresh.is_valid(q)), None)
            assert moved.coal.first_invalid(rows) == expected
        single = [moved.is_valid(q) for q in qs]
        assert single == [fresh.is_valid(q) for q in qs]
        assert 0 < sum(single) < len(qs)
        for q in qs[:40]:
            assert moved.colliding_pairs(q) == fresh.colliding_pairs(q)
    with pytest.raises(KeyError, match="ur_right"):
        moved.move_robot("ur_right", home.robots["ur_right"], {})
