"""Geometric feasibility of a join, as the paper checks it.

The moving sub-assembly is translated step by step away from the base, from the assembled
pose, along a candidate direction until the two bounding boxes no longer intersect; at each
step the solid bodies are tested for an intersection of positive volume. A join is feasible
when some direction is free; the moving part then comes in along the opposite of that
sweep, which is what `JoinResult.direction` gives (the insertion direction, unit, assembly
frame). Candidate insertion directions: both senses of the design joints' axes between the
two sub-assemblies first, then -z, +z, -x, +x, -y, +y.

Step: `step_ratio` (0.75, the paper's) times the bounding-box diagonal of the smallest part
of the two sub-assemblies, divided by `substeps`. A step that long can jump over an obstacle
thinner than about one step; `substeps` > 1 trades queries for that risk.

Positive volume: python-fcl's mesh-mesh contacts report no usable penetration depth (faces
that only touch come back as depth-1 contacts), so each mesh is shrunk by `tolerance` along
its vertex normals and the shrunk meshes are tested with `fcl.collide`: faces that touch,
or overlap by less than about `tolerance`, do not collide; anything deeper does. Where the
surfaces do not meet but one bounding box lies inside the other, a point of the inner mesh
is tested for containment in the outer one (watertight meshes only), so a part jumped wholly
inside a solid is caught too. Results are memoised per (moving set, base set, direction).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import fcl
import numpy as np
import trimesh

from fcm.design import Design
from planning.liaison import fcl_model, placed_meshes

AXES: tuple[tuple[str, tuple[float, float, float]], ...] = (
    ("-z", (0.0, 0.0, -1.0)), ("+z", (0.0, 0.0, 1.0)), ("-x", (-1.0, 0.0, 0.0)),
    ("+x", (1.0, 0.0, 0.0)), ("-y", (0.0, -1.0, 0.0)), ("+y", (0.0, 1.0, 0.0)),
)
DEFAULT_TOLERANCE_RATIO = 1e-3
"""Default penetration tolerance: this fraction of the smallest part's bbox diagonal."""
MAX_STEPS = 100_000


@dataclass(frozen=True)
class FeasibilityOptions:
    """How joins are checked.

    step_ratio: step = step_ratio x bbox diagonal of the smallest part (paper: 0.75).
    substeps: each step divided into this many (finer, more queries).
    tolerance: penetration below this [design units] is not a collision; default 0.1 % of
        the smallest part's bbox diagonal.
    joint_axes / axes: which candidate directions to try.
    """

    step_ratio: float = 0.75
    substeps: int = 1
    tolerance: float | None = None
    joint_axes: bool = True
    axes: bool = True


@dataclass(frozen=True)
class JoinResult:
    """Feasibility of joining `moving` onto `base`.

    direction: a free insertion direction of `moving` (unit, assembly frame), or None.
    blocked: one message per blocked direction tried, naming the blocking parts.
    blockers: insertion direction name -> the base parts hit at the first blocked step.
    """

    base: frozenset[str]
    moving: frozenset[str]
    feasible: bool
    direction: tuple[float, float, float] | None
    blocked: list[str] = field(default_factory=list)
    blockers: dict[str, tuple[str, ...]] = field(default_factory=dict)


_RAY = np.array([0.5773502691896258, 0.5773502691896257, 0.5773502691896259]) + np.array([1e-3, -2e-3, 3e-3])


def inside(mesh: trimesh.Trimesh, point: np.ndarray) -> bool:
    """Whether `point` lies inside a watertight `mesh` (parity of one ray's crossings,
    Moller-Trumbore over all triangles with numpy)."""
    tri = np.asarray(mesh.triangles)
    d = _RAY / np.linalg.norm(_RAY)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-18
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = np.asarray(point, dtype=float) - tri[:, 0]
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ d) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hits = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    return bool(np.count_nonzero(hits) % 2)


def _name(d: tuple[float, float, float]) -> str:
    for n, a in AXES:
        if np.allclose(a, d):
            return n
    return "(" + ", ".join(f"{c:.3g}" for c in d) + ")"


