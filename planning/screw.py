"""Joins made by a threaded joint: removed only by unscrewing, checked without steps.

A nut on a bolt (or a bolt in a tapped hole) comes off only by the screw motion about the
thread's axis, never by a straight pull, whatever the meshes model of the thread: so a join
that a threaded joint makes has the two senses of the thread axis as its only candidates, and
its motion is "screw".

The screw motion is checked exactly against everything but the thread itself. Over one turn
or more, a part turning about an axis while advancing along it sweeps the solid of revolution
of its own radial profile; so each moving part is replaced by its revolution hull (a stack of
coaxial annuli that contains every position the part takes while it turns; `revolution_hull`)
and that hull is swept straight along the axis with the exact translation test
(`planning.sweep`). The thread's partner part is checked outside the thread's major diameter
only: inside it the declared thread is the contact. The cut is made on the hull, not on the
partner: the moving part's profile is cut to radii beyond that diameter before it is revolved
(`clipped_hull`), which is exact because a translation along the axis maps the cylinder onto
itself (the sweep of the hull less the cylinder is the sweep of the hull, less the cylinder),
and that hull is tested against the partner's own shrunk triangles that reach out as far as
the hull comes in (`outside_part`; the others lie inside the cylinder). So a nut leaves a bolt
towards its free end and not through its head, a washer or clamp in the way blocks it, and a
nut held by a part placed over it is trapped. What this cannot see is a thread that is modelled wrongly (pitches that do not
match): that is the design's declaration to make.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import manifold3d as mf
import numpy as np
import trimesh

from fcm.design import Joint
from planning.sweep import SweptPart, sweep_hits

if TYPE_CHECKING:
    from planning.feasibility import FeasibilityChecker, JoinResult

Vec = tuple[float, float, float]
_SEGMENTS = 96
_MAX_SLABS = 512
_SAME_R = 1e-6
"""Radii [m] within this of each other make consecutive slabs one annulus (the hull still contains
the part: the merged annulus spans both)."""


def _frame(axis: np.ndarray) -> np.ndarray:
    """A rotation whose third column is `axis` (unit)."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, axis)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(axis, x), axis])


def _solid(mesh: trimesh.Trimesh) -> mf.Manifold:
    return mf.Manifold(mf.Mesh(vert_properties=np.asarray(mesh.vertices, dtype=np.float32),
                               tri_verts=np.asarray(mesh.faces, dtype=np.uint32)))


def _mesh(solid: mf.Manifold) -> trimesh.Trimesh:
    out = solid.to_mesh()
    return trimesh.Trimesh(np.asarray(out.vert_properties)[:, :3], np.asarray(out.tri_verts), process=True)


