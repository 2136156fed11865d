"""Meshes made fit for the feasibility check: welded, consistently wound, closed where safe.

A part mesh as a CAD or game exporter writes it is often not one closed surface: an OBJ with
UV seams loads as hundreds of pieces (vertices are duplicated wherever two texture charts
meet), faces can be degenerate or duplicated, and some files are open or wound
inconsistently. Shrinking such a mesh along its vertex normals, as the penetration test does,
then moves the vertices on seams and on flipped faces outwards instead of inwards, and faces
that only touch a neighbour come out as overlapping.

`prepare(mesh, source)` returns a copy welded by position (texture coordinates and normals
dropped), with degenerate and duplicate faces removed, winding made consistent and outward,
and small holes filled where trimesh can do so safely; what could not be made right is listed
as `MeshIssue`s (file and what is wrong), which the checker reports as warnings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph
import trimesh

from fcm.mesh import nesting_depths
from planning.errors import PlanningInputError
from planning.mitre import SHARP_COS, sharp_moves


class MeshUnusable(PlanningInputError):
    """A part mesh with nothing to check: no faces with area (exit 2, naming the file)."""


@dataclass(frozen=True)
class MeshIssue:
    """Something wrong with a part's mesh: `part`, its `file`, and `what`."""

    part: str
    file: str
    what: str

    def __str__(self) -> str:
        return f"{self.file}: part '{self.part}': {self.what}"


class Topology:
    """How the faces of a triangle mesh meet, from one sort of its edges: what trimesh's
    `is_watertight`, `is_winding_consistent`, `face_adjacency`, `face_adjacency_edges` and
    `body_count` give, without their cache checks (which hash the arrays on every access).

    edges: (3n x 2) directed edges, face i's at rows 3i..3i+2 (trimesh's `edges`);
    watertight: every edge used by exactly two faces; winding: every edge used by two faces
    is traversed once each way; face_adjacency: (k x 2) faces sharing an edge used by exactly
    two (distinct) faces, and adjacency_edges (k x 2) that edge's vertices (sorted);
    open_edges: (m x 2) sorted vertex pairs of the edges used by one face only.
    """

    def __init__(self, faces: np.ndarray, vertex_count: int) -> None:
        faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        self.vertex_count, self.face_count = int(vertex_count), len(faces)
        self.edges = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
        ordered = np.column_stack([np.minimum(self.edges[:, 0], self.edges[:, 1]), np.maximum(self.edges[:, 0], self.edges[:, 1])])
        key = ordered[:, 0] * max(1, self.vertex_count) + ordered[:, 1]
        order = np.argsort(key)
        k = key[order]
        start = np.flatnonzero(np.concatenate([[True], k[1:] != k[:-1]])) if len(k) else np.zeros(0, dtype=np.int64)
        counts = np.diff(np.concatenate([start, [len(k)]]))
        two = start[counts == 2]
        pairs = np.column_stack([order[two], order[two + 1]])
        self.watertight = bool(len(k)) and 2 * len(pairs) == len(k)
        self.winding = bool(len(k)) and bool(np.all(self.edges[pairs[:, 0], 1] == self.edges[pairs[:, 1], 0]))
        adjacency = pairs // 3
        distinct = adjacency[:, 0] != adjacency[:, 1]
        adjacency = adjacency[distinct]
        self.face_adjacency = np.column_stack([np.minimum(adjacency[:, 0], adjacency[:, 1]), np.maximum(adjacency[:, 0], adjacency[:, 1])])
        self.adjacency_edges = ordered[pairs[distinct, 0]]
        self.open_edges = ordered[order[start[counts == 1]]]
        self._labels: np.ndarray | None = None

    def face_labels(self) -> np.ndarray:
        """Each face's connected piece (faces joined across shared edges); found once."""
        if self._labels is None:
            n, adj = self.face_count, self.face_adjacency
            graph = scipy.sparse.coo_matrix((np.ones(len(adj), dtype=np.int8), (adj[:, 0], adj[:, 1])), shape=(n, n))
            self._labels = scipy.sparse.csgraph.connected_components(graph, directed=False)[1]
        return self._labels

    def bodies(self) -> int:
        """Connected groups of vertices (an unused vertex is one): trimesh's `body_count`."""
        n, e = self.vertex_count, self.edges
        graph = scipy.sparse.coo_matrix((np.ones(len(e), dtype=np.int8), (e[:, 0], e[:, 1])), shape=(n, n))
        return int(scipy.sparse.csgraph.connected_components(graph, directed=False)[0])


