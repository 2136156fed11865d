"""Exact removal test for a straight translation: the swept volume, not steps.

A part `m` translated along a unit direction `w` from the assembled pose (s = 0) to s = T
sweeps the solid S = m ⊕ [0, T]·w. `m` collides with another part `b` at some s in [0, T]
exactly when S meets `b`. The boundary of S lies in three sets of triangles: the faces of `m`
at s = 0, its faces at s = T, and for every silhouette edge of `m` (its two faces on
different sides of `w`, one of them possibly parallel to it, or an open edge) the quad it
sweeps. At s = 0 the pair is tested as
it stands (`overlap`, once per pair); at s = T, `m` is past b's bounding box; so only the
quads are built, as one triangle soup, and tested against b's BVH. If b's surface meets the
interior of S but none of those, some closed piece of one surface lies wholly inside the
other's sweep; one vertex per connected piece of each mesh is therefore tested by a segment
query (`segments_cross`). Together the tests find every contact along the whole motion:
there is no step, so nothing can be jumped.

Both meshes are the checker's shrunk meshes (offset inward by the tolerance), so faces that
only touch, or slide along each other, do not count as a collision (see `docs/sequences.md`).
`T` is where m's bounding box, moving on, can no longer meet b's (`clear_length`).

Cost (python-fcl's BVH build is most of it): a quad whose bounding box misses every part
still to be tested cannot meet one, so only the others are built, and in a large soup only
the triangles whose boxes meet one of those parts' triangles' boxes go into its BVH; a
part's own BVH for tests along a coordinate axis holds only its triangles near a partner
(`SweptPart.restrict`); a ray or segment is tested only against the triangles whose boxes
its own box meets. None changes a verdict. Three sample poses near the start (`_probe`) find most blocked directions before
any soup is built.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import fcl
import numpy as np
import trimesh

from planning.feasibility_paper import _RAY
from planning.mesh_prep import Topology
from planning.raycast import boxes_meeting_any, ray_triangles, segment_pairs, triangle_boxes
from planning.raycast import near as boxes_meeting

Vec = tuple[float, float, float]
_PARALLEL = 1e-9
SOUP_CULL_FROM = 4000
"""Swept soups of at least this many triangles are culled triangle by triangle against the
parts' triangles (`boxes_meeting_any`) before their BVH is built; a smaller BVH is cheaper
to build than to cull for."""


def fcl_model(vertices: np.ndarray, faces: np.ndarray) -> fcl.BVHModel:
    """An fcl BVH (OBB-RSS) of a triangle soup [m]."""
    model = fcl.BVHModel()
    model.beginModel(len(faces), len(vertices))
    model.addSubModel(np.asarray(vertices, dtype=float), np.asarray(faces, dtype=np.int32))
    model.endModel()
    return model


def fcl_object(vertices: np.ndarray, faces: np.ndarray) -> fcl.CollisionObject:
    """An fcl collision object (OBB-RSS BVH) of a triangle soup [m], at the identity."""
    return fcl.CollisionObject(fcl_model(vertices, faces), fcl.Transform())


def clear_length(mlo: np.ndarray, mhi: np.ndarray, blo: np.ndarray, bhi: np.ndarray, w: np.ndarray) -> float:
    """Translation [m] along unit `w` beyond which box [mlo, mhi] never meets box [blo, bhi];
    0 where the moving box never meets it at all for any s >= 0 (slab test)."""
    enter, leave = 0.0, np.inf
    for i in range(3):
        if abs(w[i]) < _PARALLEL:
            if mlo[i] > bhi[i] or mhi[i] < blo[i]:
                return 0.0
            continue
        a, b = (blo[i] - mhi[i]) / w[i], (bhi[i] - mlo[i]) / w[i]
        enter, leave = max(enter, min(a, b)), min(leave, max(a, b))
    return float(leave) if leave >= enter and leave > 0 else 0.0


def segments_cross(part: SweptPart, p0: np.ndarray, p1: np.ndarray) -> bool:
    """Whether any segment p0[i]-p1[i] (k x 3 each) [m] crosses a triangle of `part`; each is
    tested only against the triangles whose boxes its own box meets."""
    lo, hi = np.minimum(p0, p1), np.maximum(p0, p1)
    ok = np.all(lo <= part.hi + part.pad, axis=1) & np.all(hi >= part.lo - part.pad, axis=1)
    p0, p1, lo, hi = p0[ok], p1[ok], lo[ok], hi[ok]
    if not len(p0):
        return False
    cand = boxes_meeting(part.tlo, part.thi, lo.min(axis=0), hi.max(axis=0))  # triangles any segment can meet
    tlo, thi = part.tlo[cand], part.thi[cand]
    rows = max(1, 1_000_000 // max(1, len(cand)))  # segments per batch: a bounded mask
    for i in range(0, len(p0), rows):
        meets = np.ones((len(lo[i:i + rows]), len(cand)), dtype=bool)
        for a in range(3):
            meets &= tlo[:, a] <= hi[i:i + rows, a, None]
            meets &= thi[:, a] >= lo[i:i + rows, a, None]
        seg, tri = np.nonzero(meets)
        seg += i
        t = segment_pairs(part.tri[cand[tri]], p0[seg], p1[seg] - p0[seg], eps=1e-30)
        if np.any((t > -1e-300) & (t <= 1)):
            return True
    return False


class SharedModel:
    """One BVH of a shape [m, its own frame], built on first use, for every part of that shape."""

    def __init__(self, vertices: np.ndarray, faces: np.ndarray) -> None:
        self.vertices, self.faces = vertices, faces

    @functools.cached_property
    def model(self) -> fcl.BVHModel:
        return fcl_model(self.vertices, self.faces)


@dataclass
class SweptPart:
    """One part ready for sweeps: its (shrunk) mesh, BVH object, one vertex per piece, and the
    arrays the tests read (taken from the mesh once: trimesh re-hashes its data on every access).

    tri: triangles (n x 3 x 3) [m]; tlo, thi: their boxes widened by `pad` [m] past rounding.
    """

    mesh: trimesh.Trimesh
    seeds: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    tri: np.ndarray
    tlo: np.ndarray
    thi: np.ndarray
    pad: float
    watertight: bool

    topology: trimesh.Trimesh
    vertices: np.ndarray
    faces: np.ndarray
    topo: Topology
    near: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    """Set by `restrict`: the partners' boxes (lows, highs: k x 3) and which triangles meet
    one of them on at least two axes."""
    frame: tuple[SharedModel, np.ndarray] | None = None
    """A BVH shared with other parts of the same shape, in the shape's own frame, and this
    part's pose (4 x 4): `obj` places it there instead of building one of its own."""

    @classmethod
    def of(cls, mesh: trimesh.Trimesh, topology: trimesh.Trimesh | None = None, topo: Topology | None = None,
           frame: tuple[SharedModel, np.ndarray] | None = None) -> SweptPart:
        """`topology`: a mesh with the same faces (the one `mesh` was shrunk from); `topo`:
        its `Topology` if known (found once, it serves every offset of the mesh); `frame`:
        see the field."""
        v, f = np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces)
        top = topology if topology is not None and np.array_equal(np.asarray(topology.faces), f) else mesh
        if topo is None or topo.face_count != len(f) or (top is mesh and topology is not None):
            topo = Topology(f, len(v))
        labels = topo.face_labels()
        first = np.unique(labels, return_index=True)[1]
        tri = v[f]
        lo, hi = (v.min(axis=0), v.max(axis=0)) if len(v) else (np.zeros(3), np.zeros(3))
        pad = 1e-9 * float(np.max(np.abs(np.concatenate([lo, hi])))) + 1e-300
        tlo, thi = triangle_boxes(tri, pad)
        seeds = np.unique(v[f[first, 0]], axis=0)  # pieces may share a first vertex
        return cls(mesh, seeds, lo, hi, tri, tlo, thi, pad, topo.watertight, top, v, f, topo, frame=frame)

    @functools.cached_property
    def model(self) -> fcl.BVHModel:
        """The part's BVH (built on first use: most of a part's set-up cost, and parts whose
        boxes never meet another's, or whose every test is decided without it, never need it)."""
        return fcl_model(self.vertices, self.faces)

    @functools.cached_property
    def obj(self) -> fcl.CollisionObject:
        """The part's collision object where it stands (the BVH `model` at the identity, or
        the shared one of `frame` at the part's pose)."""
        if self.frame is not None:
            shared, pose = self.frame
            return fcl.CollisionObject(shared.model, fcl.Transform(pose[:3, :3], pose[:3, 3]))
        return fcl.CollisionObject(self.model, fcl.Transform())

    def restrict(self, lows: np.ndarray, highs: np.ndarray) -> None:
        """Let tests against a partner whose box lies in one of the boxes [lows[i], highs[i]]
        (k x 3 each) [m], moving relative to this part along a coordinate axis, use a BVH of
        only the triangles that overlap one of those boxes on at least two of the three axes.

        Sound: a partner in box B translated along axis i stays in the slab of B's extent on
        the other two axes, and so does everything it sweeps; a triangle outside every such
        slab cannot meet it. Any other test (an oblique direction, a partner box not listed)
        uses the whole BVH (`collider`)."""
        keep = np.zeros(len(self.tri), dtype=bool)
        for lo, hi in zip(lows, highs, strict=True):
            keep |= np.count_nonzero((self.tlo <= hi + self.pad) & (self.thi >= lo - self.pad), axis=1) >= 2
        if np.count_nonzero(keep) > 0.7 * len(keep):
            return  # too little to save: one whole BVH serves every test
        self.near = (np.asarray(lows, dtype=float), np.asarray(highs, dtype=float), keep)

    @functools.cached_property
    def near_obj(self) -> fcl.CollisionObject | None:
        """The collision object of the triangles `restrict` kept (None: none kept)."""
        assert self.near is not None
        faces = self.faces[self.near[2]]
        if not len(faces):
            return None
        used, inverse = np.unique(faces, return_inverse=True)
        return fcl_object(self.vertices[used], inverse.reshape(-1, 3))

    def collider(self, w: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> fcl.CollisionObject | None:
        """The collision object for a test against a partner in box [lo, hi] [m] moving
        relative to this part along unit `w` (see `restrict`); None: nothing can be met."""
        if self.near is not None and np.count_nonzero(w) <= 1 and \
                np.any(np.all(self.near[0] <= lo, axis=1) & np.all(hi <= self.near[1], axis=1)):
            return self.near_obj
        return self.obj

    @functools.cached_property
    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Vertices, face normals, face adjacency, the edges between adjacent faces and the open
        edges (what `swept_soup` reads)."""
        t = self.topo
        unit, valid = trimesh.triangles.normals(self.tri)  # what `mesh.face_normals` gives, without its cache checks
        normals = unit if valid.all() else np.zeros((len(self.tri), 3))
        if not valid.all():
            normals[valid] = unit
        return self.vertices, normals, t.face_adjacency, t.adjacency_edges, t.open_edges.reshape(-1, 2)


def overlap(a: SweptPart, b: SweptPart) -> bool:
    """Whether two parts, as they stand, meet: surfaces crossing, or one inside the other."""
    if np.any(a.lo > b.hi) or np.any(b.lo > a.hi):
        return False
    still = np.zeros(3)
    oa, ob = a.collider(still, b.lo, b.hi), b.collider(still, a.lo, a.hi)
    if oa is not None and ob is not None and fcl.collide(oa, ob, fcl.CollisionRequest(), fcl.CollisionResult()):
        return True
    return contains(a, b.seeds) or contains(b, a.seeds)


def overlap_depth(a: trimesh.Trimesh, b: trimesh.Trimesh, fallback: float) -> float:
    """Thickness [m] of the solid two closed meshes share: the smallest side of the bounding
    box of their exact intersection (manifold3d); `fallback` where either is not a manifold."""
    import manifold3d as mf

    def solid(m: trimesh.Trimesh) -> mf.Manifold:
        return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                   tri_verts=np.asarray(m.faces, dtype=np.uint32)))

    try:
        common = solid(a) ^ solid(b)
    except Exception:  # manifold3d refuses non-manifold input in several ways
        return fallback
    if common.is_empty():
        return fallback
    lo, hi = np.asarray(common.bounding_box()).reshape(2, 3)
    return float(np.min(hi - lo))


def contains(part: SweptPart, points: np.ndarray) -> bool:
    """Whether any of `points` lies inside the closed `part` (the parity of the crossings of
    `planning.feasibility_paper.inside`'s ray; a point outside the part's box is outside)."""
    if not part.watertight:
        return False
    d = _RAY / np.linalg.norm(_RAY)
    for p in points:
        if np.any(p < part.lo) or np.any(p > part.hi):
            continue
        leave = float(np.min(np.maximum((part.lo - p) / d, (part.hi - p) / d)))  # where the ray leaves the box
        idx = boxes_meeting(part.tlo, part.thi, p, p + leave * d)
        if len(ray_triangles(part.tri[idx], p, d)[0]) % 2:
            return True
    return False


def swept_soup(part: SweptPart, w: np.ndarray, length: float, lows: np.ndarray | None = None,
               highs: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of the quads that the silhouette (and open) edges of `part` sweep
    over `length` [m] along unit `w`: the part of the swept volume's boundary that neither the
    assembled pose (checked apart, `overlap`) nor the final pose (clear of everything) holds.
    With `lows`, `highs` (k x 3) [m]: only the quads whose bounding boxes meet one of those
    boxes (nothing else in the quads can meet what lies in them)."""
    v, normals, adj, adj_edges, open_edges = part.edges
    side = normals @ w
    sign = np.where(side > _PARALLEL, 1, np.where(side < -_PARALLEL, -1, 0))
    # an edge between two faces parallel to w sweeps inside their plane, within what the
    # region's border edges (a parallel face beside a non-parallel one) already sweep
    silhouette = adj_edges[sign[adj[:, 0]] != sign[adj[:, 1]]]
    edges = np.vstack([silhouette, open_edges]) if len(open_edges) else silhouette
    a, b = v[edges[:, 0]], v[edges[:, 1]]
    ev = b - a
    sq = ev[:, 0] * ev[:, 0] + ev[:, 1] * ev[:, 1] + ev[:, 2] * ev[:, 2]  # np.linalg.norm's sum, in its order
    scale = max(float(np.sqrt(np.max(sq, initial=0.0))), 1e-300)
    keep = np.ones(len(edges), dtype=bool)
    if lows is not None and highs is not None:  # the box test first: it leaves few edges to test for parallels
        shift = length * np.asarray(w, dtype=float)
        qlo = np.minimum(a, b) + np.minimum(shift, 0.0) - part.pad
        qhi = np.maximum(a, b) + np.maximum(shift, 0.0) + part.pad
        keep[:] = False
        for lo, hi in zip(lows, highs, strict=True):
            keep |= np.all(qlo <= hi, axis=1) & np.all(qhi >= lo, axis=1)
    idx = np.flatnonzero(keep)
    edges = edges[idx[np.linalg.norm(np.cross(ev[idx], w), axis=1) > 1e-12 * scale]]
    used, local = np.unique(edges, return_inverse=True)
    local = local.reshape(-1, 2)
    n = len(used)
    quads = np.vstack([np.column_stack([local[:, 0], local[:, 1], local[:, 1] + n]),
                       np.column_stack([local[:, 0], local[:, 1] + n, local[:, 0] + n])])
    base = v[used]
    return np.vstack([base, base + length * w]), quads


def sweep_hits(moving: SweptPart, others: dict[str, SweptPart], w: Vec, start: bool = False) -> tuple[tuple[str, ...], int]:
    """Parts of `others` that `moving` meets when translated along unit `w` from s = 0 until
    it has cleared all of them (see the module docstring), in the order of `others`, and the
    number of swept-volume tests run. The assembled pose itself is tested only with `start`
    (the checker tests every pair's assembled pose once, `overlap`)."""
    wv = np.asarray(w, dtype=float)
    spans = {k: clear_length(moving.lo, moving.hi, o.lo, o.hi, wv) for k, o in others.items()}
    near = {k: s for k, s in spans.items() if s > 0}
    if not near:
        return (), 0
    length = max(near.values()) * (1 + 1e-9) + 1e-12
    hits = _probe(moving, {k: others[k] for k in near}, wv, near)
    if len(hits) == len(near):
        return tuple(k for k in others if k in hits), len(near)
    todo = [k for k in others if k in near and k not in hits]
    # only the quads whose boxes meet a part still to test can touch it
    verts, faces = swept_soup(moving, wv, length, np.array([others[k].lo for k in todo]), np.array([others[k].hi for k in todo]))
    if len(faces) >= SOUP_CULL_FROM:  # and only those whose boxes meet one of those parts' triangles' boxes
        qlo, qhi = triangle_boxes(verts[faces], moving.pad)
        keep = np.zeros(len(faces), dtype=bool)
        for k in todo:
            o = others[k]
            near_k = np.all(qlo <= o.hi, axis=1) & np.all(qhi >= o.lo, axis=1)
            met = boxes_meeting_any(qlo[near_k], qhi[near_k], o.tlo, o.thi, int(np.argmax(np.abs(wv))))
            keep[np.flatnonzero(near_k)[met] if met is not None else near_k] = True
        faces = faces[keep]
    obj = fcl_object(verts, faces) if len(faces) else None
    req = fcl.CollisionRequest()
    for k in todo:
        o = others[k]
        target = o.collider(wv, moving.lo, moving.hi)  # the soup lies in moving's box swept along w
        if (start and overlap(moving, o)) or (obj is not None and target is not None and fcl.collide(obj, target, req, fcl.CollisionResult())) \
                or _piece_inside(moving, o, wv, near[k]):
            hits.add(k)
    return tuple(k for k in others if k in hits), len(near)


def _first_hit(moving: SweptPart, other: SweptPart, w: np.ndarray, offsets: list[float]) -> float | None:
    """The first of `offsets` [m], in order, at which `moving` translated by it along `w`
    meets `other` (fcl.collide on the shrunk meshes); None if at none."""
    req = fcl.CollisionRequest()
    mine, theirs = moving.collider(w, other.lo, other.hi), other.collider(w, moving.lo, moving.hi)
    if mine is None or theirs is None or not offsets:
        return None
    start = mine.getTranslation()
    try:
        for s in offsets:
            mine.setTranslation(start + s * w)
            if fcl.collide(mine, theirs, req, fcl.CollisionResult()):
                return s
    finally:
        mine.setTranslation(start)
    return None


def sampled_hit(moving: SweptPart, others: dict[str, SweptPart], w: Vec, step: float) -> tuple[str, float] | None:
    """The first other part that `moving` meets at poses every `step` [m] along unit `w`
    (until it has cleared each), and at what translation [m]; None if none. An independent
    re-check of a direction the exact test found free: any hit is a real collision."""
    wv = np.asarray(w, dtype=float)
    first: tuple[str, float] | None = None
    for k, o in others.items():
        span = clear_length(moving.lo, moving.hi, o.lo, o.hi, wv)
        offsets = [min(i * step, span) for i in range(1, int(span / step) + 2)]
        s = _first_hit(moving, o, wv, [x for x in offsets if first is None or x < first[1]])
        if s is not None:
            first = (k, s)
    return first


def _probe(moving: SweptPart, others: dict[str, SweptPart], w: np.ndarray, spans: dict[str, float]) -> set[str]:
    """Parts met at three sample poses near the start (1/8, 1/4 and 1/2 of the moving part's
    bounding-box diagonal out): a quick way to find most blocked directions (a lateral pull
    out of a hole meets its wall at once) before building the swept volume. A hit at a real
    pose is a real collision; a miss proves nothing, the swept volume decides."""
    size = float(np.linalg.norm(moving.hi - moving.lo))
    samples = [size / 8, size / 4, size / 2]
    return {k for k, o in others.items() if _first_hit(moving, o, w, [s for s in samples if s < spans[k]]) is not None}


def _piece_inside(moving: SweptPart, other: SweptPart, w: np.ndarray, length: float) -> bool:
    """A closed piece of one surface wholly inside the other's sweep (no surface crossing)."""
    return segments_cross(moving, other.seeds - length * w, other.seeds) or \
        segments_cross(other, moving.seeds, moving.seeds + length * w)
