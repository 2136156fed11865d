"""The screw test's cut on the moving side (`planning.screw`): the hull less the thread's
cylinder, the partner's triangles that reach it, and the whole hull against everything else.
Ground truth from dense sampling and manifold3d volumes, not from the code under test."""

from __future__ import annotations

from pathlib import Path

import manifold3d as mf
import numpy as np
import trimesh
from feas_corpus.make_corpus import Z_DOWN, _design, _j, _pose
from feas_corpus.shapes import cyl, helix, hex_prism, overlap_mm3, to_trimesh

from fcm.loaders import load_design
from planning.feasibility import FeasibilityChecker
from planning.screw import _frame, axis_distance, clipped_hull, outside_part, revolution_hull
from planning.sweep import SweptPart


def _radius(points: np.ndarray, origin: np.ndarray, axis: np.ndarray) -> np.ndarray:
    rel = points - origin
    return np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)


def test_axis_distance_is_each_triangles_nearest_point() -> None:
    rng = np.random.default_rng(7)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    origin = rng.normal(size=3)
    tri = origin + rng.normal(size=(300, 3, 3))
    tri[:20] = origin + np.outer(rng.normal(size=20), axis)[:, None, :] + rng.normal(size=(20, 3, 3)) * 0.3
    got = axis_distance(tri, origin, axis)
    n = 60  # barycentric grid: a point of the triangle within diameter / n of every point
    u, v = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    keep = u + v <= n
    bary = np.column_stack([u[keep], v[keep]]) / n
    for t, d in zip(tri, got, strict=True):
        pts = t[0] + bary[:, :1] * (t[1] - t[0]) + bary[:, 1:] * (t[2] - t[0])
        sampled = float(_radius(pts, origin, axis).min())
        diameter = max(np.linalg.norm(t[i] - t[j]) for i in range(3) for j in range(3))
        assert d <= sampled + 1e-12  # a lower bound of every point's distance
        assert d >= sampled - diameter / n - 1e-12  # and the nearest one's
    crossing = np.array([[origin - 0.1 * _frame(axis)[:, 0], origin + 0.1 * _frame(axis)[:, 0] + 0.1 * _frame(axis)[:, 1],
                          origin + 0.1 * _frame(axis)[:, 0] - 0.1 * _frame(axis)[:, 1]]])
    assert axis_distance(crossing, origin, axis)[0] == 0.0


def test_clipped_hull_is_the_hull_less_the_cylinder() -> None:
    nut = to_trimesh(hex_prism(24.0, 6.0, 19.0) - helix(7.55, 5.0, 20.0, 2.0, 0.6))
    origin, axis = np.zeros(3), np.array([0.0, 0.0, 1.0])
    hull = revolution_hull(nut, origin, axis)
    for radius in (7.0, 8.05, 10.0):
        cut = clipped_hull(nut, origin, axis, radius)
        # manifold3d hands back float32 vertices: within their rounding of the radius, never inside it
        assert _radius(np.asarray(cut.vertices), origin, axis).min() >= radius * (1 - 1e-6)
        inside = mf.Manifold.cylinder(40.0, radius, radius, 96).translate((0.0, 0.0, -10.0))
        solid = mf.Manifold(mf.Mesh(vert_properties=np.asarray(hull.vertices, dtype=np.float32),
                                    tri_verts=np.asarray(hull.faces, dtype=np.uint32)))
        expected = (solid - inside).volume()
        assert abs(cut.volume - expected) <= 2e-3 * expected


def test_outside_part_keeps_what_reaches_the_radius() -> None:
    bolt = to_trimesh(hex_prism(24.0, -10.0, 0.0) + helix(7.4, -1.0, 25.0, 2.0, 0.6))
    part = SweptPart.of(bolt)
    origin, axis = np.zeros(3), np.array([0.0, 0.0, 1.0])
    out = outside_part(part, origin, axis, 8.05)
    assert out is not None
    reach = _radius(part.tri.reshape(-1, 3), origin, axis).reshape(-1, 3).max(axis=1) >= 8.05
    assert sorted(map(tuple, np.round(out.tri.reshape(len(out.tri), -1), 9))) == \
        sorted(map(tuple, np.round(part.tri[reach].reshape(int(reach.sum()), -1), 9)))
    assert _radius(part.tri[~reach].reshape(-1, 3), origin, axis).max() < 8.05  # the rest lies inside
    assert outside_part(part, origin, axis, 100.0) is None


