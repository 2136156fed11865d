"""Where the other robots and the parts they carry are at given simulated times.

A trajectory checked before it runs meets the other robots as they will be while it runs:
each is interpolated along its running motion (`twin.Motion`, linear in time between
samples, held at its ends), or stands at its joints if it does not move. Motions started
later are checked when they start, against this one (the check is symmetric).
"""

from __future__ import annotations

from collections.abc import Collection

import numpy as np

from abilities.sim.part_check import dh_fk_many, rotation_angle
from abilities.sim.twin import TwinState


def joints_at(twin: TwinState, robot: str, times: np.ndarray) -> np.ndarray:
    """Joint vectors (N x 6 [rad]) of `robot` at the simulated `times` [s] (N), without
    changing the twin (`TwinState.joints` retires finished motions)."""
    m = twin.motion.get(robot)
    if m is None:
        return np.repeat(twin.rest[robot][None], len(times), axis=0)
    u = np.asarray(times, dtype=float) - m.start
    return np.column_stack([np.interp(u, m.times, m.positions[:, j]) for j in range(m.positions.shape[1])])


def carried_poses(twin: TwinState, robot: str, times: np.ndarray, exclude: Collection[str] = ()) -> dict[str, np.ndarray]:
    """Part id -> poses (N x 4 x 4, cell frame [m]) at the simulated `times` [s] of every part
    carried by a robot other than `robot` (and not in `exclude`)."""
    out: dict[str, np.ndarray] = {}
    flanges: dict[str, np.ndarray] = {}
    for pid, p in twin.parts.items():
        if p.robot is None or p.robot == robot or pid in exclude:
            continue
        if p.robot not in flanges:
            flanges[p.robot] = twin.kin[p.robot].base @ dh_fk_many(joints_at(twin, p.robot, times))
        out[pid] = flanges[p.robot] @ p.offset.matrix()
    return out


def relative(poses: np.ndarray, others: np.ndarray) -> np.ndarray:
    """`poses` (N x 4 x 4) in the frames `others` (N x 4 x 4): inv(others[i]) @ poses[i]."""
    inv = np.repeat(np.eye(4)[None], len(others), axis=0)
    rt = np.transpose(others[:, :3, :3], (0, 2, 1))
    inv[:, :3, :3] = rt
    inv[:, :3, 3] = -np.einsum("nij,nj->ni", rt, others[:, :3, 3])
    return inv @ poses


def step_bound(poses: np.ndarray, radius: float) -> float:
    """The most a body of `radius` [m] about the origin of `poses` (N x 4 x 4) moves between
    two consecutive samples [m] (translation plus angle x radius)."""
    if len(poses) < 2:
        return 0.0
    dp = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1)
    r = np.einsum("nji,njk->nik", poses[:-1, :3, :3], poses[1:, :3, :3])
    angle = rotation_angle(r)
    return float(np.max(dp + angle * radius))


def near_box(poses: np.ndarray, radius: float, lo: np.ndarray, hi: np.ndarray, margin: float) -> np.ndarray:
    """Mask (N) of the samples of `poses` (N x 4 x 4) whose sphere of `radius` [m] about the
    origin comes within `margin` [m] of the box `lo`..`hi` (the poses' frame) [m]."""
    p = poses[:, :3, 3]
    d = np.linalg.norm(np.maximum(0.0, np.maximum(lo - p, p - hi)), axis=1)
    return d <= radius + margin
