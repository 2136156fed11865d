"""Held parts checked along every motion with the feasibility check's exact penetration test.

A trajectory of a robot that holds a part moves that part through the cell. Before the
trajectory runs, the twin checks the held part, at every instant, against every other part
in the cell that stands still (on a jig, in the product), with the same meshes and the same
test the planner's feasibility check uses (`planning.feasibility`, `planning.sweep`): meshes
welded and cleaned (`planning.mesh_prep.prepare`), shrunk by the design's penetration
tolerance (so faces that touch or slide along each other are free), and a swept-volume test
of a straight translation, which misses nothing however thin an obstacle is.

The motion is cut into straight translations: from one kept sample of the trajectory, the
segment goes on as far as the part, held at the orientation it has there and moved along the
straight line to a later sample, stays within `deviation` [m] of where it really is at every
sample in between (rotation included: the angle times the part's radius). A linear move at a
fixed orientation (every final approach) is one segment, tested exactly. Each segment is
tested by its start pose (surfaces crossing, or one part inside the other) and the swept
volume of its translation (`planning.sweep.swept_soup`, plus a segment query per closed
piece); the last sample's pose is tested too. Segments whose bounding boxes do not meet are
skipped.

Mating parts (a design joint between them) that the feasibility check found overlapping in
the assembled pose by more than the tolerance (`FeasibilityChecker.assembled_overlaps`) may
overlap by that much more only on the final approach: a segment that ends at the held part's
assembled pose (within `at_pose` [m] / `at_angle` [rad]) and runs along the part's insertion
direction (the BOP's `insertion_direction`, else a joint axis, within `direction_angle`
[rad]). Any other penetration is a `PartCollision` naming both parts, the depth and the time.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import fcl
import numpy as np
import trimesh

from abilities.motion_planner.kinematics import DH, UR5E_DH
from fcm.design import Design
from planning.feasibility import FeasibilityChecker
from planning.mesh_prep import shrink
from planning.sweep import (
    SweptPart,
    contains,
    fcl_object,
    overlap_depth,
    segments_cross,
    swept_soup,
)

if TYPE_CHECKING:
    from abilities.sim.services import SimServices


@dataclass(frozen=True)
class PartCheckOptions:
    """`deviation` [m]: how far a segment may stray from the real motion; `at_pose` [m],
    `at_angle` [rad]: a segment ending this close to the assembled pose is a final approach;
    `direction_angle` [rad]: it must run this close to the insertion direction."""

    deviation: float = 5e-4
    at_pose: float = 1e-3
    at_angle: float = 0.0175
    direction_angle: float = 0.035


@dataclass(frozen=True)
class PartHit:
    """`part` (held) penetrates `other` by about `depth` [m] at `after` [s] into the
    trajectory; `last_free` [s] is the last instant found free."""

    part: str
    other: str
    depth: float
    after: float
    last_free: float


class _Solid:
    """One shrunk mesh in a part's local frame [m]: BVH, triangles, one vertex per piece."""

    def __init__(self, mesh: trimesh.Trimesh) -> None:
        self.mesh = mesh
        self.part = SweptPart.of(mesh)  # what the feasibility check's swept-volume tests read
        self.model, self.tri, self.seeds = self.part.model, self.part.tri, self.part.seeds
        self.corners = trimesh.bounds.corners(mesh.bounds)
        self.radius = float(np.max(np.linalg.norm(np.asarray(mesh.vertices), axis=1)))

    def at(self, m: np.ndarray) -> fcl.CollisionObject:
        return fcl.CollisionObject(self.model, fcl.Transform(m[:3, :3], m[:3, 3]))


class PartGeometry:
    """The design's parts ready for motion checks (built once per run, on first use)."""

    def __init__(self, design: Design, design_file: Path) -> None:
        checker = FeasibilityChecker(design, design_file)
        self.tolerance = checker.tolerance_m
        self.design = design
        self._local = {p.id: checker.prepared_mesh(p.id).copy().apply_transform(p.pose.inverse().matrix())
                       for p in design.parts}
        self._solids: dict[tuple[str, float], _Solid] = {}
        self.overlaps = {frozenset((a, b)): d for a, b, d in checker.assembled_overlaps()}
        self.mates = {frozenset(j.parts) for j in design.joints}

    def solid(self, part: str, extra: float = 0.0) -> _Solid:
        key = (part, extra)
        if key not in self._solids:
            self._solids[key] = _Solid(shrink(self._local[part], self.tolerance + extra))
        return self._solids[key]

    def depth(self, a: str, ma: np.ndarray, b: str, mb: np.ndarray) -> float:
        """Thickness [m] of the solid `a` at `ma` and `b` at `mb` share (0 if none)."""
        return overlap_depth(self._local[a].copy().apply_transform(ma), self._local[b].copy().apply_transform(mb), 0.0)


