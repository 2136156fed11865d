"""Cartesian linear moves: the TCP interpolated on a straight line (position) and a slerp
(orientation), IK solved on every waypoint from the previous one, with a continuity check.

Waypoints are at most `step` [m] and `PlannerOptions.linear_angle_step` [rad] apart; on each,
the IK solution nearest the previous joint vector is taken and must differ from it by at most
`linear_max_joint_step` [rad] on every joint (a larger jump is a branch switch or a wrist
singularity); every waypoint and the joint segments between them are collision-checked at
`resolution`. The trajectory is one ruckig profile over the waypoints.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from abilities.motion_planner.cache import plan_key
from abilities.motion_planner.errors import Unreachable
from abilities.motion_planner.ik import ik_solutions
from abilities.motion_planner.joint_planner import segment_valid
from abilities.motion_planner.kinematics import JOINT_NAMES
from abilities.motion_planner.state import CellState
from abilities.motion_planner.trajectory import Trajectory, time_parametrize
from fcm.pose import Pose

if TYPE_CHECKING:
    from abilities.motion_planner.planner import MotionPlanner


def tcp_line(start: np.ndarray, goal: np.ndarray, step: float, angle_step: float) -> list[np.ndarray]:
    """4x4 TCP poses from `start` to `goal` (both included), at most `step` [m] and
    `angle_step` [rad] apart."""
    d = float(np.linalg.norm(goal[:3, 3] - start[:3, 3]))
    rots = Rotation.from_matrix(np.stack([start[:3, :3], goal[:3, :3]]))
    ang = float((rots[0].inv() * rots[1]).magnitude())
    n = max(1, math.ceil(d / step), math.ceil(ang / angle_step))
    us = [k / n for k in range(n + 1)]
    rs = Slerp([0.0, 1.0], rots)(us).as_matrix()  # one call for all waypoints
    out = []
    for u, r in zip(us, rs, strict=True):
        m = np.eye(4)
        m[:3, :3] = r
        m[:3, 3] = (1 - u) * start[:3, 3] + u * goal[:3, 3]
        out.append(m)
    return out


def plan_linear(planner: MotionPlanner, state: CellState, robot_id: str, target: Pose, step: float) -> Trajectory:
    """A straight-line TCP trajectory to `target` (cell frame); raises `StartInCollision`, or
    `Unreachable` naming the first waypoint without a continuous, collision-free solution."""
    o = planner.options
    key = plan_key("linear", robot_id, state.robots.get(robot_id, []), (*target.position, *target.quaternion, step),
                   state.world_key(robot_id), o)
    hit = planner.cache.get(key)
    if hit is not None:
        return hit
    if step <= 0:
        raise ValueError(f"linear step must be > 0 m, got {step}")
    q0, world = planner._start(state, robot_id)
    k = planner.kin[robot_id]
    valid = planner._validator(world)
    poses = tcp_line(k.tcp_pose(q0), target.matrix(), step, o.linear_angle_step)
    path = [q0]
    for i, pose in enumerate(poses[1:], start=1):
        sols = ik_solutions(k.flange_target(pose), k.limits, path[-1])
        where = f"waypoint {i}/{len(poses) - 1} of the linear move"
        if not sols:
            raise Unreachable(robot_id, target, f"{where} has no IK solution within the joint limits")
        q = sols[0]
        jump = float(np.max(np.abs(q - path[-1])))
        if jump > o.linear_max_joint_step:
            raise Unreachable(robot_id, target, f"{where} needs a joint jump of {jump:.3f} rad "
                              f"(> {o.linear_max_joint_step} rad: singularity or branch switch)")
        if not segment_valid(valid, path[-1], q, o.resolution, planner._batch_validator(world)):
            n = max(1, math.ceil(float(np.linalg.norm(q - path[-1])) / o.resolution))
            pairs: list[tuple[str, str]] = []
            for j in range(n + 1):
                for p in world.colliding_pairs(path[-1] + (q - path[-1]) * (j / n)):
                    if p not in pairs:
                        pairs.append(p)
            raise Unreachable(robot_id, target, f"{where} is in collision", tuple(pairs))
        path.append(q)
    planner.last_path = np.array(path)
    traj = time_parametrize(robot_id, JOINT_NAMES, np.array(path), o.limits, stop_at_waypoints=False)
    planner.cache.put(key, traj)
    return traj
