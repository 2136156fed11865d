"""Geometric feasibility of a join: can the moving side be taken off the base, and how.

A join puts `moving` onto `base`; it is feasible when `moving` can be removed from the
assembled pose to infinity without penetrating `base` (the insertion is that motion
reversed). Candidate motions, in this order: both senses of the axes of the design joints
between the two sides, then -z, +z, -x, +x, -y, +y, all
straight translations; when every one of these is blocked (exact method), the directions of
the contacts' local free cone (`planning.free_cone`: a dovetail at 30 deg, a slanted bore). A
join made by a threaded joint is removed only by unscrewing along the thread's axis (both
senses tried), never by a straight pull. Every candidate is checked and every free one
reported (`JoinResult.free_directions`); `direction` is the first free one.

Two methods (`FeasibilityOptions.method`):
- `exact` (default): each moving part's swept volume along the whole removal is tested at once
  against each base part (`planning.sweep`; `planning.screw` for threads), so no obstacle can
  be jumped, whatever its thickness. Results are memoised per part pair and direction: a
  join's verdict is the union of its part pairs', so every AND edge of a dense graph costs
  only look-ups once its parts' sweeps are known.
- `paper`: the paper's stepwise translation (`planning.feasibility_paper`), wrong on features
  thinner than its step; kept to reproduce the paper.

Penetration below `tolerance` is not a collision: every mesh is shrunk by it along its vertex
normals, after welding and cleaning (`planning.mesh_prep`), so faces that touch, or slide
along each other, are free. Mesh problems found are in `FeasibilityChecker.issues`.
Static obstacles (a jig, the table: `obstacles`) block every moving side and never move.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import trimesh

from fcm.design import Design, Joint
from planning.feasibility_paper import PaperSweeps, inside
from planning.free_cone import SAME_ANGLE, FreeCone
from planning.liaison import placed_meshes
from planning.mesh_prep import MeshIssue, Topology, shrink
from planning.part_shapes import PartShapes
from planning.sweep import SweptPart, overlap, overlap_depth, sampled_hit, sweep_hits

__all__ = ["AXES", "FeasibilityChecker", "FeasibilityOptions", "JoinResult", "inside"]

Vec = tuple[float, float, float]
AXES: tuple[tuple[str, Vec], ...] = (
    ("-z", (0.0, 0.0, -1.0)), ("+z", (0.0, 0.0, 1.0)), ("-x", (-1.0, 0.0, 0.0)),
    ("+x", (1.0, 0.0, 0.0)), ("-y", (0.0, -1.0, 0.0)), ("+y", (0.0, 1.0, 0.0)),
)
DEFAULT_TOLERANCE_RATIO = 1e-3
"""Default penetration tolerance: this fraction of the smallest part's bbox diagonal."""
Method = Literal["exact", "paper"]
CONTACT_GAP_RATIO = 10.0
"""Faces closer than this many tolerances count as contacts for the free cone (by default
1 % of the smallest part's bbox diagonal, the liaison graph's default contact tolerance)."""
SANE_SIZE = (5e-4, 10.0)
"""Bounding-box diagonals [m] outside which a part's size suggests the wrong design units."""


@dataclass(frozen=True)
class FeasibilityOptions:
    """How joins are checked.

    method: "exact" (swept volumes, the default) or "paper" (the paper's stepwise test).
    step_ratio, substeps: the paper method's step = step_ratio x bbox diagonal of the smallest
        part / substeps (paper: 0.75, 1); not used by "exact".
    tolerance: penetration below this [design units] is not a collision; default 0.1 % of
        the smallest part's bbox diagonal.
    joint_axes / axes: which candidate directions to try.
    cone: also try the contacts' free-cone directions (`planning.free_cone`; exact method
        only): faces within `CONTACT_GAP_RATIO` x tolerance count as contacts.
    """

    method: Method = "exact"
    step_ratio: float = 0.75
    substeps: int = 1
    tolerance: float | None = None
    joint_axes: bool = True
    axes: bool = True
    cone: bool = True


