"""The twin's state over simulated time: robot motions, where parts and screws are, what is
attached to what. Kinematic only: a robot follows its trajectory exactly (no dynamics, no
tracking error), a held part moves rigidly with the flange, nothing falls or collides.

Robot joints are a function of time: `joints(robot, t)` interpolates the running trajectory
(its `times` [s] from the start time) and holds the last sample afterwards. Forward
kinematics is the motion planner's (UR DH + the tool's TCP), which the MuJoCo scene matches
to 1e-9 m.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import ValidationError

from abilities.motion_planner.kinematics import RobotKinematics
from abilities.sim.context import UnknownName
from fcm.cell import Cell
from fcm.pose import Pose
from vm.backend import StateMismatch

if TYPE_CHECKING:
    from abilities.sim.grasp_part import Release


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
        self.finger_width: dict[str, float] = {}
        """gripper tool id -> width [m] its fingers closed to at the last grasp."""
        self.released: dict[str, Release] = {}
        """robot id -> `grasp_part.Release`: the part its gripper let go of last and the flange
        pose then (the tool check's grasp part on the retreat; not saved by `save`)."""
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

    # -- saving and restoring (plvm --resume) --------------------------------------------
    def save(self, t: float) -> dict[str, Any]:
        """The twin at time `t` as a compact JSON-serialisable dict (no trajectories):
        `robots` (id → `joints` [rad] and `moving_time` [s]; a running motion is saved
        where the robot is at `t`, as if stopped there, its moving time counted up to `t`),
        `parts` (id → `pose` [x, y, z, qw, qx, qy, qz] [m], `jig`, and when attached
        `robot`, `tool`, `offset`), `screws` (fastener id → pose), `screw_on_bit`
        (screwdriver id → screw model) and `finger_width` (gripper id → the opening [m] it
        closed to on the part it holds). Does not change the twin."""
        robots: dict[str, Any] = {}
        for r in self.rest:
            m = self.motion.get(r)
            q = self.rest[r] if m is None else m.at(t)
            moved = self.moving_time[r] - (max(0.0, m.end - t) if m is not None else 0.0)
            robots[r] = {"joints": [float(x) for x in q], "moving_time": moved}
        parts: dict[str, Any] = {}
        for p in self.parts.values():
            d: dict[str, Any] = {"pose": _flat(p.pose), "jig": p.jig}
            if p.robot is not None:
                d.update(robot=p.robot, tool=p.tool, offset=_flat(p.offset))
            parts[p.id] = d
        return {"robots": robots, "parts": parts, "screws": {f: _flat(q) for f, q in self.screws.items()},
                "screw_on_bit": dict(self.screw_on_bit),
                "finger_width": {g: float(w) for g, w in self.finger_width.items()}}

    def restore(self, state: Mapping[str, Any], part_ids: Collection[str], fastener_ids: Collection[str]) -> None:
        """Replace the twin by `state` (from `save`); robots stand still at their saved joints.

        Raises `StateMismatch` before changing anything if `state` is malformed or does not
        fit this cell (robot ids differ; a tool, jig or robot it names is not in the cell) or
        the design (`part_ids`, `fastener_ids`)."""
        try:
            robots = {str(r): (np.asarray(v["joints"], dtype=float), float(v["moving_time"]))
                      for r, v in state["robots"].items()}
            parts = {str(pid): PartInstance(str(pid), pose_from_list(v["pose"]), v.get("jig"), v.get("robot"), v.get("tool"),
                                            pose_from_list(v["offset"]) if v.get("robot") is not None else Pose())
                     for pid, v in state["parts"].items()}
            screws = {str(f): pose_from_list(q) for f, q in state["screws"].items()}
            bits = {str(k): str(v) for k, v in state["screw_on_bit"].items()}
            widths = {str(g): _width(w) for g, w in state.get("finger_width", {}).items()}
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise StateMismatch(f"malformed sim state ({type(e).__name__}: {e})") from None
        cell = self.cell
        if set(robots) != set(self.rest):
            raise StateMismatch(f"robots differ: saved {', '.join(sorted(robots)) or 'none'}; "
                                f"cell '{cell.name}' has {', '.join(sorted(self.rest))}")
        for r, (q, _) in robots.items():
            if q.shape != (6,) or not np.all(np.isfinite(q)):
                raise StateMismatch(f"robot '{r}': joints must be 6 finite numbers [rad], got shape {list(q.shape)}")
        tools, jigs = {t.id for t in cell.tools}, {j.id for j in cell.jigs}
        for p in parts.values():
            if p.id not in part_ids:
                raise StateMismatch(f"part '{p.id}' is not in the design (parts: {', '.join(sorted(part_ids))})")
            if p.jig is not None and p.jig not in jigs:
                raise StateMismatch(f"part '{p.id}': jig '{p.jig}' is not in cell '{cell.name}'")
            if p.robot is not None and (p.robot not in robots or p.tool not in tools):
                raise StateMismatch(f"part '{p.id}': attached to robot '{p.robot}' by tool '{p.tool}', "
                                    f"not both in cell '{cell.name}'")
        for f in screws:
            if f not in fastener_ids:
                raise StateMismatch(f"screw of fastener '{f}': the fastener is not in the design")
        for tool in bits:
            if tool not in tools:
                raise StateMismatch(f"screw on the bit of '{tool}': the tool is not in cell '{cell.name}'")
        holding = {p.tool for p in parts.values() if p.robot is not None}
        for tool in widths:
            if tool not in holding:
                raise StateMismatch(f"finger width of gripper '{tool}': the gripper holds no part in the saved state")
        self.rest = {r: q for r, (q, _) in robots.items()}
        self.moving_time = {r: m for r, (_, m) in robots.items()}
        self.motion = {}
        self.parts, self.screws, self.screw_on_bit = parts, screws, bits
        self.finger_width = widths
        self.released = {}


def _width(v: Any) -> float:
    """A saved finger opening [m]: a finite number >= 0 (a ValueError otherwise)."""
    if isinstance(v, bool) or not isinstance(v, int | float) or not 0.0 <= float(v) < float("inf"):
        raise ValueError(f"a finger width must be a number of metres >= 0, got {v!r}")
    return float(v)


def _flat(p: Pose) -> list[float]:
    return [*map(float, p.position), *map(float, p.quaternion)]


def pose_from_list(v: Any) -> Pose:
    """`[x, y, z, qw, qx, qy, qz]` (as `save` writes it) as a Pose; raises a one-line
    ValueError if it is not one."""
    if not isinstance(v, list) or len(v) != 7:
        raise ValueError(f"a pose must be [x, y, z, qw, qx, qy, qz], got {v!r}")
    try:
        return Pose(position=tuple(v[:3]), quaternion=tuple(v[3:]))
    except ValidationError as e:
        raise ValueError(f"pose {v!r}: " + "; ".join(str(err["msg"]) for err in e.errors())) from None