def _meets(s: _Solid, o: _Solid, rel: np.ndarray, w: np.ndarray, length: float) -> bool:
    """Whether `s` (at identity, then translated by `length` along unit `w`, its own frame)
    meets `o` at `rel` (o's pose in s's frame) anywhere on the way, the start included."""
    req = fcl.CollisionRequest()
    if fcl.collide(s.at(np.eye(4)), o.at(rel), req, fcl.CollisionResult()):
        return True
    o_seeds = o.seeds @ rel[:3, :3].T + rel[:3, 3]
    inv = np.linalg.inv(rel)
    s_seeds = s.seeds @ inv[:3, :3].T + inv[:3, 3]
    if contains(s.part, o_seeds) or contains(o.part, s_seeds):
        return True
    if length <= 0:
        return False
    verts, faces = swept_soup(s.part, w, length)
    if len(faces) and fcl.collide(fcl_object(verts, faces), o.at(rel), req, fcl.CollisionResult()):
        return True
    w_in_o = inv[:3, :3] @ w  # s's seeds' paths, in o's frame
    return segments_cross(s.part, o_seeds - length * w, o_seeds) or \
        segments_cross(o.part, s_seeds, s_seeds + length * w_in_o)


def world_box(corners: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned box (lo, hi [m]) of the box `corners` (8 x 3) moved by the pose `m` (4x4)."""
    pts = corners @ m[:3, :3].T + m[:3, 3]
    return pts.min(axis=0), pts.max(axis=0)


def rotation_angle(r: np.ndarray) -> np.ndarray:
    """The angle [rad] of a rotation matrix `r` (3 x 3, or N x 3 x 3: N angles)."""
    return np.arccos(np.clip((np.trace(r, axis1=-2, axis2=-1) - 1) / 2, -1.0, 1.0))


def segments(poses: np.ndarray, radius: float, deviation: float, window: int = 400) -> list[int]:
    """Indices of the kept samples of `poses` (N x 4 x 4): consecutive kept samples bound a
    straight translation at the first one's orientation that stays within `deviation` [m]
    of every sample in between (rotation counted as angle x `radius`), at most `window`
    samples apart (which bounds the work per segment)."""
    n = len(poses)
    keep, i = [0], 0
    while i < n - 1:
        end = min(n, i + 1 + window)
        rel = np.einsum("ji,njk->nik", poses[i, :3, :3], poses[i + 1:end, :3, :3])
        angle = rotation_angle(rel)
        over = np.nonzero(angle * radius > deviation)[0]
        j = i + 1 + (int(over[0]) - 1 if len(over) else end - 2 - i)
        j = max(j, i + 1)
        while j > i + 1:
            p = poses[i:j + 1, :3, 3]
            d = p[-1] - p[0]
            ln = float(np.linalg.norm(d))
            off = p - p[0]
            if ln > 0:
                off = off - np.outer(off @ (d / ln), d / ln)
            turn = np.concatenate([[0.0], angle[:j - i]]) * radius
            if float(np.max(np.linalg.norm(off, axis=1) + turn)) <= deviation:
                break
            j = i + 1 + (j - i - 1) // 2
        keep.append(j)
        i = j
    return keep


def check_motion(geo: PartGeometry, part: str, poses: np.ndarray, times: np.ndarray,
                 others: Mapping[str, np.ndarray], final: tuple[np.ndarray, Sequence[np.ndarray]] | None,
                 options: PartCheckOptions) -> PartHit | None:
    """The first penetration of `part` moving through `poses` (N x 4 x 4, cell frame) at
    `times` [s] into the trajectory, against the parts `others` (id -> 4x4 pose), or None.
    `final`: the part's assembled pose and its allowed insertion directions (unit, cell
    frame), for the final-approach allowance of overlapping mating parts."""
    me = geo.solid(part)
    boxes = {k: world_box(geo.solid(k).corners, m) for k, m in others.items()}
    keep = segments(poses, me.radius, options.deviation)
    for a, b in zip(keep, [*keep[1:], keep[-1]], strict=True):
        m0, m1 = poses[a], poses[b]
        lo0, hi0 = world_box(me.corners, m0)
        lo1, hi1 = world_box(me.corners, m1)
        lo, hi = np.minimum(lo0, lo1) - options.deviation, np.maximum(hi0, hi1) + options.deviation
        step = m0[:3, :3].T @ (m1[:3, 3] - m0[:3, 3])
        length = float(np.linalg.norm(step))
        w = step / length if length > 0 else np.array([0.0, 0.0, 1.0])
        approach = final is not None and _is_final(m0, m1, final, options)
        inv0 = np.linalg.inv(m0)
        for k, mk in others.items():
            blo, bhi = boxes[k]
            if np.any(lo > bhi) or np.any(blo > hi):
                continue
            extra = geo.overlaps.get(frozenset((part, k)), 0.0) if approach and frozenset((part, k)) in geo.mates else 0.0
            if _meets(geo.solid(part, extra), geo.solid(k, extra), inv0 @ mk, w, length):
                return _locate(geo, part, k, poses, times, a, b, mk)
    return None


def _is_final(m0: np.ndarray, m1: np.ndarray, final: tuple[np.ndarray, Sequence[np.ndarray]], o: PartCheckOptions) -> bool:
    goal, dirs = final
    if float(np.linalg.norm(m1[:3, 3] - goal[:3, 3])) > o.at_pose:
        return False
    r = m1[:3, :3].T @ goal[:3, :3]
    if rotation_angle(r) > o.at_angle:
        return False
    d = m1[:3, 3] - m0[:3, 3]
    ln = float(np.linalg.norm(d))
    return ln == 0 or any(float(np.dot(d / ln, u)) >= np.cos(o.direction_angle) for u in dirs)


def _locate(geo: PartGeometry, part: str, other: str, poses: np.ndarray, times: np.ndarray, a: int, b: int,
            mo: np.ndarray) -> PartHit:
    """Time and depth of a hit found in the segment of samples a..b: the first sample in
    contact (shrunk meshes), else the segment's start (the contact lies between samples);
    the deepest overlap of the unshrunk meshes at that sample and up to 24 others of the
    segment."""
    me, it = geo.solid(part), geo.solid(other)
    first = next((i for i in range(a, b + 1) if fcl.collide(me.at(poses[i]), it.at(mo), fcl.CollisionRequest(),
                                                               fcl.CollisionResult())), a)
    idx = sorted({first, *np.linspace(a, b, min(24, b - a + 1)).round().astype(int).tolist()})
    depth = max(geo.depth(part, poses[i], other, mo) for i in idx)
    return PartHit(part, other, depth, float(times[first]), float(times[max(a, first - 1)]))


def dh_fk_many(q: np.ndarray, dh: DH = UR5E_DH) -> np.ndarray:
    """Flange poses (N x 4 x 4) in UR's Base frame of joint vectors `q` (N x 6) [rad]: the
    motion planner's `dh_fk`, vectorised over the samples."""
    q = np.asarray(q, dtype=float)
    out = np.repeat(np.eye(4)[None], len(q), axis=0)
    for i in range(6):
        ct, st = np.cos(q[:, i]), np.sin(q[:, i])
        ca, sa = np.cos(dh.alpha[i]), np.sin(dh.alpha[i])
        m = np.zeros((len(q), 4, 4))
        m[:, 0, 0], m[:, 0, 1], m[:, 0, 2], m[:, 0, 3] = ct, -st * ca, st * sa, dh.a[i] * ct
        m[:, 1, 0], m[:, 1, 1], m[:, 1, 2], m[:, 1, 3] = st, ct * ca, -ct * sa, dh.a[i] * st
        m[:, 2, 1], m[:, 2, 2], m[:, 2, 3], m[:, 3, 3] = sa, ca, dh.d[i], 1.0
        out = out @ m
    return out