def prepare(mesh: trimesh.Trimesh, part: str, file: str) -> tuple[trimesh.Trimesh, list[MeshIssue]]:
    """A welded, cleaned, outward-wound copy of `mesh` and the issues found (see module doc).

    Vertices closer than 1e-9 of the mesh's bounding-box diagonal are merged (positions only).
    """
    welded, issues, _ = prepare_topology(mesh, part, file)
    return welded, issues


def prepare_topology(mesh: trimesh.Trimesh, part: str, file: str) -> tuple[trimesh.Trimesh, list[MeshIssue], Topology]:
    """`prepare`, and the `Topology` of the mesh it returns (found once for both)."""
    issues: list[MeshIssue] = []
    vertices = np.asarray(mesh.vertices, dtype=float)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    scale = float(np.linalg.norm(np.ptp(vertices, axis=0))) or 1.0
    snapped = np.round(vertices / (scale * 1e-9)) * (scale * 1e-9)
    index, inverse = _unique_rows(snapped)
    welded = trimesh.Trimesh(vertices[index], inverse[faces], process=False)
    # trimesh's nondegenerate_faces(height) & unique_faces(), from the arrays at hand
    tri = vertices[index][inverse[faces]]
    keep = _nondegenerate(tri, scale * 1e-12)
    first = np.zeros(len(faces), dtype=bool)
    first[trimesh.grouping.unique_rows(np.sort(inverse[faces], axis=1))[0]] = True
    keep &= first
    dropped = int(len(keep) - np.count_nonzero(keep))
    if not np.any(keep):
        raise MeshUnusable(file, f"part '{part}': the mesh has no solid (all {len(keep)} faces have zero area)")
    if dropped:
        welded.update_faces(keep)
        welded.remove_unreferenced_vertices()
        issues.append(MeshIssue(part, file, f"{dropped} degenerate or duplicate faces removed"))
    topo = Topology(welded.faces, len(welded.vertices))
    pieces = topo.bodies()
    # with no vertex merged and no face dropped the welded mesh is the loaded one renumbered:
    # it has as many pieces (body_count also counts unused vertices, so never fewer)
    pieces_before = _pieces(mesh) if dropped or len(index) < len(vertices) else 0
    if pieces_before > pieces:
        issues.append(MeshIssue(part, file, f"loaded as {pieces_before} pieces (duplicated vertices on seams); "
                                            f"welded by position into {pieces}"))
    faces_before = np.array(welded.faces)
    if not topo.winding:
        trimesh.repair.fix_winding(welded)
    watertight = topo.watertight  # flipping faces keeps every edge's use count
    if not watertight:
        holes = len(topo.open_edges)
        if trimesh.repair.fill_holes(welded) and welded.is_watertight:
            watertight = True
            issues.append(MeshIssue(part, file, f"was not closed ({holes} open edges); its holes were filled"))
    if watertight:
        volume = None
        if pieces > 1:
            pieces = orient_shells(welded)
        elif (volume := _volume(welded)) < 0:
            welded.invert()  # every tetrahedron's sign flips: the volume is exactly negated
            volume = -volume
        if (_volume(welded) if volume is None else volume) <= 0:
            issues.append(MeshIssue(part, file, "encloses no volume (zero or negative volume)"))
    else:
        open_edges = len(Topology(welded.faces, len(welded.vertices)).open_edges)
        issues.append(MeshIssue(part, file, f"not a closed surface ({open_edges} open edges after welding); "
                                            "parts wholly inside it cannot be detected"))
    if pieces > 1:
        issues.append(MeshIssue(part, file, f"holds {pieces} disconnected bodies"))
    if not np.array_equal(np.asarray(welded.faces), faces_before):  # re-wound, inverted or filled
        topo = Topology(welded.faces, len(welded.vertices))
    return welded, issues, topo