class FeasibilityChecker:
    """Checks joins of one design; counts its collision queries.

    queries: fcl.collide calls (one part pair at one pose) plus containment tests.
    poses: poses of a moving set tested against a base set.
    """

    def __init__(self, design: Design, design_file: Path | None = None,
                 options: FeasibilityOptions | None = None, memoise: bool = True) -> None:
        self.design = design
        self.options = options or FeasibilityOptions()
        self.memoise = memoise
        meshes = placed_meshes(design, design_file)
        self._ids = list(meshes)
        self._lo = {i: m.bounds[0].copy() for i, m in meshes.items()}
        self._hi = {i: m.bounds[1].copy() for i, m in meshes.items()}
        self._diag = {i: float(np.linalg.norm(self._hi[i] - self._lo[i])) for i in self._ids}
        ratio_tol = DEFAULT_TOLERANCE_RATIO * min(self._diag.values())
        opt_tol = self.options.tolerance
        self.tolerance_m = ratio_tol if opt_tol is None else float(opt_tol) * design.unit_scale
        self._meshes = meshes
        self._objs = {i: fcl.CollisionObject(fcl_model(self._shrunk(m)), fcl.Transform()) for i, m in meshes.items()}
        self._memo: dict[tuple[frozenset[str], frozenset[str], tuple[float, float, float]], tuple[str, ...]] = {}
        self.queries = 0
        self.poses = 0

    def _shrunk(self, mesh: trimesh.Trimesh) -> trimesh.Trimesh:
        if self.tolerance_m <= 0:
            return mesh
        v = np.asarray(mesh.vertices) - self.tolerance_m * np.asarray(mesh.vertex_normals)
        return trimesh.Trimesh(v, mesh.faces, process=False)

    def directions(self, base: frozenset[str], moving: frozenset[str]) -> list[tuple[float, float, float]]:
        """Candidate insertion directions for a join, joint axes first, duplicates removed."""
        out: list[tuple[float, float, float]] = []
        if self.options.joint_axes:
            for j in self.design.joints:
                a, b = j.parts
                if j.axis is not None and ((a in base and b in moving) or (a in moving and b in base)):
                    x, y, z = (float(c) for c in j.axis)
                    out += [(x + 0.0, y + 0.0, z + 0.0), (-x + 0.0, -y + 0.0, -z + 0.0)]
        if self.options.axes:
            out += [a for _, a in AXES]
        unique: list[tuple[float, float, float]] = []
        for d in out:
            if not any(float(np.dot(d, u)) > 1 - 1e-9 for u in unique):
                unique.append(d)
        return unique

    def step(self, parts: frozenset[str]) -> float:
        """Translation step [m] for a join involving `parts`."""
        return self.options.step_ratio * min(self._diag[p] for p in parts) / max(1, self.options.substeps)

    def sweep(self, base: frozenset[str], moving: frozenset[str], d: tuple[float, float, float]) -> tuple[str, ...]:
        """Base parts hit when `moving` is withdrawn against insertion direction `d` (empty: free)."""
        key = (moving, base, d)
        if self.memoise and key in self._memo:
            return self._memo[key]
        step = self.step(base | moving)
        away = -np.asarray(d, dtype=float)
        blo = np.min([self._lo[p] for p in base], axis=0)
        bhi = np.max([self._hi[p] for p in base], axis=0)
        mlo = np.min([self._lo[p] for p in moving], axis=0)
        mhi = np.max([self._hi[p] for p in moving], axis=0)
        hits: tuple[str, ...] = ()
        for k in range(1, MAX_STEPS):
            t = away * (k * step)
            if np.any(mlo + t > bhi) or np.any(mhi + t < blo):
                break
            hits = self._collide_at(base, moving, t)
            if hits:
                break
        if self.memoise:
            self._memo[key] = hits
        return hits

    def _collide_at(self, base: frozenset[str], moving: frozenset[str], t: np.ndarray) -> tuple[str, ...]:
        self.poses += 1
        hit: set[str] = set()
        req = fcl.CollisionRequest()
        for m in sorted(moving):
            lo, hi = self._lo[m] + t, self._hi[m] + t
            obj = self._objs[m]
            obj.setTranslation(t)
            for b in sorted(base):
                if b in hit or np.any(lo > self._hi[b]) or np.any(hi < self._lo[b]):
                    continue
                self.queries += 1
                if fcl.collide(obj, self._objs[b], req, fcl.CollisionResult()) or self._contained(m, b, t, lo, hi):
                    hit.add(b)
            obj.setTranslation(np.zeros(3))
        order = {p: i for i, p in enumerate(self._ids)}
        return tuple(sorted(hit, key=order.__getitem__))

    def _contained(self, m: str, b: str, t: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
        """One mesh wholly inside the other's solid (surfaces apart, bbox inside bbox)."""
        if np.all(lo >= self._lo[b]) and np.all(hi <= self._hi[b]) and self._meshes[b].is_watertight:
            self.queries += 1
            return inside(self._meshes[b], self._meshes[m].vertices[0] + t)
        if np.all(self._lo[b] >= lo) and np.all(self._hi[b] <= hi) and self._meshes[m].is_watertight:
            self.queries += 1
            return inside(self._meshes[m], self._meshes[b].vertices[0] - t)
        return False

    def check(self, base_parts: frozenset[str] | set[str], moving_parts: frozenset[str] | set[str]) -> JoinResult:
        """Whether `moving_parts` can be joined onto `base_parts` by a straight translation."""
        base, moving = frozenset(base_parts), frozenset(moving_parts)
        blocked: list[str] = []
        blockers: dict[str, tuple[str, ...]] = {}
        mv = "+".join(sorted(moving))
        for d in self.directions(base, moving):
            hits = self.sweep(base, moving, d)
            if not hits:
                return JoinResult(base, moving, True, d, blocked, blockers)
            blockers[_name(d)] = hits
            blocked.append(f"{mv} inserted along {_name(d)}: blocked by {', '.join(hits)}")
        return JoinResult(base, moving, False, None, blocked, blockers)