def held_part_hit(services: SimServices, robot: str, times: np.ndarray, positions: np.ndarray, t: float) -> PartHit | None:
    """The first penetration of the part `robot` holds, moved by the trajectory (`times` [s]
    from `t`, `positions` N x 6 [rad]), against every part standing still in the cell and
    every part another robot carries at the same simulated time (`carried.py`; checked on
    the relative motion, with no final-approach allowance)."""
    from abilities.sim.carried import (  # carried imports this module
        carried_poses,
        near_box,
        relative,
        step_bound,
    )

    twin = services.twin
    held = [p for p in twin.parts.values() if p.robot == robot]
    if not held:
        return None
    geo = services.part_geometry()
    kin = twin.kin[robot]
    flanges = kin.base @ dh_fk_many(positions)
    others = {pid: twin.part_pose(pid, t).matrix() for pid, p in twin.parts.items() if p.robot is None}
    moving = carried_poses(twin, robot, t + np.asarray(times, dtype=float))
    options = services.options.parts
    for p in held:
        poses = flanges @ p.offset.matrix()
        dirs = [np.asarray(d, dtype=float) for d in services.ctx.insertion_directions(p.id)]
        final = (services.ctx.part_assembly_pose(p.id).matrix(), dirs)
        hit = check_motion(geo, p.id, poses, times, others, final, options)
        if hit is not None:
            return hit
        radius = geo.solid(p.id).radius
        for k, mk in moving.items():
            rel = relative(poses, mk)  # the held part in the carried part's frame
            lo, hi = geo.solid(k).mesh.bounds
            if not near_box(rel, radius, lo, hi, options.deviation + step_bound(rel, radius)).any():
                continue
            hit = check_motion(geo, p.id, rel, times, {k: np.eye(4)}, None, options)
            if hit is not None:
                return hit
    return None
