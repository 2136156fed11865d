"""The exact sweep's shortcuts change no answer: box culling of rays, segments and swept quads
against brute force over every triangle (planning.sweep, planning.raycast)."""

from __future__ import annotations

import fcl
import numpy as np
import pytest
import trimesh

from planning.feasibility_paper import inside
from planning.raycast import boxes_meeting_any, ray_triangles, segment_pairs
from planning.sweep import SweptPart, contains, segments_cross, sweep_hits


def _crosses_brute(tri: np.ndarray, p0: np.ndarray, p1: np.ndarray) -> bool:
    t, _ = ray_triangles(tri, p0, p1 - p0, min_t=-1e-300, eps=1e-30)
    return bool(np.any(t <= 1))


@pytest.fixture(scope="module")
def part() -> SweptPart:
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.02)
    mesh.apply_translation([0.1, -0.05, 0.3])
    return SweptPart.of(mesh)


def test_segment_pairs_is_ray_triangles_row_by_row() -> None:
    rng = np.random.default_rng(1)
    tri = rng.uniform(-1, 1, (400, 3, 3))
    origin, direction = rng.uniform(-1, 1, (400, 3)), rng.uniform(-1, 1, (400, 3))
    t = segment_pairs(tri, origin, direction, eps=1e-30)
    for i in range(len(tri)):
        ti, _ = ray_triangles(tri[i:i + 1], origin[i], direction[i], min_t=-np.inf, eps=1e-30)
        assert (len(ti) == 1 and t[i] == ti[0]) or (len(ti) == 0 and np.isinf(t[i]))
    assert np.isfinite(t).sum() > 20  # the sample has crossings as well as misses


def test_culled_segments_give_the_brute_force_answer(part: SweptPart) -> None:
    rng = np.random.default_rng(2)
    centre = 0.5 * (part.lo + part.hi)
    hits = 0
    for _ in range(300):
        p0 = centre + rng.uniform(-0.03, 0.03, 3)
        p1 = p0 + rng.uniform(-0.03, 0.03, 3) * rng.choice([0.05, 1.0])
        brute = _crosses_brute(part.tri, p0, p1)
        assert segments_cross(part, p0[None], p1[None]) == brute
        hits += brute
    assert 30 < hits < 270


def test_culled_containment_is_the_parity_test(part: SweptPart) -> None:
    rng = np.random.default_rng(3)
    centre = 0.5 * (part.lo + part.hi)
    found = 0
    for p in centre + rng.uniform(-0.025, 0.025, (200, 3)):
        expected = inside(part.mesh, p)
        assert contains(part, p[None]) == expected
        found += expected
    assert 20 < found < 180


def test_culled_soup_finds_the_same_blockers_as_stepping() -> None:
    """A bar pulled along +x past a row of posts, some in its way and some beside it: the
    blockers are those a fine stepwise fcl sweep meets (independent of the swept volume)."""
    bar = SweptPart.of(trimesh.creation.box([0.02, 0.01, 0.01]))
    posts = {}
    for i, (y, z) in enumerate([(0.0, 0.0), (0.02, 0.0), (0.0, 0.012), (0.004, -0.004), (-0.03, 0.0)]):
        post = trimesh.creation.box([0.004, 0.004, 0.004])
        post.apply_translation([0.03 + 0.02 * i, y, z])
        posts[f"post{i}"] = SweptPart.of(post)
    found, _ = sweep_hits(bar, posts, (1.0, 0.0, 0.0))
    stepped = set()
    for name, post in posts.items():
        for s in np.arange(0.0, 0.2, 0.0005):
            bar.obj.setTranslation(np.array([s, 0.0, 0.0]))
            if fcl.collide(bar.obj, post.obj, fcl.CollisionRequest(), fcl.CollisionResult()):
                stepped.add(name)
                break
    bar.obj.setTranslation(np.zeros(3))
    assert set(found) == stepped == {"post0", "post3"}


def test_boxes_meeting_any_is_the_brute_force_answer() -> None:
    """The grid join of `boxes_meeting_any` against every pair of boxes, with boxes long along
    the dropped axis (as swept quads are) and boxes of very different sizes."""
    rng = np.random.default_rng(4)
    answered = 0
    for trial in range(120):
        n, m, drop = int(rng.integers(1, 250)), int(rng.integers(1, 250)), int(rng.integers(0, 3))
        alo = rng.uniform(0, 1, (n, 3))
        ahi = alo + rng.uniform(0, 0.05, (n, 3)) * rng.choice([0.1, 1.0, 4.0], (n, 1))
        ahi[:, drop] += rng.uniform(0, 1.5, n)
        blo = rng.uniform(-0.2, 1.1, (m, 3))
        bhi = blo + rng.uniform(0, 0.05, (m, 3))
        got = boxes_meeting_any(alo, ahi, blo, bhi, drop)
        want = np.array([np.any(np.all(alo[i] <= bhi, axis=1) & np.all(ahi[i] >= blo, axis=1)) for i in range(n)])
        if got is not None:  # None: too much work, the caller keeps every box
            answered += 1
            assert np.array_equal(got, want), trial
    assert answered > 100


