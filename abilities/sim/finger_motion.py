"""The 2F-85's fingers swept through their closing and opening motion (`gripper_close`, `gripper_open`).

The fingers do not jump between openings: each link travels on the linkage's arcs (the pads
stay parallel and go about 12 mm further from the flange closed at 40 mm than fully open).
At `gripper_close` (fully open, `fingers.max_opening`, to the grasp width) and `gripper_open`
(the grasp width to fully open) each finger link is moved through its intermediate openings
and checked with the tool check's machinery (`tool_check._sweep`: straight translations within
`PartCheckOptions.deviation` of the real motion, each tested by its start pose, its swept
volume and segment queries) against the obstacles `tool_check.static_obstacles` gives at the
call's time (every part no robot holds, shrunk by the design's tolerance, and the jigs'
stand-in boxes) and the parts the other robots carry then (`tool_check.carried_hit`). The
grasped (released) part is an obstacle of every link but the inner pads: the pads' stop at
its width is the grasp's contact, checked at the closed opening by `fingers.py`.

Sampling (why nothing is skipped): the link poses are taken on one grid of `finger_joint`
values over [0, `Q_MAX`] (built once), fine enough that no point of any link moves more than
`deviation / 4` between two grid samples (`carried.step_bound`, translation plus angle x the
link's reach from its frame); the motion's samples are its two end openings and the grid
values between them. `part_check.segments` joins samples into straight translations that stay
within `deviation` of every sample (rotation counted), and between two samples a point moves
at most `deviation / 4` (at the default 0.5 mm: 1025 grid values, 0.78 mrad apart; on the
linkage's smooth arcs the path between two samples strays from their chord by under a
micrometre); so every point of the real sweep lies within `1.25 * deviation` (0.625 mm by
default) of the tested sweep, which is exact. A penetration deeper than that
(into a part already shrunk by the tolerance) cannot be skipped, however thin the obstacle.

Time: the twin gives `gripper_close` / `gripper_open` their nominal duration (the registry's,
0.5 s) and moves the pads at a constant speed over it, so a hit's time is the fraction of the
opening travelled; `FingerSweepHit.opening` [m] is the pad gap at the first contact. The depth
[m] is how deep the link would go had the motion gone on: the thickest common solid
(`planning.sweep.overlap_depth`) of its mesh and the unshrunk obstacle over `DEPTH_SAMPLES`
openings from the first contact to the motion's end (for a part another robot carries, the
tool check's depth on the segment where contact starts, `tool_check._locate`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from typing import TYPE_CHECKING

import numpy as np
import trimesh

from abilities.sim.carried import step_bound
from abilities.sim.fingers import (
    PAD_HALF_THICKNESS,
    PADS,
    Q_MAX,
    joint_for_width,
    link_mesh,
    link_poses,
    max_opening,
    mount,
)
from abilities.sim.tool_check import ToolHit, _Link, _sweep, carried_hit, static_obstacles
from fcm.cell import Tool
from planning.sweep import overlap_depth

if TYPE_CHECKING:
    from abilities.sim.services import SimServices


DEPTH_SAMPLES = 96
"""How many openings, from the first contact to the motion's end, the depth is measured at."""


@dataclass(frozen=True)
class FingerSweepHit:
    """A finger link's hit while the gripper closes or opens: `hit` (its `after` [s] into
    the ability) and the pad gap `opening` [m] at the first contact."""

    hit: ToolHit
    opening: float


@cache
def _link(name: str) -> _Link:
    """Finger link `name`'s solid in its own frame (built once)."""
    return _Link(link_mesh(name))


