"""Cartesian linear moves and the time parametrization."""

from __future__ import annotations

import math

import numpy as np
import pytest

from abilities.motion_planner import (
    CellState,
    MotionPlanner,
    PartState,
    StartInCollision,
    TrajectoryLimits,
    Unreachable,
)
from abilities.motion_planner.linear import tcp_line
from abilities.motion_planner.trajectory import _profile, profile_positions, time_parametrize
from fcm.pose import Pose

DOWN = Pose.from_xyz_rpy(0, 0, 0, math.pi, 0, 0)
"""TCP +z pointing down."""


def _at(planner: MotionPlanner, home: CellState, robot: str, pose: Pose) -> CellState:
    sols = planner.ik(robot, pose, home)
    assert sols, "test setup: pose must be reachable"
    return home.with_joints(robot, sols[0])


def test_linear_approach_stays_on_the_line(planner: MotionPlanner, home: CellState) -> None:
    above = Pose.translation(0.0, -0.3, 0.90) * DOWN
    target = Pose.translation(0.0, -0.3, 0.80) * DOWN
    state = _at(planner, home, "ur_right", above)
    traj = planner.plan_linear(state, "ur_right", target)
    assert np.allclose(traj.start, state.robots["ur_right"]) and planner.fk("ur_right", traj.end).is_close(target, 1e-6, 1e-6)
    a, b = np.asarray(above.position), np.asarray(target.position)
    u = (b - a) / np.linalg.norm(b - a)
    for q in traj.positions[::10]:
        p = planner.fk("ur_right", q)
        rel = np.asarray(p.position) - a
        off_line = np.linalg.norm(rel - np.dot(rel, u) * u)
        assert off_line < 1e-3  # TCP within 1 mm of the line
        assert p.distance(target)[1] < 1e-3  # orientation held
    path = planner.last_path
    assert path is not None and np.max(np.abs(np.diff(path, axis=0))) <= planner.options.linear_max_joint_step


def test_linear_rotation_is_interpolated(planner: MotionPlanner, home: CellState) -> None:
    start = Pose.translation(0.1, 0.2, 0.95) * DOWN
    goal = start * Pose.from_xyz_rpy(0, 0, 0, 0, 0, 0.6)
    state = _at(planner, home, "ur_right", start)
    traj = planner.plan_linear(state, "ur_right", goal)
    assert planner.fk("ur_right", traj.end).is_close(goal, 1e-6, 1e-6)
    for q in traj.positions[::20]:
        assert np.linalg.norm(np.asarray(planner.fk("ur_right", q).position) - start.position) < 1e-3


def test_linear_into_the_table_names_waypoint_and_table(planner: MotionPlanner, home: CellState) -> None:
    above = Pose.translation(0.15, 0.0, 0.90) * DOWN
    state = _at(planner, home, "ur_right", above)
    with pytest.raises(Unreachable) as e:
        planner.plan_linear(state, "ur_right", Pose.translation(0.15, 0.0, 0.70) * DOWN)
    assert "waypoint" in e.value.reason and "collision" in e.value.reason
    assert any("table" in p for p in e.value.colliding)


def test_linear_retreat_with_held_part_from_its_jig(planner: MotionPlanner, home: CellState, cube_mesh: str) -> None:
    jig = planner.cell.jig("jig_a")
    cube_pose = Pose.translation(jig.pose.position[0], jig.pose.position[1], jig.pose.position[2] + 0.019)
    state = _at(planner, home, "ur_right", cube_pose * DOWN)
    cube = PartState(id="cube", mesh=cube_mesh, pose=cube_pose, attached_to="gripper", held_in="jig_a")
    picked = state.model_copy(update={"parts": [cube]})
    traj = planner.plan_linear(picked, "ur_right", Pose.translation(*cube_pose.position) * Pose.translation(0, 0, 0.1) * DOWN)
    assert planner.fk("ur_right", traj.end).position[2] == pytest.approx(cube_pose.position[2] + 0.1, abs=1e-6)
    # without the jig as allowed contact, the start is in collision with it
    stuck = state.model_copy(update={"parts": [cube.model_copy(update={"held_in": None})]})
    with pytest.raises(StartInCollision) as e:
        planner.plan_linear(stuck, "ur_right", Pose.translation(*cube_pose.position) * Pose.translation(0, 0, 0.1) * DOWN)
    assert ("cube", "jig_a") in e.value.pairs


def test_linear_through_wrist_singularity_is_refused(planner: MotionPlanner, home: CellState) -> None:
    # the same arm with q5 = +0.1 and -0.1 rad: the TCP line between them crosses q5 = 0,
    # where q4 and q6 would have to turn by ~pi at once
    robot = "ur_right"
    qa, qb = [0.3, -1.2, 1.4, -1.6, 0.1, 0.4], [0.3, -1.2, 1.4, -1.6, -0.1, 0.4]
    target = planner.fk(robot, qb)
    with pytest.raises(Unreachable) as e:
        planner.plan_linear(home.with_joints(robot, qa), robot, target)
    assert "joint jump" in e.value.reason and e.value.target == target


def test_tcp_line_spacing() -> None:
    a, b = np.eye(4), np.eye(4)
    b[:3, 3] = (0.1, 0.0, 0.0)
    poses = tcp_line(a, b, 0.005, 0.05)
    steps = np.linalg.norm(np.diff([p[:3, 3] for p in poses], axis=0), axis=1)
    assert len(poses) == 21 and np.all(steps <= 0.005 + 1e-12)


def test_time_parametrization_limits_and_rate() -> None:
    lim = TrajectoryLimits(scale=0.5)
    path = np.array([[0, 0, 0, 0, 0, 0], [1.0, -0.5, 0.3, 0, 0, 0], [1.0, -0.5, 0.3, 2.0, 0, 0]])
    tr = time_parametrize("r", tuple("abcdef"), path, lim)
    q, t = tr.array(), np.asarray(tr.times)
    v = np.diff(q, axis=0) / np.diff(t)[:, None]
    assert np.max(np.abs(v)) <= 0.5 * math.pi * 1.001
    assert np.max(np.abs(v)) > 0.5 * math.pi * 0.9 or np.max(np.abs(v[:, 3])) > 0.5  # it does move
    # stops at the corner: some sample equals the waypoint
    assert np.min(np.linalg.norm(q - path[1], axis=1)) < 1e-12
    assert len(t) == pytest.approx(tr.duration * lim.rate, abs=3)
    # straight segments are followed exactly: points on the first segment are collinear
    first = q[t <= t[np.argmin(np.linalg.norm(q - path[1], axis=1))]]
    d = path[1] / np.linalg.norm(path[1])
    assert np.allclose(first - np.outer(first @ d, d), 0, atol=1e-12)


@pytest.mark.parametrize(("length", "v"), [(3.0, 3.0), (0.05, 3.0), (2.0, 0.4), (1e-4, 1.0)])
def test_vectorised_profile_sampling_matches_ruckig(length: float, v: float) -> None:
    """`profile_positions` (numpy over the seven jerk phases) equals ruckig's `at_time`."""
    prof = _profile(length, v, 2.5, 15.0)
    times = np.linspace(0.0, prof.duration, 257)
    expected = np.array([prof.at_time(float(t))[0][0] for t in times])
    assert np.allclose(profile_positions(prof, times), expected, atol=1e-12, rtol=0)