def test_a_cap_inside_the_thread_radius_traps_the_nut(tmp_path: Path) -> None:
    """A cap on the bolt's end, narrower than the thread, blocks the nut's way off: the nut's
    crests reach inside the cap's radius. Only the thread's partner is cut at the thread."""
    bolt = hex_prism(24.0, -10.0, 0.0) + helix(7.4, -1.0, 25.0, 2.0, 0.6)
    nut = hex_prism(24.0, 6.0, 19.0) - helix(7.55, 5.0, 20.0, 2.0, 0.6)
    cap = cyl(7.5, 25.0, 28.0, seg=64)
    path = _design(tmp_path, "capped bolt", {"bolt": bolt, "nut": nut, "cap": cap},
                   [("bolt", "bolt", _pose()), ("nut", "nut", _pose()), ("cap", "cap", _pose())],
                   [_j("bolt", "nut", Z_DOWN, "fastened", origin=[0.0, 0.0, 0.0], thread={"pitch": 0.002, "hand": "right"}),
                    _j("bolt", "cap", Z_DOWN)])
    # ground truth: after k whole turns the nut is where a translation by k pitches puts it
    assert overlap_mm3(nut.translate((0.0, 0.0, 8.0)), cap) > 1.0  # 4 turns up: into the cap
    assert overlap_mm3(nut.translate((0.0, 0.0, -8.0)), bolt) > 1.0  # 4 turns down: into the head
    assert overlap_mm3(nut.translate((0.0, 0.0, 10.0)), bolt) < 0.01  # 5 turns up along the thread: no more than rounding
    checker = FeasibilityChecker(load_design(path), path)
    trapped = checker.check(frozenset({"bolt", "cap"}), frozenset({"nut"}))
    assert not trapped.feasible and trapped.motion == "screw"
    assert trapped.blockers == {"+z": ("bolt",), "-z": ("cap",)}  # insertion from below: the head; from above: the cap
    free = checker.check(frozenset({"bolt"}), frozenset({"nut"}))
    assert free.feasible and free.free_directions == ((0.0, 0.0, -1.0),)


def test_screw_hull_is_tested_whole_against_a_washer_outside_the_thread(tmp_path: Path) -> None:
    """A washer clamped over the nut (outside the thread radius) blocks it like the cap."""
    bolt = hex_prism(24.0, -10.0, 0.0) + helix(7.4, -1.0, 25.0, 2.0, 0.6)
    nut = hex_prism(24.0, 6.0, 19.0) - helix(7.55, 5.0, 20.0, 2.0, 0.6)
    washer = cyl(15.0, 22.0, 24.0, seg=64) - cyl(8.5, 21.0, 25.0, seg=64)
    path = _design(tmp_path, "washer over nut", {"bolt": bolt, "nut": nut, "washer": washer},
                   [("bolt", "bolt", _pose()), ("nut", "nut", _pose()), ("washer", "washer", _pose())],
                   [_j("bolt", "nut", Z_DOWN, "fastened", origin=[0.0, 0.0, 0.0], thread={"pitch": 0.002, "hand": "right"}),
                    _j("bolt", "washer", Z_DOWN)])
    assert overlap_mm3(nut.translate((0.0, 0.0, 4.0)), washer) > 1.0
    checker = FeasibilityChecker(load_design(path), path)
    r = checker.check(frozenset({"bolt", "washer"}), frozenset({"nut"}))
    assert not r.feasible and r.blockers["-z"] == ("washer",)
    assert isinstance(checker.prepared_mesh("nut"), trimesh.Trimesh)