def orient_shells(mesh: trimesh.Trimesh) -> int:
    """Orient each closed shell of a watertight `mesh` in place and return the number of bodies.

    A shell inside an odd number of other shells bounds a cavity (a hollow box's inner wall)
    and faces inward (negative volume); the others bound material and face outward. The bodies
    are the outward shells, so a hollow solid is one body (`fcm.mesh.nesting_depths`).
    """
    groups = trimesh.graph.connected_components(mesh.face_adjacency, nodes=np.arange(len(mesh.faces)))
    tris = np.asarray(mesh.triangles)
    shells = [tris[g] for g in groups]
    depths = nesting_depths(shells)
    flip = np.zeros(len(mesh.faces), dtype=bool)
    for g, shell, d in zip(groups, shells, depths, strict=True):
        volume = float(trimesh.triangles.mass_properties(shell, skip_inertia=True).volume)
        if (volume < 0) == (d % 2 == 0):
            flip[g] = True
    if flip.any():
        mesh.faces[flip] = np.fliplr(mesh.faces[flip])
    return sum(1 for d in depths if d % 2 == 0)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of n x 3 arrays: `np.cross`'s arithmetic, without its set-up."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _nondegenerate(tri: np.ndarray, height: float) -> np.ndarray:
    """trimesh's `triangles.nondegenerate(tri, area(cross(tri)), height)`: both sides of each
    triangle's 2-D oriented box longer than `height`, with the same arithmetic, without its
    reductions over three-element rows."""
    vec = tri[:, 1:, :] - tri[:, :2, :]
    c = _cross(vec[:, 0], vec[:, 1])
    areas = np.sqrt(c[:, 0] ** 2 + c[:, 1] ** 2 + c[:, 2] ** 2) / 2.0
    box = np.zeros((len(tri), 2))
    for k in (1, 2):
        e = tri[:, k] - tri[:, 0]
        length = (e[:, 0] ** 2 + e[:, 1] ** 2 + e[:, 2] ** 2) ** 0.5
        nonzero = length > trimesh.tol.merge
        box[:, k - 1][nonzero] = (areas[nonzero] * 2) / length[nonzero]
    return np.asarray((box > height).all(axis=1))


def face_normals(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Angle-weighted vertex normals and unit face normals of `mesh`, computed from its
    faces with trimesh's own functions (what `vertex_normals` and `face_normals` give for a
    mesh without normals loaded from its file), without trimesh's cache checks."""
    v, f = np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces)
    tri = v[f]
    unit, valid = trimesh.triangles.normals(tri)
    fn = unit if valid.all() else np.zeros((len(tri), 3))
    if not valid.all():
        fn[valid] = unit
    vn = trimesh.geometry.weighted_vertex_normals(len(v), f, fn, trimesh.triangles.angles(tri))
    return vn, fn


