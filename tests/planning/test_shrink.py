"""The inward offset (`planning.mesh_prep.shrink`) checked face by face against the original
planes, with an independent per-vertex linear programme (scipy's HiGHS) as ground truth.

For every face f and each of its vertices v moved to v', the signed distance of v' from f's
original plane is n_f . (v' - v) (n_f from the original triangle's cross product). Checked:
- never outward: <= 0 everywhere, and < 0 wherever some direction moves every plane at v
  inward (the LP finds d with n . d <= -1 for all of v's faces);
- by the tolerance: <= -tol (1 - 1e-6) at every v where the least move taking every plane
  at v in by tol (a QP, SLSQP) is at most 4 tol long, on
  meshes whose edges and triangle heights are so much longer than the tolerance that
  no clamp (half the shortest edge) or fold can apply;
- no face turned over.
Meshes: random boolean solids (boxes cut by boxes and dovetail grooves at random angles),
random convex hulls, the corpus's sharp-vertex meshes and the paper's part A.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import manifold3d as mf
import numpy as np
import pytest
import scipy.optimize
import trimesh

sys.path.insert(0, str(Path(__file__).resolve().parent))

from feas_corpus import cone_shapes
from feas_corpus.make_corpus import build
from sequence_fixtures import from_manifold

from fcm.loaders import load_design
from planning.feasibility import FeasibilityChecker
from planning.mesh_prep import prepare, shrink
from planning.mitre import mitre
from planning.part_shapes import PartShapes

REPO = Path(__file__).resolve().parents[2]


def _normals(mesh: trimesh.Trimesh) -> np.ndarray:
    tri = np.asarray(mesh.vertices)[np.asarray(mesh.faces)]
    c = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    return c / np.linalg.norm(c, axis=1)[:, None]


def _inward_exists(normals: np.ndarray) -> bool:
    """Whether some d has n . d <= -1 for all `normals` (an LP, HiGHS)."""
    res = scipy.optimize.linprog(np.zeros(3), A_ub=normals, b_ub=-np.ones(len(normals)), bounds=[(None, None)] * 3,
                                 method="highs")
    return bool(res.status == 0)


def _least_move(normals: np.ndarray) -> float:
    """min |d| subject to n . d <= -1 for all `normals` (SLSQP from the LP's point); inf if none."""
    res = scipy.optimize.linprog(np.zeros(3), A_ub=normals, b_ub=-np.ones(len(normals)), bounds=[(None, None)] * 3,
                                 method="highs")
    if res.status != 0:
        return math.inf
    qp = scipy.optimize.minimize(lambda d: d @ d, res.x, jac=lambda d: 2 * d, method="SLSQP",
                                 constraints=[{"type": "ineq", "fun": lambda d: -1 - normals @ d, "jac": lambda d: -normals}],
                                 options={"ftol": 1e-14, "maxiter": 500})
    assert qp.success and np.all(normals @ qp.x <= -1 + 1e-9)
    return float(np.linalg.norm(qp.x))


def check(mesh: trimesh.Trimesh, tol: float, strong: bool) -> dict[str, int]:
    """Assert the properties of the module docstring for `mesh` shrunk by `tol` [m]; returns
    counts: `outward`, vertices whose angle-weighted normal is more than 90 deg from an
    adjacent face (the old defect's place); `full`, sharp vertices (normal 75.5 deg or more
    from a face) checked for the full tolerance against the least move (SLSQP)."""
    shrunk = shrink(mesh, tol, own_normals=True)
    v0, v1, faces = np.asarray(mesh.vertices), np.asarray(shrunk.vertices), np.asarray(mesh.faces)
    assert np.array_equal(np.asarray(shrunk.faces), faces)
    n = _normals(mesh)
    moved = v1 - v0
    dist = np.einsum("fkj,fj->fk", moved[faces], n)  # face x corner: signed distance from the plane
    assert np.all(dist <= 1e-12 * tol), f"a plane moved outward by {dist.max() / tol:.3g} tol"
    assert np.all(np.einsum("ij,ij->i", _normals(shrunk), n) > 0), "a face turned over"
    around: dict[int, list[tuple[int, int]]] = {}
    for f, tri in enumerate(faces):
        for k, v in enumerate(tri):
            around.setdefault(int(v), []).append((f, k))
    # the old defect's place: an angle-weighted vertex normal more than 90 deg from a face
    vn = trimesh.geometry.weighted_vertex_normals(len(v0), faces, n, trimesh.triangles.angles(v0[faces]))
    outward = {int(v) for f, tri in enumerate(faces) for v in tri if float(vn[v] @ n[f]) < 0}
    full = 0
    for v, corners in around.items():
        normals = np.unique(np.round(n[[f for f, _ in corners]], 12), axis=0)
        d = np.array([dist[f, k] for f, k in corners])
        sharp = min(float(vn[v] @ m) for m in normals) < 0.25  # where the plain normal offset falls short
        if not np.all(d < 0):
            assert not _inward_exists(normals), f"vertex {v}: a plane not moved in though one can be"
        if strong and (sharp or np.any(d > -tol * (1 - 1e-6))):
            if _least_move(normals) <= 4 * (1 - 1e-4):  # (scaled: d / tol) within shrink's 4 tol
                assert np.all(d <= -tol * (1 - 1e-6)), f"vertex {v}: a plane moved in by {-d.max() / tol:.4f} tol only"
                full += 1
    return {"outward": len(outward), "full": full}


def _fine_tolerance(mesh: trimesh.Trimesh) -> float:
    """A tolerance so small against the mesh's shortest triangle height that neither the
    half-edge clamp nor a fold can apply (a vertex moves at most 4 tol)."""
    tri = np.asarray(mesh.triangles)
    area2 = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    longest = np.max([np.linalg.norm(tri[:, (k + 1) % 3] - tri[:, k], axis=1) for k in range(3)], axis=0)
    return 1e-3 * float(np.min(area2 / longest))


def _random_solid(rng: np.random.Generator) -> mf.Manifold:
    """A box cut by a rotated box and a dovetail groove at random angles (sharp concave and
    convex vertices where the cuts leave the box's faces at oblique angles)."""
    body = mf.Manifold.cube((60.0, 50.0, 30.0), center=True)
    cut = mf.Manifold.cube((70.0, 12.0, 14.0), center=True).rotate(tuple(rng.uniform(-40, 40, 3))).translate(
        (rng.uniform(-5, 5), rng.uniform(-15, 15), 15.0))
    flank = rng.uniform(55, 80)
    w = 8 / math.tan(math.radians(flank))
    groove = mf.Manifold.extrude(mf.CrossSection([[(-6.0 - w, 0.0), (6.0 + w, 0.0), (6.0, 8.0), (-6.0, 8.0)]]), 120.0)
    groove = groove.rotate((90.0, 0.0, 0.0)).translate((0.0, 60.0, 0.0)).rotate((180.0, 0.0, rng.uniform(0, 180)))
    return body - cut - groove.translate((0.0, 0.0, -15.0 + 8.0 + 1e-3))


@pytest.mark.parametrize("seed", range(6))
def test_random_booleans_every_plane_in_by_the_tolerance(seed: int) -> None:
    rng = np.random.default_rng(seed)
    mesh, issues = prepare(from_manifold(_random_solid(rng)), "p", "random.stl")
    assert mesh.is_watertight and not [i for i in issues if "closed" in i.what]
    got = check(mesh, _fine_tolerance(mesh), strong=True)
    assert got["outward"] > 0 and got["full"] > 0  # the defect's vertices are there, and checked


@pytest.mark.parametrize("seed", range(4))
def test_random_convex_hulls(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    mesh = trimesh.convex.convex_hull(rng.normal(size=(40, 3)) * [3.0, 1.0, 0.3])
    check(mesh, _fine_tolerance(mesh), strong=True)
    check(mesh, 0.01, strong=False)  # coarse: clamps and folds apply, still never outward


def test_mitre_closed_forms() -> None:
    t = 1e-4
    assert mitre(np.eye(3), t) == pytest.approx([-t, -t, -t])  # a cube's corner
    for deg in (30.0, 90.0, 150.0, 175.0):  # two planes at a dihedral: d = -t (n1 + n2) / (1 + n1 . n2)
        a = math.radians(deg)
        n1, n2 = np.array([1.0, 0.0, 0.0]), np.array([math.cos(a), math.sin(a), 0.0])
        assert mitre(np.array([n1, n2]), t) == pytest.approx(-t * (n1 + n2) / (1 + n1 @ n2), rel=1e-9)
    assert np.all(mitre(np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]), t) == 0)  # no inward move exists
    assert np.all(mitre(np.array([[1.0, 0.0, 0.0], [-0.5, 0.8, 0.0], [-0.5, -0.8, 0.1], [0.0, 0.0, -1.0]]), t) == 0)