def radial(mesh: trimesh.Trimesh, origin: np.ndarray, axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each vertex's axial coordinate and distance from the axis [m]."""
    rel = np.asarray(mesh.vertices) - origin
    z = rel @ axis
    r = np.linalg.norm(rel - np.outer(z, axis), axis=1)
    return z, r


def _profile(mesh: trimesh.Trimesh, origin: np.ndarray, axis: np.ndarray) -> list[tuple[float, float, float, float]]:
    """The annuli (z0, z1, r0, r1) [m] of `revolution_hull`, in order along the axis."""
    z, r = radial(mesh, origin, axis)
    faces = np.asarray(mesh.faces)
    fz_lo, fz_hi = z[faces].min(axis=1), z[faces].max(axis=1)
    edge = np.linalg.norm(np.asarray(mesh.vertices)[faces] - np.asarray(mesh.vertices)[faces].mean(axis=1, keepdims=True), axis=2).max(axis=1)
    fr_hi = r[faces].max(axis=1) / np.cos(np.pi / _SEGMENTS)
    fr_lo = np.maximum(r[faces].min(axis=1) - edge, 0.0)
    levels = np.unique(np.round(z, 9))
    if len(levels) > _MAX_SLABS + 1:  # merge slabs (each merged one spans its parts: still contains them)
        levels = np.unique(np.concatenate([levels[:: max(1, len(levels) // _MAX_SLABS)], levels[-1:]]))
    # slab k = [levels[k], levels[k + 1]] holds the faces with fz_lo <= levels[k + 1] and fz_hi >= levels[k]
    slabs = len(levels) - 1
    first = np.maximum(np.searchsorted(levels, fz_lo, "left") - 1, 0)
    last = np.minimum(np.searchsorted(levels, fz_hi, "right") - 1, slabs - 1)
    span = np.maximum(last - first + 1, 0)
    face = np.repeat(np.arange(len(faces)), span)
    slab = first[face] + np.arange(len(face)) - np.repeat(np.cumsum(span) - span, span)
    lo, hi = np.full(max(slabs, 0), np.inf), np.full(max(slabs, 0), -np.inf)
    np.minimum.at(lo, slab, fr_lo[face])
    np.maximum.at(hi, slab, fr_hi[face])
    used = np.bincount(slab, minlength=max(slabs, 0)) > 0
    rows: list[tuple[float, float, float, float]] = []
    for k in np.flatnonzero(used):
        a, b, r0, r1 = float(levels[k]), float(levels[k + 1]), float(lo[k]), float(hi[k])
        if rows and rows[-1][1] == a and abs(rows[-1][2] - r0) <= _SAME_R and abs(rows[-1][3] - r1) <= _SAME_R:
            rows[-1] = (rows[-1][0], b, min(rows[-1][2], r0), max(rows[-1][3], r1))  # one annulus
        else:
            rows.append((a, b, r0, r1))
    return rows


def _revolve(runs: list[list[tuple[float, float, float, float]]], origin: np.ndarray, axis: np.ndarray) -> trimesh.Trimesh:
    """The solid of revolution about the axis of each run of annuli (one closed profile per
    run, revolved once as a 96-gon circumscribing its radii), in the assembly frame [m]."""
    contours = []
    for rows in runs:
        outer = [(r1, z) for a, b, _, r1 in rows for z in (a, b)]
        inner = [(r0, z) for a, b, r0, _ in reversed(rows) for z in (b, a)]
        contours.append(np.array(outer + inner, dtype=float))
    if not contours:
        return trimesh.Trimesh()
    fill = getattr(mf, "FillRule", None)  # manifold3d 4 dropped it: Positive is then the only rule
    profile = mf.CrossSection(contours, fill.Positive) if fill is not None else mf.CrossSection(contours)
    out = _mesh(mf.Manifold.revolve(profile, _SEGMENTS))
    out.apply_transform(np.block([[_frame(axis), origin[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]]))
    return out


def revolution_hull(mesh: trimesh.Trimesh, origin: np.ndarray, axis: np.ndarray) -> trimesh.Trimesh:
    """A solid of revolution about the axis that contains `mesh` turned by any angle [m].

    Between consecutive vertex heights along the axis, the hull is the annulus from the
    smallest to the largest distance from the axis of the triangles that reach that slab
    (a triangle's largest distance from a line is at a vertex; its smallest is bounded below
    by 0 where it spans the axis, else by its nearest vertex less its size), revolved once
    (manifold3d); more than 512 slabs are merged into wider ones. Its circle is a 96-gon
    circumscribing the true radius, so the hull contains the part.
    """
    rows = _profile(mesh, origin, axis)
    return _revolve([rows] if rows else [], origin, axis)


def clip_rows(rows: list[tuple[float, float, float, float]], radius: float) -> list[list[tuple[float, float, float, float]]]:
    """The annuli (z0, z1, r0, r1) [m] of a profile cut to radii >= `radius` [m], those wholly
    inside it dropped, in runs of consecutive kept annuli (one closed profile each)."""
    runs: list[list[tuple[float, float, float, float]]] = [[]]
    for a, b, r0, r1 in rows:
        if r1 <= radius:
            runs.append([])  # the run is broken: its next annulus starts a new profile
            continue
        runs[-1].append((a, b, max(r0, radius), r1))
    return [r for r in runs if r]


def clipped_hull(mesh: trimesh.Trimesh, origin: np.ndarray, axis: np.ndarray, radius: float) -> trimesh.Trimesh:
    """`revolution_hull` less the infinite cylinder of `radius` [m] about the axis (`clip_rows`).
    Translating along the axis maps the cylinder onto itself, so this hull swept along the axis
    is the full hull's sweep less the cylinder: testing it against a part is testing the full
    hull against that part outside the cylinder."""
    return _revolve(clip_rows(_profile(mesh, origin, axis), radius), origin, axis)


def axis_distance(tri: np.ndarray, origin: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Each triangle's smallest distance [m] from the axis line (n x 3 x 3 -> n): the distance
    from the axis point to the triangle projected onto a plane across the axis (0 where the
    projection holds it), so every point of the triangle is at least that far out. A triangle
    that projects onto a segment through the axis point's line counts as holding it (0: a
    lower bound still)."""
    frame = _frame(axis)
    p = (tri - origin) @ frame[:, :2]  # n x 3 x 2: coordinates across the axis
    a, b, c = p[:, 0], p[:, 1], p[:, 2]

    def cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    s1, s2, s3 = cross(b - a, -a), cross(c - b, -b), cross(a - c, -c)
    holds = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))

    def seg(u: np.ndarray, v: np.ndarray) -> np.ndarray:  # distance from 0 to segment u-v
        d = v - u
        t = np.clip(-np.einsum("ij,ij->i", u, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0.0, 1.0)
        return np.linalg.norm(u + t[:, None] * d, axis=1)

    return np.where(holds, 0.0, np.minimum(np.minimum(seg(a, b), seg(b, c)), seg(c, a)))


def outside_part(part: SweptPart, origin: np.ndarray, axis: np.ndarray, radius: float) -> SweptPart | None:
    """The triangles of `part` that reach out to `radius` [m] from the axis or beyond, as a
    part of its own (None: none do). A triangle whose vertices are all nearer lies wholly
    inside the cylinder of that radius (a convex solid), and so does every closed piece of
    `part` made only of such triangles: what lies outside the cylinder meets only the kept
    triangles, and a closed piece wholly outside it is kept whole (its one-vertex segment
    test, `planning.sweep`, still sees it)."""
    rel = part.vertices - origin
    r = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
    keep = r[part.faces].max(axis=1) >= radius
    if not np.any(keep):
        return None
    faces = part.faces[keep]
    used, inverse = np.unique(faces, return_inverse=True)
    return SweptPart.of(trimesh.Trimesh(part.vertices[used], inverse.reshape(-1, 3), process=False))


def major_radius(checker: FeasibilityChecker, joint: Joint, origin: np.ndarray, axis: np.ndarray) -> float:
    """The thread's major radius [m]: from the joint's `diameter`, else the largest distance
    from the axis of the inner (male) part's vertices within the other part's axial span."""
    assert joint.thread is not None
    if joint.thread.diameter is not None:
        return 0.5 * float(joint.thread.diameter)
    a, b = (checker._meshes[p] for p in joint.parts)
    (za, ra), (zb, rb) = radial(a, origin, axis), radial(b, origin, axis)
    zm, rm, other_z = (za, ra, zb) if ra.min() < rb.min() else (zb, rb, za)
    span = (zm >= other_z.min()) & (zm <= other_z.max())
    return float(rm[span].max() if np.any(span) else rm.max())


def check_screw(checker: FeasibilityChecker, base: frozenset[str], moving: frozenset[str],
                threads: list[Joint]) -> JoinResult:
    """The join `moving` onto `base` made by threaded joint(s) `threads` (see module doc)."""
    from planning.feasibility import JoinResult, direction_name

    mv = "+".join(sorted(moving))
    j = threads[0]
    assert j.axis is not None and j.origin is not None
    axis = np.asarray(j.axis, dtype=float)
    origin = np.asarray(j.origin, dtype=float)
    coaxial = all(t.axis is not None and t.origin is not None and abs(abs(float(np.dot(t.axis, axis))) - 1) < 1e-6
                  and np.linalg.norm(np.cross(np.asarray(t.origin) - origin, axis)) < 1e-6 for t in threads)
    if not coaxial:
        why = f"{mv}: threaded joints {', '.join(t.id for t in threads)} are not coaxial: cannot be unscrewed together"
        return JoinResult(base, moving, False, None, [why], {}, (), "screw")
    partners = {p for t in threads for p in t.parts if p in base}
    cut = max(major_radius(checker, t, origin, axis) for t in threads) * (1 + 1e-3) + checker.tolerance_m
    order = [b for b in [*checker._ids, *checker._obstacles] if b not in moving and (b in base or b in checker._obstacles)]
    rest = {b: checker._parts[b] for b in order if b not in partners}
    # the full hull against everything but the thread's partners; against those, the hull
    # less the cylinder of the thread's major radius (inside it the thread is the contact)
    hulls: list[tuple[SweptPart, dict[str, SweptPart]]] = []
    clipped: list[SweptPart] = []
    for m in sorted(moving):
        rows = _profile(checker._meshes[m], origin, axis)
        if rest and rows:
            hull = _revolve([rows], origin, axis)
            hulls.append((SweptPart.of(checker._shrunk(hull), hull), rest))
        outer = _revolve(clip_rows(rows, cut), origin, axis)
        if len(outer.faces):
            clipped.append(SweptPart.of(checker._shrunk(outer), outer))
    if clipped:  # every point of the clipped hulls is at least `near` from the axis
        near = min(float(axis_distance(c.tri, origin, axis).min()) for c in clipped) * (1 - 1e-9)  # past rounding
        outside = {b: o for b in order if b in partners and (o := outside_part(checker._parts[b], origin, axis, near)) is not None}
        hulls += [(c, outside) for c in clipped if outside]
    blocked: list[str] = []
    blockers: dict[str, tuple[str, ...]] = {}
    free: list[Vec] = []
    for sense in (1.0, -1.0):
        d = tuple(float(c) * sense + 0.0 for c in axis)
        hit: set[str] = set()
        for swept, against in hulls:
            found, n = sweep_hits(swept, against, tuple(-c for c in d), start=True)  # type: ignore[arg-type]
            checker._queries += n
            hit |= set(found)
        if hit:
            names = tuple(p for p in order if p in hit)
            blockers[direction_name(d)] = names  # type: ignore[arg-type]
            blocked.append(f"{mv} screwed in along {direction_name(d)}: blocked by {', '.join(names)}")  # type: ignore[arg-type]
        else:
            free.append(d)  # type: ignore[arg-type]
    others = [direction_name(d) for d in checker.directions(base, moving)]
    blocked.append(f"{mv} is held by thread {', '.join(t.id for t in threads)}: no straight pull "
                   f"({', '.join(n for n in others if n not in blockers)}) frees it")
    return JoinResult(base, moving, bool(free), free[0] if free else None, blocked, blockers, tuple(free), "screw")