def shrink(mesh: trimesh.Trimesh, offset: float, own_normals: bool = False) -> trimesh.Trimesh:
    """`mesh` offset inward by `offset` [m], no face plane moving outward at any vertex.

    Each vertex moves along its vertex normal far enough that every face plane around it
    moves in by `offset` (at a cube's corner sqrt(3) times it). Where the normal is 75.5 deg
    or more from an adjacent face (`planning.mitre.SHARP_COS`: a dovetail's flank leaving a
    block through an oblique side face, a thread's root), it moves instead to the mitre point,
    the least move that takes every adjacent plane in by `offset` (`planning.mitre`). Either
    move is at most 4 times `offset` and less than half the vertex's shortest edge, and any
    vertex of a face that the move would turn over moves half as far again (up to eight
    times), so the surface never folds out through itself on fine meshes. Every move is
    shortened along its own line only, so at every vertex every adjacent face plane moves in
    (n_f . (v' - v) < 0), by the full `offset` unless one of those limits applies; faces that
    touch come apart, faces that overlap by more than about twice `offset` still meet. A
    vertex where no direction moves every adjacent plane inward (a strongly twisted saddle)
    stays where it is.
    `own_normals`: use the normals computed from the faces (`face_normals`) even where the
    mesh holds others loaded from its file.
    """
    if offset <= 0:
        return mesh
    v0 = np.asarray(mesh.vertices)
    if own_normals:
        vn, fn = face_normals(mesh)
    else:
        vn, fn = np.asarray(mesh.vertex_normals), np.asarray(mesh.face_normals)
    faces = np.asarray(mesh.faces)
    cos = np.ones(len(v0))
    shortest = np.full(len(v0), np.inf)
    corners = v0[faces]
    for k in range(3):
        np.minimum.at(cos, faces[:, k], np.einsum("ij,ij->i", vn[faces[:, k]], fn))
        e = corners[:, (k + 1) % 3] - corners[:, k]
        length = np.sqrt(e[:, 0] * e[:, 0] + e[:, 1] * e[:, 1] + e[:, 2] * e[:, 2])  # np.linalg.norm's sum, in its order
        np.minimum.at(shortest, faces[:, k], length)
        np.minimum.at(shortest, faces[:, (k + 1) % 3], length)
    step = np.minimum(offset / np.clip(cos, SHARP_COS, 1.0), 0.45 * shortest)
    sharp, dirs, lengths = sharp_moves(vn, fn, faces, offset, cos)
    if len(sharp):  # the mitre point of the planes moved in, where the normal would move one out
        vn = np.array(vn, dtype=float)
        vn[sharp] = -dirs  # a vertex moves against its vn
        step[sharp] = np.minimum(np.minimum(lengths, 4 * offset), 0.45 * shortest[sharp])
    todo = np.arange(len(faces))  # the faces whose vertices moved since they were last tested
    for _ in range(8):
        if len(todo) == len(faces):
            tri = (v0 - step[:, None] * vn)[faces]
            turned = np.flatnonzero(np.einsum("ij,ij->i", _cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), fn) <= 0)
        else:
            f = faces[todo]
            tri = v0[f] - step[f][:, :, None] * vn[f]
            turned = todo[np.einsum("ij,ij->i", _cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), fn[todo]) <= 0]
        if not len(turned):
            break
        moved = np.zeros(len(v0), dtype=bool)
        moved[faces[turned]] = True
        step[moved] *= 0.5
        todo = np.flatnonzero(moved[faces].any(axis=1))  # a face none of whose vertices moved is as it was
    return trimesh.Trimesh(v0 - step[:, None] * vn, mesh.faces, process=False)


def _volume(mesh: trimesh.Trimesh) -> float:
    """Signed volume [m^3] of a closed mesh (positive when wound outward): the sum of the
    tetrahedra its faces span with the origin (what trimesh's mass properties give, without
    the inertia it also computes)."""
    tri = np.asarray(mesh.vertices)[np.asarray(mesh.faces)]
    return float(np.einsum("ij,ij->", tri[:, 0], _cross(tri[:, 1], tri[:, 2]))) / 6.0


def _unique_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For the rows of `a` (n x 3): the index of the first occurrence of each distinct row, in
    lexicographic order of the rows, and each row's position in that order: what
    `np.unique(a, axis=0, return_index=True, return_inverse=True)` gives, without its
    structured-array sort (several times slower)."""
    order = np.lexsort((a[:, 2], a[:, 1], a[:, 0]))  # stable: equal rows keep their order
    rows = a[order]
    first = np.ones(len(a), dtype=bool)
    first[1:] = np.any(rows[1:] != rows[:-1], axis=1)
    inverse = np.empty(len(a), dtype=np.intp)
    inverse[order] = np.cumsum(first) - 1
    return order[first], inverse


def _pieces(mesh: trimesh.Trimesh) -> int:
    """Connected pieces of `mesh` by shared vertex index (as loaded, before welding)."""
    faces = np.asarray(mesh.faces)
    if len(faces) == 0:
        return 0
    n = int(faces.max()) + 1
    edges = np.vstack([faces[:, [0, 1]], faces[:, [1, 2]]])
    graph = scipy.sparse.coo_matrix((np.ones(len(edges), dtype=np.int8), (edges[:, 0], edges[:, 1])), shape=(n, n))
    labels = scipy.sparse.csgraph.connected_components(graph, directed=False)[1]
    return len(np.unique(labels[np.unique(faces)]))