@pytest.fixture(scope="module")
def corpus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    return build(tmp_path_factory.mktemp("shrink"), ["nut_bolt", "interlock", "dovetail_30", "slanted_bore", "wedge_pocket"])


@pytest.mark.parametrize("name", ["nut_bolt", "interlock", "dovetail_30", "slanted_bore", "wedge_pocket", "paper_v1"])
def test_corpus_meshes_never_outward(corpus: dict[str, Path], name: str) -> None:
    """At the checker's own tolerance (the thread's fine slices: clamps and folds apply)."""
    path = corpus[name] if name in corpus else REPO / "examples" / "paper_profiles" / "design_v1.json"
    design = load_design(path)
    shapes = PartShapes(design, path)
    tol = FeasibilityChecker(design, path).tolerance_m
    outward = 0
    for mesh in shapes.meshes.values():
        outward += check(mesh, tol, strong=name in ("dovetail_30", "slanted_bore", "wedge_pocket"))["outward"]
    if name in ("nut_bolt", "paper_v1", "slanted_bore", "wedge_pocket"):
        assert outward > 0  # the meshes have the old defect's vertices (paper part A: 16)


def test_dovetail_through_a_square_block_every_plane_in() -> None:
    """The strict xfail's meshes (test_free_cone): the groove leaves the block through side
    faces at 30 deg to it, where flank, floor and side face meet at vertices whose normal
    points more than 90 deg from the flank."""
    base, moving, _ = cone_shapes.dovetail_30(square_block=True)
    got = check(from_manifold(base.scale((1e-3, 1e-3, 1e-3))), 5e-5, strong=True)
    assert got["outward"] > 0 and got["full"] >= got["outward"]
    check(from_manifold(moving.scale((1e-3, 1e-3, 1e-3))), 5e-5, strong=True)