@cache
def _grid(step: float) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """`finger_joint` values (N) over [0, Q_MAX], their openings [m] (N) and each finger
    link's pose at them (N x 4 x 4, URDF base frame), fine enough that no link point moves
    more than `step` [m] between two samples: 65 samples, then the doubling (2n - 1) that a
    point's move, proportional to the spacing, says is needed, doubled again until it holds."""
    n, guess = 65, True
    while True:
        qs = np.linspace(0.0, Q_MAX, n)
        per = [link_poses(float(q)) for q in qs]
        poses = {k: np.stack([p[k] for p in per]) for k in per[0]}
        worst = max(step_bound(m, _link(k).radius) for k, m in poses.items())
        if worst <= step:
            gap = np.linalg.norm(poses[PADS[0]][:, :3, 3] - poses[PADS[1]][:, :3, 3], axis=1)
            return qs, gap - 2 * PAD_HALF_THICKNESS, poses  # = `opening(q)` on each
        times = 2 ** max(1, int(np.ceil(np.log2(worst / step)))) if guess else 2
        n, guess = (n - 1) * times + 1, False


def _samples(w0: float, w1: float, step: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The openings (N, [m]) of a motion from `w0` to `w1` [m] (its ends and the grid between)
    and each link's poses at them (N x 4 x 4, URDF base frame)."""
    qs, widths, poses = _grid(step)
    q0, q1 = joint_for_width(w0), joint_for_width(w1)
    lo, hi = min(q0, q1), max(q0, q1)
    inner = np.flatnonzero((qs > lo) & (qs < hi))
    if q1 < q0:
        inner = inner[::-1]
    ends = [link_poses(q0), link_poses(q1)]
    out = {k: np.concatenate([ends[0][k][None], m[inner], ends[1][k][None]]) for k, m in poses.items()}
    return np.concatenate([[w0], widths[inner], [w1]]), out


def finger_sweep(services: SimServices, robot: str, tool: Tool, part: str, w0: float, w1: float,
                 t: float, duration: float) -> FingerSweepHit | None:
    """The first hit of the 2F-85 `tool`'s finger links on `robot`, its flange standing at
    its pose at `t` [s], moving from opening `w0` to `w1` [m] over `duration` [s] around
    `part` (the part grasped or released; see the module docstring), or None."""
    options = services.options.parts
    w0, w1 = min(w0, max_opening()), min(w1, max_opening())
    widths, poses = _samples(w0, w1, options.deviation / 4)
    travel = abs(w1 - w0)
    times = duration * (np.abs(widths - w0) / travel if travel > 0 else np.zeros(len(widths)))
    base = services.twin.flange(robot, t).matrix() @ mount(tool.tcp.matrix())
    obstacles = static_obstacles(services, t, also=part)
    hits: list[tuple[ToolHit, np.ndarray]] = []
    for name in sorted(poses):
        cell = base @ poses[name]
        links = ((name, _link(name)),)
        mine = {k: o for k, o in obstacles.items() if not (k == part and name in PADS)}
        hit = _sweep(tool.id, links, cell, times, mine, [], options)
        hit = hit or carried_hit(services, robot, tool.id, links, cell, times, t, exclude=(part,))
        if hit is not None:
            hits.append((hit, cell))
    if not hits:
        return None
    first, cell = min(hits, key=lambda h: (h[0].after, -h[0].depth))
    o = obstacles.get(first.other)
    if o is not None:  # standing still: how deep the link would go over the rest of the motion
        first = replace(first, depth=_deepest(first.link, cell, o.mesh.copy().apply_transform(o.pose),
                                              int(np.searchsorted(times, first.after)), first.depth))
    return FingerSweepHit(first, float(np.interp(first.after, times, widths)))


def _deepest(link: str, poses: np.ndarray, other: trimesh.Trimesh, start: int, fallback: float) -> float:
    """The thickest common solid [m] (`planning.sweep.overlap_depth`) of `link`'s mesh at
    `poses[start:]` (at most `DEPTH_SAMPLES` of them, evenly spread, the last included) and
    `other` (unshrunk, placed); `fallback` if none can be computed (a non-manifold mesh)."""
    idx = np.unique(np.linspace(start, len(poses) - 1, min(DEPTH_SAMPLES, len(poses) - start)).round().astype(int))
    mesh = link_mesh(link)
    return max(overlap_depth(mesh.copy().apply_transform(poses[i]), other, 0.0) for i in idx) or fallback