@pytest.mark.parametrize("lid", [False, True])
def test_soup_culled_by_triangles_finds_what_stepping_finds(monkeypatch: pytest.MonkeyPatch, lid: bool) -> None:
    """A peg pulled up out of a tube with clearance (free), and under a lid (blocked):
    with the soups culled triangle by triangle (SOUP_CULL_FROM = 0) and without, the verdict
    is the one a fine stepwise fcl sweep gives, and the culled soup is the smaller."""
    import manifold3d as mf

    import planning.sweep as sweep

    def solid(m: trimesh.Trimesh) -> mf.Manifold:
        return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                   tri_verts=np.asarray(m.faces, dtype=np.uint32)))

    peg = trimesh.creation.cylinder(radius=0.004, height=0.03, sections=64)
    hole = trimesh.creation.cylinder(radius=0.0045, height=0.03, sections=64)
    tube = trimesh.creation.cylinder(radius=0.008, height=0.02, sections=64)
    cut = (solid(tube) - solid(hole)).to_mesh()
    others = {"tray": SweptPart.of(trimesh.Trimesh(np.asarray(cut.vert_properties)[:, :3], np.asarray(cut.tri_verts)))}
    if lid:
        cap = trimesh.creation.box([0.02, 0.02, 0.002])
        cap.apply_translation([0.0, 0.0, 0.03])
        others["lid"] = SweptPart.of(cap)
    moving = SweptPart.of(peg)
    stepped = set()
    for name, o in others.items():
        for s in np.arange(0.0, 0.06, 0.0005):
            moving.obj.setTranslation(np.array([0.0, 0.0, s]))
            if fcl.collide(moving.obj, o.obj, fcl.CollisionRequest(), fcl.CollisionResult()):
                stepped.add(name)
                break
    moving.obj.setTranslation(np.zeros(3))
    assert stepped == ({"lid"} if lid else set())
    real = sweep.fcl_object
    sizes: dict[int, int] = {}
    for cull_from in (0, 10**9):
        monkeypatch.setattr(sweep, "SOUP_CULL_FROM", cull_from)
        monkeypatch.setattr(sweep, "fcl_object", lambda v, f, c=cull_from: sizes.__setitem__(c, len(f)) or real(v, f))
        found, _ = sweep_hits(moving, others, (0.0, 0.0, 1.0))
        assert set(found) == stepped
    assert sizes.get(0, 0) < sizes[10**9]


def test_restricted_bvhs_give_the_whole_bvhs_answers() -> None:
    """Parts whose axis-aligned tests use BVHs of only the triangles near a partner
    (`SweptPart.restrict`) meet, along every axis and an oblique direction, exactly the parts
    that unrestricted copies meet; a partner box not listed gets the whole BVH."""
    rng = np.random.default_rng(5)
    meshes = {}
    for i in range(6):  # over one corner of a finely meshed plate, some touching it
        m = trimesh.creation.icosphere(subdivisions=3, radius=float(rng.uniform(0.01, 0.02)))
        m.apply_translation([*rng.uniform(-0.09, -0.04, 2), float(rng.uniform(-0.035, 0.0))])
        meshes[f"p{i}"] = m
    plate = trimesh.creation.box([0.2, 0.2, 0.01])
    for _ in range(4):
        plate = plate.subdivide()
    plate.apply_translation([0.0, 0.0, -0.06])
    meshes["plate"] = plate
    whole = {k: SweptPart.of(m) for k, m in meshes.items()}
    cut = {k: SweptPart.of(m) for k, m in meshes.items()}
    for k, part in cut.items():
        partners = [o for j, o in cut.items() if j != k]
        part.restrict(np.array([o.lo for o in partners]), np.array([o.hi for o in partners]))
    assert any(p.near is not None and not p.near[2].all() for p in cut.values())  # something was left out
    oblique = tuple(np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5]))
    blocked = 0
    for k in meshes:
        for w in [(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, -1.0), oblique]:
            a = sweep_hits(whole[k], {j: o for j, o in whole.items() if j != k}, w, start=True)[0]
            b = sweep_hits(cut[k], {j: o for j, o in cut.items() if j != k}, w, start=True)[0]
            assert a == b, (k, w)
            blocked += bool(a)
    assert 0 < blocked < 7 * len(meshes)
    far = cut["plate"]
    assert far.collider(np.array([0.0, 0.0, 1.0]), np.full(3, -1.0), np.full(3, 1.0)) is far.obj  # a box not listed


def test_restricted_bvh_keeps_what_a_partner_moving_along_an_axis_meets() -> None:
    """A cube above a narrow, finely meshed bar, wider than it (no corner of the cube is over
    the bar, so the segment tests cannot see the bar): lowered, it meets the bar, which only
    the bar's triangles under it (not overlapping the cube's box in height) can show."""
    bar = trimesh.creation.box([0.2, 0.004, 0.004])
    for _ in range(3):
        bar = bar.subdivide()
    cube = trimesh.creation.box([0.02, 0.02, 0.02])
    cube.apply_translation([0.05, 0.0, 0.02])
    parts = {"bar": SweptPart.of(bar), "cube": SweptPart.of(cube)}
    for k, part in parts.items():
        other = parts["cube" if k == "bar" else "bar"]
        part.restrict(other.lo[None], other.hi[None])
    assert parts["bar"].near is not None and 0 < parts["bar"].near[2].sum() < 0.2 * len(parts["bar"].tri)
    assert sweep_hits(parts["cube"], {"bar": parts["bar"]}, (0.0, 0.0, -1.0))[0] == ("bar",)
    assert sweep_hits(parts["cube"], {"bar": parts["bar"]}, (0.0, 0.0, 1.0))[0] == ()