@dataclass(frozen=True)
class JoinResult:
    """Feasibility of joining `moving` onto `base`.

    direction: the first free insertion direction of `moving` (unit, assembly frame), or None.
    free_directions: every free insertion direction among the candidates, in candidate order.
    motion: how `direction` is travelled: "translate", or "screw" (a threaded joint: turned
        about that axis while advancing along it).
    blocked: one message per blocked candidate, naming the blocking parts.
    blockers: insertion direction name -> the base (or obstacle) parts hit.
    """

    base: frozenset[str]
    moving: frozenset[str]
    feasible: bool
    direction: Vec | None
    blocked: list[str] = field(default_factory=list)
    blockers: dict[str, tuple[str, ...]] = field(default_factory=dict)
    free_directions: tuple[Vec, ...] = ()
    motion: Literal["translate", "screw"] = "translate"


_AXIS_NAMES = {a: n for n, a in AXES}


def direction_name(d: Vec) -> str:
    """'-z' for an axis direction, else '(x, y, z)'."""
    if d in _AXIS_NAMES:
        return _AXIS_NAMES[d]
    for n, a in AXES:
        if abs(a[0] - d[0]) < 1e-8 and abs(a[1] - d[1]) < 1e-8 and abs(a[2] - d[2]) < 1e-8:
            return n
    return "(" + ", ".join(f"{c:.3g}" for c in d) + ")"


def _members(mask: int, order: list[str]) -> frozenset[str]:
    return frozenset(p for i, p in enumerate(order) if mask >> i & 1)


def _unit(v: Vec) -> Vec:
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return (v[0] / n + 0.0, v[1] / n + 0.0, v[2] / n + 0.0)


