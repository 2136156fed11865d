"""The twin's state over simulated time: robot motions, where parts and screws are, what is
attached to what. Kinematic only: a robot follows its trajectory exactly (no dynamics, no
tracking error), a held part moves rigidly with the flange, nothing falls or collides.

Robot joints are a function of time: `joints(robot, t)` interpolates the running trajectory
(its `times` [s] from the start time) and holds the last sample afterwards. Forward
kinematics is the motion planner's (UR DH + the tool's TCP), which the MuJoCo scene matches
to 1e-9 m.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from abilities.motion_planner.kinematics import RobotKinematics
from abilities.sim.context import UnknownName
from fcm.cell import Cell
from fcm.pose import Pose


@dataclass
class Motion:
    """`robot` follows `positions` (N x 6 [rad]) at `start + times` [s]."""

    start: float
    times: np.ndarray
    positions: np.ndarray

    @property
    def end(self) -> float:
        return self.start + float(self.times[-1])

    def at(self, t: float) -> np.ndarray:
        """Joint vector [rad] at time `t` (clamped to the motion's span)."""
        u = t - self.start
        if u <= 0.0:
            return self.positions[0].copy()
        if u >= self.times[-1]:
            return self.positions[-1].copy()
        k = int(np.searchsorted(self.times, u, side="right"))
        t0, t1 = self.times[k - 1], self.times[k]
        w = 0.0 if t1 <= t0 else (u - t0) / (t1 - t0)
        return (1 - w) * self.positions[k - 1] + w * self.positions[k]


@dataclass
class PartInstance:
    """A part in the cell: at `pose`, or attached to the flange of `robot` (by `tool`) at
    `offset` (the part in the flange frame); `jig` is the jig it was unloaded into."""

    id: str
    pose: Pose
    jig: str | None = None
    robot: str | None = None
    tool: str | None = None
    offset: Pose = field(default_factory=Pose)


class TwinState:
    """Joints, parts and screws of the cell at any simulated time."""

    def __init__(self, cell: Cell, kin: dict[str, RobotKinematics]) -> None:
        self.cell = cell
        self.kin = kin
        self.rest: dict[str, np.ndarray] = {r.id: np.array(r.home, dtype=float) for r in cell.robots}
        self.motion: dict[str, Motion] = {}
        self.parts: dict[str, PartInstance] = {}
        self.screw_on_bit: dict[str, str] = {}
        """screwdriver tool id -> screw model on its bit."""
        self.screws: dict[str, Pose] = {}
        """fastener id -> pose of its driven screw (the hole pose)."""
        self.moving_time: dict[str, float] = {r.id: 0.0 for r in cell.robots}
        """robot id -> time it has spent moving so far [s] (for the measured KPIs)."""

    # -- robots --------------------------------------------------------------------------
    def robot_id(self, robot: str) -> str:
        if robot not in self.rest:
            raise UnknownName(f"robot '{robot}' does not exist; available: {', '.join(self.rest)}")
        return robot

    def joints(self, robot: str, t: float) -> np.ndarray:
        """Joint vector of `robot` at time `t` [rad]."""
        m = self.motion.get(self.robot_id(robot))
        if m is None:
            return self.rest[robot].copy()
        if t >= m.end:
            self.rest[robot] = m.positions[-1].copy()
            del self.motion[robot]
            return self.rest[robot].copy()
        return m.at(t)

    def busy_until(self, robot: str, t: float) -> float | None:
        """The end time of `robot`'s running motion at `t`, or None if it stands still."""
        self.joints(robot, t)
        m = self.motion.get(robot)
        return None if m is None else m.end

    def start_motion(self, robot: str, t: float, times: np.ndarray, positions: np.ndarray) -> float:
        """`robot` follows the samples from time `t`; returns the end time [s]."""
        self.motion[self.robot_id(robot)] = Motion(t, times, positions)
        self.moving_time[robot] += float(times[-1])
        return self.motion[robot].end

    def stop(self, robot: str, t: float) -> None:
        """Stop `robot` where it is at `t` (a cancelled motion)."""
        self.rest[robot] = self.joints(robot, t)
        m = self.motion.pop(robot, None)
        if m is not None and t < m.end:  # the part of the motion that did not happen
            self.moving_time[robot] -= m.end - t

    def flange(self, robot: str, t: float) -> Pose:
        return Pose.from_matrix(self.kin[robot].flange(self.joints(robot, t)))

    def tcp(self, robot: str, t: float) -> Pose:
        """TCP pose of `robot` in the cell at `t` [m]."""
        return Pose.from_matrix(self.kin[robot].tcp_pose(self.joints(robot, t)))

    # -- parts ---------------------------------------------------------------------------
    def part_pose(self, part: str, t: float) -> Pose:
        """Pose of `part` at `t` [m] (quaternion with w >= 0)."""
        p = self.parts[part]
        pose = p.pose if p.robot is None else self.flange(p.robot, t) * p.offset
        if pose.quaternion[0] < 0:
            pose = Pose(position=pose.position, quaternion=tuple(-c for c in pose.quaternion))
        return pose

    def attach(self, part: str, robot: str, tool: str, t: float) -> None:
        """Attach `part` to `robot`'s flange where it is now."""
        p = self.parts[part]
        pose = self.part_pose(part, t)
        p.robot, p.tool = robot, tool
        p.offset = self.flange(robot, t).inverse() * pose

    def detach(self, part: str, t: float) -> None:
        """Release `part` where it is now."""
        p = self.parts[part]
        p.pose = self.part_pose(part, t)
        p.robot = p.tool = None
        p.offset = Pose()

    def held_by(self, tool: str) -> list[str]:
        return [p.id for p in self.parts.values() if p.tool == tool]

    def part_poses(self, t: float) -> dict[str, Pose]:
        return {pid: self.part_pose(pid, t) for pid in self.parts}
