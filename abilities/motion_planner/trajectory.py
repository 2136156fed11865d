"""Time parametrization with ruckig, within UR5e joint limits, sampled at the controller rate.

A path (K x 6 joint vectors [rad]) is followed exactly: it is parametrized by its joint-space
arc length s [rad], and ruckig computes a jerk-limited profile s(t) whose limits are the
tightest of the joint limits divided by the path direction's components, so every joint stays
within its velocity, acceleration and jerk limits along a straight segment. Free-space paths
stop at every waypoint (`stop_at_waypoints`: the joint-space path has corners there); a
Cartesian linear move is one profile over its many small segments (its corners are the
small direction changes between IK waypoints).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict
from ruckig import InputParameter, Result, Ruckig
from ruckig import Trajectory as RuckigTrajectory

UR5E_MAX_VELOCITY: tuple[float, ...] = (math.pi,) * 6
"""[rad/s] UR5e technical specification (Universal Robots, e-Series UR5e data sheet): 180 deg/s
on every joint."""
UR5E_MAX_ACCELERATION: tuple[float, ...] = (2.5,) * 6
"""[rad/s^2] No joint acceleration limit is published in UR's data sheet; 2.5 rad/s^2 is the
`drake:acceleration` of every joint in airo-models' UR5e URDF (URScript's movej default is
1.4 rad/s^2)."""
UR5E_MAX_JERK: tuple[float, ...] = (15.0,) * 6
"""[rad/s^3] UR publishes no jerk limit; 15 rad/s^3 is our choice (reaches 2.5 rad/s^2 in
~0.17 s), stated here so it can be tuned."""
UR_CONTROL_RATE = 500.0
"""[Hz] UR e-Series controller (RTDE) cycle: 500 Hz."""


@dataclass(frozen=True)
class TrajectoryLimits:
    """Per-joint limits [rad/s, rad/s^2, rad/s^3], scaled by `scale` (0, 1], and the sample
    rate [Hz]."""

    velocity: tuple[float, ...] = UR5E_MAX_VELOCITY
    acceleration: tuple[float, ...] = UR5E_MAX_ACCELERATION
    jerk: tuple[float, ...] = UR5E_MAX_JERK
    scale: float = 1.0
    rate: float = UR_CONTROL_RATE


class Trajectory(BaseModel):
    """Joint states with times, as the robot controller expects: `times` [s] from 0 at the
    controller rate, `positions` [rad] (N x 6)."""

    model_config = ConfigDict(frozen=True)

    robot: str
    joint_names: tuple[str, ...]
    times: list[float]
    positions: list[list[float]]

    @property
    def duration(self) -> float:
        """[s]"""
        return self.times[-1] if self.times else 0.0

    @property
    def start(self) -> list[float]:
        return self.positions[0]

    @property
    def end(self) -> list[float]:
        return self.positions[-1]

    def array(self) -> np.ndarray:
        """Positions as an (N, 6) array [rad]."""
        return np.asarray(self.positions, dtype=float)


def _profile(length: float, v: float, a: float, j: float) -> RuckigTrajectory:
    inp = InputParameter(1)
    inp.current_position = [0.0]
    inp.target_position = [length]
    inp.max_velocity = [v]
    inp.max_acceleration = [a]
    inp.max_jerk = [j]
    traj = RuckigTrajectory(1)
    res = Ruckig(1).calculate(inp, traj)
    if res not in (Result.Working, Result.Finished):
        raise ValueError(f"ruckig could not parametrize a path of {length:.4f} rad: {res}")
    return traj


def profile_positions(prof: RuckigTrajectory, times: np.ndarray) -> np.ndarray:
    """Positions of a one-degree-of-freedom ruckig profile at `times` [s], all at once: the
    seven constant-jerk phases evaluated with numpy (the same polynomials as ruckig's
    `at_time`); a profile with a braking pre-phase is sampled with `at_time`."""
    pr = prof.profiles[0][0]
    if pr.brake.duration > 0.0:
        return np.array([prof.at_time(float(t))[0][0] for t in times])
    ends = np.cumsum(pr.t)
    starts = ends - np.asarray(pr.t)
    i = np.minimum(np.searchsorted(ends, times, side="right"), 6)
    dt = np.clip(times - starts[i], 0.0, None)
    p, v, a, j = (np.asarray(x)[i] for x in (pr.p[:7], pr.v[:7], pr.a[:7], pr.j))
    return p + dt * (v + dt * (a / 2 + dt * j / 6))


def _scaled_limit(limit: np.ndarray, directions: np.ndarray) -> float:
    """The largest path-parameter rate keeping |direction_i| * rate <= limit_i for all segments."""
    with np.errstate(divide="ignore"):
        return float(np.min(limit / np.maximum(np.abs(directions), 1e-12)))


def _sample_polyline(path: np.ndarray, limits: TrajectoryLimits) -> tuple[np.ndarray, np.ndarray]:
    """(times, positions) following `path` continuously with one ruckig profile."""
    seg = np.diff(path, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    keep = lengths > 1e-12
    if not np.any(keep):
        return np.array([0.0]), path[:1]
    seg, lengths = seg[keep], lengths[keep]
    pts = np.vstack([path[:1], path[1:][keep]])
    dirs = seg / lengths[:, None]
    sc = limits.scale
    v = _scaled_limit(np.asarray(limits.velocity) * sc, dirs)
    a = _scaled_limit(np.asarray(limits.acceleration) * sc, dirs)
    j = _scaled_limit(np.asarray(limits.jerk) * sc, dirs)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    prof = _profile(float(cum[-1]), v, a, j)
    n = max(1, math.ceil(prof.duration * limits.rate))
    times = np.minimum(np.arange(n + 1) / limits.rate, prof.duration)
    s = profile_positions(prof, times)
    s[-1] = cum[-1]
    s = np.clip(s, 0.0, cum[-1])
    q = np.column_stack([np.interp(s, cum, pts[:, i]) for i in range(path.shape[1])])
    q[-1] = pts[-1]
    return times, q


def time_parametrize(robot: str, joint_names: tuple[str, ...], path: np.ndarray,
                     limits: TrajectoryLimits, stop_at_waypoints: bool = True) -> Trajectory:
    """A trajectory through `path` (K x 6) [rad] within `limits`, starting and ending at rest."""
    path = np.asarray(path, dtype=float)
    if stop_at_waypoints:
        chunks = [path[i:i + 2] for i in range(len(path) - 1)] or [path]
    else:
        chunks = [path]
    all_t: list[np.ndarray] = []
    all_q: list[np.ndarray] = []
    t0 = 0.0
    for c in chunks:
        t, q = _sample_polyline(c, limits)
        if all_t:
            t, q = t[1:], q[1:]  # the segment's first sample is the previous one's last
            if len(t) == 0:
                continue
        all_t.append(t + t0)
        all_q.append(q)
        t0 = float(all_t[-1][-1])
    times = np.concatenate(all_t)
    q = np.vstack(all_q)
    return Trajectory.model_construct(robot=robot, joint_names=joint_names, times=times.tolist(), positions=q.tolist())