class FeasibilityChecker:
    """Checks joins of one design; counts its collision queries.

    obstacles: static meshes [m, assembly frame] (jig, table) that block every moving side.
    queries: narrow-phase tests run (exact: one swept volume against one part; paper: one
        part pair at one pose, plus containment tests). poses: poses tested (paper only).
    issues: mesh problems found while preparing the meshes (file and what is wrong).
    """

    def __init__(self, design: Design, design_file: Path | None = None,
                 options: FeasibilityOptions | None = None, memoise: bool = True,
                 obstacles: dict[str, trimesh.Trimesh] | None = None) -> None:
        self.design = design
        self.options = options or FeasibilityOptions()
        self.memoise = memoise
        self._ids = [p.id for p in design.parts]
        self.issues: list[MeshIssue] = []
        shapes = None if self.options.method == "paper" else PartShapes(design, design_file)
        if shapes is None:
            meshes = placed_meshes(design, design_file)
        else:
            meshes = shapes.meshes
            self.issues += shapes.issues
        self._meshes = meshes
        self._diag = {i: float(np.linalg.norm(m.extents)) for i, m in meshes.items()}
        for p in design.parts:
            size = self._diag[p.id]
            if not SANE_SIZE[0] <= size <= SANE_SIZE[1]:
                self.issues.append(MeshIssue(p.id, p.mesh, f"is {size:.3g} m across (design units '{design.units}'): "
                                                           "check the design's units"))
        opt_tol = self.options.tolerance
        self.tolerance_m = DEFAULT_TOLERANCE_RATIO * min(self._diag.values()) if opt_tol is None \
            else float(opt_tol) * design.unit_scale
        self._obstacles = dict(obstacles or {})
        self._cone = FreeCone(meshes, CONTACT_GAP_RATIO * self.tolerance_m) \
            if self.options.cone and self.options.method == "exact" else None
        every = {**meshes, **self._obstacles}
        self._paper: PaperSweeps | None = None
        self._topo: dict[str, Topology] = {}
        self._parts: dict[str, SweptPart] = {}
        if shapes is None:
            self._paper = PaperSweeps(every, {i: self._shrunk(m) for i, m in every.items()})
        else:  # one shape's offset and BVH serve all its parts (planning.part_shapes)
            self._topo = {**shapes.topo, **{i: Topology(m.faces, len(m.vertices)) for i, m in self._obstacles.items()}}
            for i, m in every.items():
                shrunk, frame = shapes.shrunk(i, self.tolerance_m) if i in shapes.meshes else (self._shrunk(m), None)
                self._parts[i] = SweptPart.of(shrunk, m, self._topo[i], frame)
        self._overlaps: dict[frozenset[str], tuple[SweptPart, SweptPart, float]] = {}
        for i, part in self._parts.items():  # axis-aligned tests need only the triangles near a partner
            partners = [o for k, o in self._parts.items() if k != i]
            part.restrict(np.array([o.lo for o in partners]).reshape(-1, 3), np.array([o.hi for o in partners]).reshape(-1, 3))
        if self._paper is None:
            self._find_overlaps({**meshes, **self._obstacles})
        self._pair: dict[tuple[str, Vec], tuple[str, ...]] = {}
        self._memo: dict[tuple[frozenset[str], frozenset[str], Vec], tuple[str, ...]] = {}
        self._fast: tuple[list[str], dict[str, int], list[tuple[int, int, Joint]], dict[tuple[str, Vec], int]] | None = None
        self._queries = 0

    @property
    def obstacle_ids(self) -> tuple[str, ...]:
        """The static obstacles' names (table, jigs), in the order given."""
        return tuple(self._obstacles)

    @property
    def queries(self) -> int:
        return self._paper.queries if self._paper is not None else self._queries

    @property
    def poses(self) -> int:
        return self._paper.poses if self._paper is not None else 0

    def prepared_mesh(self, part: str) -> trimesh.Trimesh:
        """`part`'s mesh as the checker tests it before shrinking: welded and cleaned
        (`planning.mesh_prep.prepare`; as loaded for the paper method), assembly frame [m]."""
        return self._meshes[part]

    def _shrunk(self, mesh: trimesh.Trimesh, extra: float = 0.0) -> trimesh.Trimesh:
        """`mesh` offset inward by the tolerance plus `extra` [m] (see `planning.mesh_prep.shrink`)."""
        return shrink(mesh, self.tolerance_m + extra)

    def joints_between(self, base: frozenset[str], moving: frozenset[str]) -> list[Joint]:
        """Design joints with one part on each side."""
        return [j for j in self.design.joints
                if (j.parts[0] in base and j.parts[1] in moving) or (j.parts[0] in moving and j.parts[1] in base)]

    def directions(self, base: frozenset[str], moving: frozenset[str], cone: bool = False) -> list[Vec]:
        """Candidate insertion directions for a join, joint axes first, then the coordinate
        axes, then (with `cone`) the free cone's (`cone_directions`), duplicates removed.
        `check` and `feasible_masks` try the cone's only when every axis candidate is blocked."""
        out: list[Vec] = []
        if self.options.joint_axes:
            for j in self.joints_between(base, moving):
                if j.axis is not None:
                    x, y, z = (float(c) for c in j.axis)
                    out += [(x + 0.0, y + 0.0, z + 0.0), (-x + 0.0, -y + 0.0, -z + 0.0)]
        if self.options.axes:
            out += [a for _, a in AXES]
        unique: list[Vec] = []
        for d in out:
            if not any(d[0] * u[0] + d[1] * u[1] + d[2] * u[2] > 1 - 1e-9 for u in unique):
                unique.append(d)
        return unique + (self.cone_directions(base, moving, unique) if cone else [])

    def cone_directions(self, base: frozenset[str], moving: frozenset[str], known: list[Vec]) -> list[Vec]:
        """The join's free-cone candidates (`planning.free_cone`) not within its `SAME_ANGLE`
        of a direction in `known`, as insertion directions; empty for the paper method and for
        a join made by a threaded joint."""
        if self._cone is None or any(j.thread is not None for j in self.joints_between(base, moving)):
            return []  # a threaded join is only ever unscrewed (planning.screw)
        same = math.cos(SAME_ANGLE)
        return [d for d in self._cone.insertions(base, moving)
                if not any(d[0] * u[0] + d[1] * u[1] + d[2] * u[2] > same for u in known)]

    def step(self, parts: frozenset[str]) -> float:
        """The paper method's translation step [m] for a join involving `parts`."""
        return self.options.step_ratio * min(self._diag[p] for p in parts) / max(1, self.options.substeps)

    def _find_overlaps(self, meshes: dict[str, trimesh.Trimesh]) -> None:
        """Pairs whose shrunk meshes already intersect in the assembled pose: each is reported
        and checked with its own overlap depth [m] added to the tolerance (found by bisection
        to 1 % of the depth), so that a removal that only undoes the overlap is free. A pair
        joined by a threaded joint is left out: the two are only ever tested against each
        other by the screw test (`planning.screw`), from the assembled pose on."""
        ids = list(meshes)
        threaded = {frozenset(j.parts) for j in self.design.joints if j.thread is not None}
        for i, a in enumerate(ids):
            for b in ids[i + 1:]:
                if frozenset((a, b)) in threaded:
                    continue  # only ever tested by the screw test, which tests the assembled pose itself
                if not overlap(self._parts[a], self._parts[b]):
                    continue
                limit = 0.25 * min(self._diag.get(a, np.inf), self._diag.get(b, np.inf), *(
                    float(np.linalg.norm(meshes[k].extents)) for k in (a, b)))
                lo, hi = 0.0, limit
                pa, pb = self._shrunk(meshes[a], hi), self._shrunk(meshes[b], hi)
                if overlap(SweptPart.of(pa, meshes[a], self._topo[a]), SweptPart.of(pb, meshes[b], self._topo[b])):
                    depth = hi
                else:
                    while hi - lo > 0.01 * hi:
                        mid = 0.5 * (lo + hi)
                        if overlap(SweptPart.of(self._shrunk(meshes[a], mid), meshes[a], self._topo[a]),
                                   SweptPart.of(self._shrunk(meshes[b], mid), meshes[b], self._topo[b])):
                            lo = mid
                        else:
                            hi = mid
                    depth = hi
                self._overlaps[frozenset((a, b))] = (SweptPart.of(self._shrunk(meshes[a], depth), meshes[a], self._topo[a]),
                                                     SweptPart.of(self._shrunk(meshes[b], depth), meshes[b], self._topo[b]), depth)
                file = next((p.mesh for p in self.design.parts if p.id == a), a)
                self.issues.append(MeshIssue(a, file, f"overlaps part '{b}' by about {overlap_depth(meshes[a], meshes[b], 2 * depth) * 1e3:.3g} mm in the "
                                                      f"assembled pose (more than the tolerance "
                                                      f"{self.tolerance_m * 1e3:.3g} mm); that overlap is tolerated, "
                                                      "any deeper one is a collision"))

    def assembled_overlaps(self) -> list[tuple[str, str, float]]:
        """Pairs (part or obstacle ids) that overlap in the assembled pose by more than the
        tolerance, with the extra inward offset [m] that separates them."""
        out = []
        for key, (_, _, depth) in self._overlaps.items():
            a, b = sorted(key, key=lambda k: (k not in self._parts or k in self._obstacles, k))
            out.append((a, b, depth))
        return out

    def reverify(self, base: frozenset[str], moving: frozenset[str], d: Vec) -> str | None:
        """Re-check a free straight insertion direction `d` with a step-wise test independent
        of the swept volumes: every moving part translated away in steps of 10 tolerances
        against every base part and obstacle. None if nothing is met; else what was met
        (a real collision: the exact test and this one disagree)."""
        if self._paper is not None:
            return None
        away = _unit((-d[0], -d[1], -d[2]))
        step = max(10 * self.tolerance_m, 1e-6)
        others = {k: v for k, v in self._parts.items() if (k in base or k in self._obstacles)
                  and not any(frozenset((k, m)) in self._overlaps for m in moving)}
        for m in sorted(moving):
            hit = sampled_hit(self._parts[m], others, away, step)
            if hit is not None:
                return f"{m} meets {hit[0]} {hit[1] * 1e3:.3g} mm out along {direction_name(away)}"
        return None

    def part_hits(self, part: str, away: Vec) -> tuple[str, ...]:
        """Every other part and obstacle that `part` meets when translated along `away` (exact)."""
        key = (part, away)
        if key not in self._pair or not self.memoise:
            special = {k for k in self._parts if frozenset((part, k)) in self._overlaps and k != part}
            others = {k: v for k, v in self._parts.items() if k != part and k not in special}
            hits, queries = sweep_hits(self._parts[part], others, away)
            hit = set(hits)
            for k in special:
                mine, theirs, _ = self._overlaps[frozenset((part, k))]
                if sorted((part, k))[0] != part:
                    mine, theirs = theirs, mine
                more, n = sweep_hits(mine, {k: theirs}, away)
                hit |= set(more)
                queries += n
            self._pair[key] = tuple(k for k in self._parts if k in hit)
            self._queries += queries
        return self._pair[key]

    def sweep(self, base: frozenset[str], moving: frozenset[str], d: Vec) -> tuple[str, ...]:
        """Base parts and obstacles hit when `moving` is translated away against insertion
        direction `d` (empty: free)."""
        away = _unit((-d[0], -d[1], -d[2]))
        key = (moving, base, away)
        if self.memoise and key in self._memo:
            return self._memo[key]
        against = set(base) | set(self._obstacles)
        if self._paper is not None:
            scene = frozenset(against)
            hits = self._paper.hits(scene, moving, np.asarray(away), self.step(base | moving))
        else:
            hit = {h for m in moving for h in self.part_hits(m, away) if h in against}
            hits = tuple(p for p in [*self._ids, *self._obstacles] if p in hit)
        if self.memoise:
            self._memo[key] = hits
        return hits

    def feasible_masks(self, base: int, moving: int, order: list[str]) -> bool:
        """Whether a join is feasible, for part sets given as bit masks over `order` (part ids):
        the same verdict as `check(...).feasible`, from the per-part sweeps as integer masks,
        without building a result (what a dense AND/OR graph's hundreds of thousands of joins
        need). Threaded joins and the paper method go through `check`."""
        if self._paper is not None or self._fast is None or self._fast[0] != order:
            if self._paper is not None:
                return self.check(_members(base, order), _members(moving, order)).feasible
            bit = {p: 1 << i for i, p in enumerate(order)}
            joints = [(bit[j.parts[0]], bit[j.parts[1]], j) for j in self.design.joints]
            self._fast = (order, bit, joints, {})
        _, bit, joints, blk = self._fast
        between = [j for a, b, j in joints if (a & base and b & moving) or (a & moving and b & base)]
        if any(j.thread is not None for j in between):
            return self.check(_members(base, order), _members(moving, order)).feasible
        cands: list[Vec] = []
        if self.options.joint_axes:
            for j in between:
                if j.axis is not None:
                    cands += [_unit(tuple(-c for c in j.axis)), _unit(tuple(j.axis))]  # type: ignore[arg-type]
        if self.options.axes:
            cands += [tuple(-c + 0.0 for c in a) for _, a in AXES]  # type: ignore[misc]
        movers = _members(moving, order)
        for away in cands:
            acc = 0
            for m in movers:
                key = (m, away)
                if key not in blk:
                    hits = self.part_hits(m, away)
                    blk[key] = sum(bit[h] for h in hits if h in bit) | (-1 if any(h in self._obstacles for h in hits) else 0)
                acc |= blk[key]
                if acc & base:
                    break
            if not acc & base:
                return True
        if self._cone is not None:  # every axis blocked: the cone's directions decide
            known = [_unit(tuple(-c for c in a)) for a in cands]  # type: ignore[arg-type]
            cone = self.cone_directions(_members(base, order), movers, known)
            return any(not self.sweep(_members(base, order), movers, d) for d in cone)
        return False

    def check(self, base_parts: frozenset[str] | set[str], moving_parts: frozenset[str] | set[str]) -> JoinResult:
        """Whether `moving_parts` can be joined onto `base_parts`, and every way it can."""
        base, moving = frozenset(base_parts), frozenset(moving_parts)
        mv = "+".join(sorted(moving))
        threads = [j for j in self.joints_between(base, moving) if j.thread is not None]
        if threads and self._paper is None:
            from planning.screw import check_screw

            return check_screw(self, base, moving, threads)
        blocked: list[str] = []
        blockers: dict[str, tuple[str, ...]] = {}
        free: list[Vec] = []
        axes = self.directions(base, moving)
        for d in axes:
            hits = self.sweep(base, moving, d)
            if not hits:
                free.append(d)
                if self._paper is not None:
                    break
                continue
            blockers[direction_name(d)] = hits
            blocked.append(f"{mv} inserted along {direction_name(d)}: blocked by {', '.join(hits)}")
        if not free:  # every axis blocked: the free cone's directions (exact method) are tried
            for d in self.cone_directions(base, moving, axes):
                hits = self.sweep(base, moving, d)
                if not hits:
                    free.append(d)
                    continue
                blockers[direction_name(d)] = hits
                blocked.append(f"{mv} inserted along {direction_name(d)}: blocked by {', '.join(hits)}")
        return JoinResult(base, moving, bool(free), free[0] if free else None, blocked, blockers, tuple(free))
