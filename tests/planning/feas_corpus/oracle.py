"""Independent ground truth for join feasibility (does not use planning/feasibility.py).

A join (base parts, moving parts) along a candidate insertion direction d is decided by
withdrawing the moving side along -d in fixed steps `h` (at most a third of the thinnest
feature of the case, see make_corpus.CASES) and measuring at each step the exact
intersection volume of every moving part with every base part (manifold3d booleans on the
real meshes, vertices welded within 1 um). A pose is blocked when a pair's overlap exceeds
the same pair's overlap in the assembled pose by more than `threshold` (default 0.01 mm^3 =
1e-11 m^3). Justification, measured per case (ground_truth.json: `noise_max_mm3`, the
largest excess in any sweep that ended free, and `blocked_min_mm3`, the smallest excess that
blocked): every threshold in [noise, blocked) gives the same verdicts, and across the corpus
noise <= 2e-3 mm^3 (1.9e-3 from coincident faces sliding at 30 deg, float32 STL vertices;
7e-6 from the tessellated helix of the nut's screw motion, below 1e-12 for faces sliding
along an axis) while blocked >= 0.32 mm^3 (the nut's first straight step). The sweep of a pair runs over every step at
which the two translated bounding boxes overlap; the pair verdicts are exact per join
because the moving side moves rigidly: the join is blocked along d iff some pair is, and
every pair overlap lies inside the join's own sweep (until the moving side's bounding box
has cleared the base's).

Threaded joints (`thread` = {"pitch" [m], "hand"} on a design joint with `axis` and
`origin`): the removal screw motion is the rotation by theta about `axis` through `origin`
with the translation theta / (2 pi) x pitch along `axis` (right hand: positive theta with
positive translation; left hand: the opposite). It is swept with the rotation step chosen
so that no point within reach of the other part (its radius about the axis bounded over the
axial range in play) moves by more than h per step.

Candidate insertion directions of a join: both senses of the axes of the design joints
between the two sides, then -z, +z, -x, +x, -y, +y, duplicates removed (first kept); and any
further directions a caller asks about (`join(..., extra=...)`: the checker's free-cone
proposals, judged here by the same sweep of exact overlap volumes).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import manifold3d as mf
import numpy as np
import trimesh

Vec = tuple[float, float, float]
AXES: tuple[Vec, ...] = ((0.0, 0.0, -1.0), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 1.0, 0.0))
MM = {"m": 1000.0, "cm": 10.0, "mm": 1.0}
"""Millimetres per design unit; the oracle works in mm (volumes in mm^3)."""


class OracleError(Exception):
    """A mesh the oracle cannot turn into a closed solid."""


def _quat_matrix(q: list[float]) -> np.ndarray:
    w, x, y, z = (float(c) for c in q)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@dataclass
class Body:
    """One placed part [mm]."""

    id: str
    solid: mf.Manifold
    vertices: np.ndarray
    faces: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


def load_body(path: Path, part: dict[str, Any], mm_per_unit: float) -> Body:
    mesh = trimesh.load(str(path), force="mesh", process=True)
    if not isinstance(mesh, trimesh.Trimesh):
        raise OracleError(f"{path}: part '{part['id']}' does not load as a triangle mesh")
    pose = part.get("pose") or {}
    rot = _quat_matrix(pose.get("quaternion", [1.0, 0.0, 0.0, 0.0]))
    pos = np.asarray(pose.get("position", [0.0, 0.0, 0.0]), dtype=float) * 1000.0
    v = np.asarray(mesh.vertices, dtype=np.float64) * mm_per_unit @ rot.T + pos
    welded = trimesh.Trimesh(v, np.asarray(mesh.faces), process=True)
    welded.merge_vertices(digits_vertex=3)
    welded.update_faces(welded.nondegenerate_faces())
    solid = mf.Manifold(mf.Mesh(np.asarray(welded.vertices, dtype=np.float32), np.asarray(welded.faces, dtype=np.uint32)))
    if solid.status() != mf.Error.NoError:
        raise OracleError(f"{path}: part '{part['id']}' is not a closed manifold after welding ({solid.status()})")
    verts = np.asarray(welded.vertices, dtype=float)
    return Body(part["id"], solid, verts, np.asarray(welded.faces), verts.min(axis=0), verts.max(axis=0))


def _rigid(rot: np.ndarray, t: np.ndarray) -> list[list[float]]:
    return [[*rot[i].tolist(), float(t[i])] for i in range(3)]


def _axis_rotation(a: np.ndarray, theta: float) -> np.ndarray:
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(theta) * k + (1 - math.cos(theta)) * (k @ k)


class Oracle:
    """Ground truth of one design file (see the module docstring); `step` [m], `threshold` [m^3]."""

    def __init__(self, design_file: Path, step: float, threshold: float = 1e-11) -> None:
        self.file = Path(design_file)
        self.raw = json.loads(self.file.read_text(encoding="utf-8"))
        scale = MM[self.raw.get("units", "m")]
        self.bodies = {p["id"]: load_body(self.file.parent / p["mesh"], p, scale) for p in self.raw["parts"]}
        self.joints: list[dict[str, Any]] = list(self.raw.get("joints", []))
        self.h = step * 1000.0
        self.th = threshold * 1e9
        self.booleans = 0
        self.noise = 0.0
        """Largest overlap excess [mm^3] over the assembled pose in any sweep that ended free."""
        self.margin = math.inf
        """Smallest overlap excess [mm^3] that blocked: every threshold in [noise, margin)
        gives the same verdicts."""
        self._excess = 0.0
        self._base: dict[tuple[str, str], float] = {}
        self._pair: dict[tuple[Any, ...], bool] = {}

    # -- candidates --------------------------------------------------------------------
    def _between(self, base: frozenset[str], moving: frozenset[str]) -> list[dict[str, Any]]:
        return [j for j in self.joints if (j["parts"][0] in base and j["parts"][1] in moving)
                or (j["parts"][0] in moving and j["parts"][1] in base)]

    def candidates(self, base: frozenset[str], moving: frozenset[str]) -> list[Vec]:
        out: list[Vec] = []
        for j in self._between(base, moving):
            if j.get("axis") is not None:
                a = np.asarray(j["axis"], dtype=float)
                x, y, z = (float(c) for c in a / np.linalg.norm(a))
                out += [(x + 0.0, y + 0.0, z + 0.0), (-x + 0.0, -y + 0.0, -z + 0.0)]
        out += list(AXES)
        unique: list[Vec] = []
        for d in out:
            if not any(float(np.dot(d, u)) > 1 - 1e-9 for u in unique):
                unique.append(d)
        return unique

    # -- pair sweeps -------------------------------------------------------------------
    def _overlap(self, m: str, b: str, moved: mf.Manifold) -> float:
        self.booleans += 1
        return float((moved ^ self.bodies[b].solid).volume())

    def _blocked(self, v: float, base: float) -> bool:
        """Whether overlap v [mm^3] blocks, against the assembled overlap `base`; records the
        smallest excess that blocked (`margin`) and, per sweep, the largest that did not."""
        excess = v - base
        if excess > self.th:
            self.margin = min(self.margin, excess)
            return True
        self._excess = max(self._excess, excess)
        return False

    def _free_sweep_done(self) -> None:
        """A pair sweep ended free: its largest excess is noise (`noise`)."""
        self.noise = max(self.noise, self._excess)

    def assembled_overlap(self, m: str, b: str) -> float:
        """Overlap volume of parts m and b as assembled [mm^3]."""
        key = (min(m, b), max(m, b))
        if key not in self._base:
            self._base[key] = self._overlap(m, b, self.bodies[m].solid)
        return self._base[key]

    def pair_free(self, m: str, b: str, u: Vec) -> bool:
        """Whether part m withdrawn along unit `u` from its assembled pose never overlaps b."""
        if m > b:
            return self.pair_free(b, m, (-u[0] + 0.0, -u[1] + 0.0, -u[2] + 0.0))
        key = ("t", m, b, tuple(round(c, 9) for c in u))
        if key not in self._pair:
            self._pair[key] = self._sweep(m, b, np.asarray(u, dtype=float))
        return self._pair[key]

    def _sweep(self, m: str, b: str, u: np.ndarray) -> bool:
        bm, bb = self.bodies[m], self.bodies[b]
        s0, s1 = 0.0, math.inf
        for i in range(3):
            # need lo_m + s u <= hi_b and hi_m + s u >= lo_b
            if abs(u[i]) < 1e-12:
                if bm.lo[i] > bb.hi[i] or bm.hi[i] < bb.lo[i]:
                    return True
                continue
            a, c = (bb.hi[i] - bm.lo[i]) / u[i], (bb.lo[i] - bm.hi[i]) / u[i]
            s0, s1 = max(s0, min(a, c)), min(s1, max(a, c))
        if s1 < s0:
            return True
        base = self.assembled_overlap(m, b)
        self._excess = 0.0
        for k in range(max(1, math.ceil(s0 / self.h)), math.floor(s1 / self.h) + 1):
            if self._blocked(self._overlap(m, b, bm.solid.translate(tuple(u * k * self.h))), base):
                return False
        self._free_sweep_done()
        return True

    def _radius(self, body: Body, a: np.ndarray, o: np.ndarray, lo: float, hi: float) -> float:
        """Largest distance from the axis of the body's surface within axial range [lo, hi]."""
        rel = body.vertices - o
        ax = rel @ a
        r = np.linalg.norm(rel - np.outer(ax, a), axis=1)
        fa, fr = ax[body.faces], r[body.faces]
        sel = (fa.max(axis=1) >= lo) & (fa.min(axis=1) <= hi)
        return float(fr[sel].max()) if np.any(sel) else 0.0

    def pair_screw_free(self, m: str, b: str, axis: Vec, origin: Vec, pitch_mm: float, sign: float) -> bool:
        """Whether m, moved by the screw motion about `axis` through `origin` [mm] that
        advances along sign x axis (theta = sign x s x 2 pi / pitch_mm, pitch_mm signed by
        hand: > 0 right), never overlaps b."""
        if m > b:  # the relative motion of b seen from m: the inverse screw, same hand
            return self.pair_screw_free(b, m, axis, origin, pitch_mm, -sign)
        key = ("s", m, b, axis, origin, pitch_mm, sign)
        if key in self._pair:
            return self._pair[key]
        a, o = np.asarray(axis, dtype=float), np.asarray(origin, dtype=float)
        bm, bb = self.bodies[m], self.bodies[b]
        pm, pb = (bm.vertices - o) @ a, (bb.vertices - o) @ a
        r_m = self._radius(bm, a, o, -math.inf, math.inf)
        lead = abs(pitch_mm) / (2 * math.pi)
        base = self.assembled_overlap(m, b)
        s = 0.0
        free = True
        self._excess = 0.0
        while True:
            lo, hi = pm.min() + sign * s, pm.max() + sign * s
            if lo > pb.max() or hi < pb.min():
                break
            r = max(1e-6, min(r_m, self._radius(bb, a, o, lo - self.h, hi + self.h)))
            s += lead * self.h / math.sqrt(r * r + lead * lead)
            theta = sign * s / lead * (1.0 if pitch_mm > 0 else -1.0)
            rot = _axis_rotation(a, theta)
            t = o - rot @ o + a * (sign * s)
            if self._blocked(self._overlap(m, b, bm.solid.transform(_rigid(rot, t))), base):
                free = False
                break
        if free:
            self._free_sweep_done()
        self._pair[key] = free
        return free

    # -- joins -------------------------------------------------------------------------
    def join(self, base: frozenset[str], moving: frozenset[str], screw_motion: bool = True,
             extra: list[Vec] | tuple[Vec, ...] = ()) -> dict[str, Any]:
        """Verdict of joining `moving` onto `base`: candidates, the free insertion directions
        by straight translation (`free`) and by screw motion (`screw`; not swept without
        `screw_motion`), `feasible`. `extra`: more insertion directions (unit) to judge by
        straight translation, whoever proposes them (the free-cone candidates): the free ones
        are `cone_free`, and count for `feasible`."""
        cands = self.candidates(base, moving)
        pairs = [(m, b) for m in sorted(moving) for b in sorted(base)]
        free = [d for d in cands if all(self.pair_free(m, b, (-d[0] + 0.0, -d[1] + 0.0, -d[2] + 0.0)) for m, b in pairs)]
        screw: list[Vec] = []
        for j in self._between(base, moving) if screw_motion else []:
            th = j.get("thread")
            if not th or j.get("axis") is None:
                continue
            a = np.asarray(j["axis"], dtype=float)
            a = a / np.linalg.norm(a)
            o = tuple(float(c) * 1000.0 for c in j.get("origin") or (0.0, 0.0, 0.0))
            pitch = float(th["pitch"]) * 1000.0 * (1.0 if th.get("hand", "right") == "right" else -1.0)
            for d in cands:
                along = float(np.dot(d, a))
                if abs(abs(along) - 1.0) > 1e-9 or d in screw:
                    continue
                sign = -1.0 if along > 0 else 1.0  # removal goes along -d
                ax = tuple(float(c) for c in a)
                if all(self.pair_screw_free(m, b, ax, o, pitch, sign) for m, b in pairs):  # type: ignore[arg-type]
                    screw.append(d)
        both = [d for d in cands if d in free or d in screw]
        cone = [d for d in extra if all(self.pair_free(m, b, (-d[0] + 0.0, -d[1] + 0.0, -d[2] + 0.0)) for m, b in pairs)]
        out = {"base": sorted(base), "moving": sorted(moving), "candidates": [list(d) for d in cands],
               "free": [list(d) for d in free], "screw": [list(d) for d in screw],
               "free_directions": [list(d) for d in both], "feasible": bool(both) or bool(cone)}
        if extra:
            out["cone_candidates"] = [list(d) for d in extra]
            out["cone_free"] = [list(d) for d in cone]
        return out