def test_industreal_tray_folded_sliver_vertices_stay_put(tmp_path: Path, outside_paths: None) -> None:
    """The IndustReal tray (real mesh) holds sliver triangles folded back onto its bottom face:
    vertices with normals -z and +z, where no move takes every plane in. They are not moved
    (they used to move 4 tol out through the sliver's plane); every other plane moves in."""
    built = build(tmp_path, ["industreal_round"])
    if "industreal_round" not in built:
        pytest.skip("../shared/testdata is absent")
    path = built["industreal_round"]
    design = load_design(path)
    tray = PartShapes(design, path).meshes["tray"]
    tol = FeasibilityChecker(design, path).tolerance_m
    check(tray, tol, strong=False)  # never outward; where a plane is not moved in, none can be
    moved = np.linalg.norm(np.asarray(shrink(tray, tol, own_normals=True).vertices) - np.asarray(tray.vertices), axis=1)
    n, faces = _normals(tray), np.asarray(tray.faces)
    up = np.zeros(len(moved), dtype=bool)
    down = np.zeros(len(moved), dtype=bool)
    up[faces[n[:, 2] > 1 - 1e-9].ravel()] = True
    down[faces[n[:, 2] < -1 + 1e-9].ravel()] = True
    folded = np.flatnonzero(up & down & (np.abs(np.asarray(tray.vertices)[:, 2] - tray.bounds[0, 2]) < 1e-9))
    assert len(folded) > 0 and np.all(moved[folded] == 0)
    assert np.count_nonzero(moved == 0) == len(folded)
