"""Insertion directions beyond the axes (`planning.free_cone`): the contacts' local free cone.

Ground truth for the three corpus cases whose only way out is not a coordinate axis comes
from the corpus oracle (exact manifold3d overlap volumes at 0.5 mm steps, which does not use
planning/feasibility.py): the directions known free by construction are free, every axis is
blocked, and directions a few degrees off the free ones are blocked too (so the oracle is not
free everywhere). The checker must then find each known free direction (within 0.01 deg) and
block every axis. The cone itself is tested on hand-made normals.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import manifold3d as mf
import numpy as np
import pytest
import trimesh
from feas_corpus import cone_shapes
from feas_corpus.make_corpus import CASES, build
from feas_corpus.oracle import AXES, Oracle

from fcm.loaders import load_design
from planning.cli import main
from planning.contact_faces import contact_normals
from planning.feasibility import FeasibilityChecker, FeasibilityOptions
from planning.free_cone import MAX_CANDIDATES, cone_removals

KNOWN = {"dovetail_30": cone_shapes.dovetail_30, "slanted_bore": cone_shapes.slanted_bore,
         "wedge_pocket": cone_shapes.wedge_pocket}
"""Case -> its shapes, whose third item is the removal directions free by construction."""
SAME = math.cos(math.radians(0.01))


def _neg(v: Any) -> tuple[float, float, float]:
    return (-float(v[0]) + 0.0, -float(v[1]) + 0.0, -float(v[2]) + 0.0)


def _tilt(v: tuple[float, float, float], deg: float) -> tuple[float, float, float]:
    """`v` turned by `deg` towards a direction perpendicular to it (towards y, or z if v is
    along y)."""
    a = np.asarray(v, dtype=float)
    side = np.array([0.0, 1.0, 0.0]) if abs(a[1]) < 0.9 else np.array([0.0, 0.0, 1.0])
    side = side - (side @ a) * a
    side /= np.linalg.norm(side)
    out = math.cos(math.radians(deg)) * a + math.sin(math.radians(deg)) * side
    return (float(out[0]), float(out[1]), float(out[2]))


@pytest.fixture(scope="module")
def cases(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    return build(tmp_path_factory.mktemp("cone"), list(KNOWN))


@pytest.mark.parametrize("name", list(KNOWN))
def test_oracle_ground_truth(cases: dict[str, Path], name: str) -> None:
    """Independent of the checker: the known removal directions are free, every axis and
    every direction 3 deg off a known one is blocked (exact overlap volumes)."""
    oracle = Oracle(cases[name], CASES[name].step, CASES[name].threshold)
    known = KNOWN[name]()[2]
    assert all(oracle.pair_free("moving", "base", u) for u in known)
    assert not any(oracle.pair_free("moving", "base", a) for a in AXES)
    assert not any(oracle.pair_free("moving", "base", _tilt(u, 3.0)) for u in known)


@pytest.mark.parametrize("name", list(KNOWN))
def test_checker_finds_the_known_directions(cases: dict[str, Path], name: str) -> None:
    checker = FeasibilityChecker(load_design(cases[name]), cases[name])
    base, moving = frozenset(["base"]), frozenset(["moving"])
    r = checker.check(base, moving)
    assert r.feasible and r.motion == "translate"
    assert all(checker.sweep(base, moving, a) for a in AXES), "every axis is blocked"
    for u in KNOWN[name]()[2]:
        d = _neg(u)  # removal along u = insertion along -u
        assert any(float(np.dot(d, f)) >= SAME for f in r.free_directions), (u, r.free_directions)
    assert r.direction is not None and not any(float(np.dot(r.direction, a)) > 0.999 for a in AXES)
    # the other way round (the base taken off the moving part) is the same motion reversed
    back = checker.check(moving, base)
    assert back.feasible and all(any(float(np.dot(u, f)) >= SAME for f in back.free_directions) for u in KNOWN[name]()[2])


def test_without_the_cone_the_dovetail_is_infeasible_and_the_paper_method_has_none(cases: dict[str, Path]) -> None:
    path = cases["dovetail_30"]
    base, moving = frozenset(["base"]), frozenset(["moving"])
    off = FeasibilityChecker(load_design(path), path, FeasibilityOptions(cone=False))
    assert not off.check(base, moving).feasible and off.directions(base, moving) == list(AXES)
    paper = FeasibilityChecker(load_design(path), path, FeasibilityOptions(method="paper"))
    assert paper.directions(base, moving) == list(AXES)  # (its step jumps the lips: "free" along -z)


def test_json_and_explain_report_the_cone_directions(cases: dict[str, Path], capsys: pytest.CaptureFixture[str]) -> None:
    path = cases["dovetail_30"]
    assert main(["sequences", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["feasible_count"] == data["count"] == 2
    join = data["sequences"][0]["joins"][0]
    u = (math.cos(math.radians(30)), math.sin(math.radians(30)), 0.0)
    free = [tuple(d) for d in join["free_directions"]]
    assert len(free) == 2 and all(any(abs(float(np.dot(f, s * np.asarray(u)))) >= SAME for f in free) for s in (1, -1))
    assert main(["sequences", str(path), "--explain"]) == 0
    err = capsys.readouterr().err
    assert "free: (0.866, 0.5, 0), (-0.866, -0.5, 0)" in err and "inserted along +x: blocked by base" in err


def test_dovetail_through_a_square_block(tmp_path: Path) -> None:
    base, moving, known = cone_shapes.dovetail_30(square_block=True)
    from feas_corpus.make_corpus import _cone_case

    path = _cone_case(tmp_path / "square", "dovetail through a square block", lambda: (base, moving, known))
    oracle = Oracle(path, 0.0005)
    assert oracle.pair_free("moving", "base", known[0])  # the slide is free (exact overlap volumes)
    r = FeasibilityChecker(load_design(path), path).check(frozenset(["base"]), frozenset(["moving"]))
    assert r.feasible


# -- the cone on hand-made contact normals (removal directions) ----------------------------

def _set(dirs: list[tuple[float, float, float]]) -> set[tuple[float, ...]]:
    return {tuple(round(c, 6) + 0.0 for c in d) for d in dirs}


def test_cone_of_one_face_is_its_normal() -> None:
    n = np.array([[1.0, 0.0, 1.0]]) / math.sqrt(2)
    assert _set(cone_removals(n)) == _set([(math.sqrt(0.5), 0.0, math.sqrt(0.5))])


def test_cone_of_a_dovetail_is_the_slide_line() -> None:
    a = math.radians(71.6)
    normals = np.array([[0.0, 0.0, 1.0], [math.sin(a), 0.0, -math.cos(a)], [-math.sin(a), 0.0, -math.cos(a)]])
    assert _set(cone_removals(normals)) == _set([(0.0, 1.0, 0.0), (0.0, -1.0, 0.0)])


def test_cone_of_a_corner_has_its_edges_and_centre() -> None:
    got = cone_removals(np.eye(3))
    s = 1 / math.sqrt(3)
    assert got[0] == pytest.approx((s, s, s))  # central first
    assert _set(got) == _set([(s, s, s), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)])


def test_cone_of_a_v_pocket_closed_at_its_ends() -> None:
    f1, f2 = (math.radians(20), math.radians(70))
    n1 = (-math.sin(f1), 0.0, math.cos(f1))  # the flank along 20 deg: its normal points into the notch
    n2 = (math.sin(f2), 0.0, -math.cos(f2))
    got = cone_removals(np.array([n1, n2, (0.0, 1.0, 0.0), (0.0, -1.0, 0.0)]))
    c = (math.cos(math.radians(45)), 0.0, math.sin(math.radians(45)))
    assert _set(got) == _set([c, (math.cos(f1), 0.0, math.sin(f1)), (math.cos(f2), 0.0, math.sin(f2))])


def test_fully_held_part_has_no_cone_and_many_normals_are_bounded() -> None:
    assert cone_removals(np.vstack([np.eye(3), -np.eye(3)])) == []
    assert cone_removals(np.zeros((0, 3))) == []
    ring = np.array([[math.cos(t), math.sin(t), -0.2] for t in np.linspace(0, 2 * math.pi, 200, endpoint=False)])
    assert len(cone_removals(ring)) <= MAX_CANDIDATES  # a cone narrowing upwards: rays and centre, bounded


def _solid(m: mf.Manifold) -> trimesh.Trimesh:
    out = m.to_mesh()
    return trimesh.Trimesh(np.asarray(out.vert_properties)[:, :3] / 1000.0, np.asarray(out.tri_verts))


def test_contact_normals_point_out_of_the_base_and_need_contact() -> None:
    plate = _solid(mf.Manifold.cube((40.0, 40.0, 5.0)).translate((-20.0, -20.0, -5.0)))
    cube = _solid(mf.Manifold.cube((10.0, 10.0, 10.0)).translate((-5.0, -5.0, 0.0)))
    lifted = _solid(mf.Manifold.cube((10.0, 10.0, 10.0)).translate((-5.0, -5.0, 1.0)))
    n = contact_normals(cube, plate, 1e-4)
    assert n.round(9).tolist() == [[0.0, 0.0, 1.0]]  # the plate's top face, out of the plate
    assert contact_normals(plate, cube, 1e-4).round(9).tolist() == [[0.0, 0.0, -1.0]]
    assert len(contact_normals(lifted, plate, 1e-4)) == 0  # 1 mm apart, gap 0.1 mm


@pytest.mark.parametrize("name", list(KNOWN))
def test_dense_path_gives_the_same_verdict(cases: dict[str, Path], name: str) -> None:
    """`feasible_masks` (the bit-mask path of dense AND/OR graphs) tries the cone's directions
    once every axis is blocked, so its verdict is `check`'s."""
    checker = FeasibilityChecker(load_design(cases[name]), cases[name])
    order = ["base", "moving"]
    assert checker.feasible_masks(0b01, 0b10, order) and checker.feasible_masks(0b10, 0b01, order)
    off = FeasibilityChecker(load_design(cases[name]), cases[name], FeasibilityOptions(cone=False))
    assert not off.feasible_masks(0b01, 0b10, order)


@pytest.mark.parametrize("design", ["paper_profiles/design_v1.json", "paper_profiles/design_v2.json", "plate_stack/design.json"])
def test_examples_are_the_same_with_and_without_the_cone(design: str) -> None:
    """The paper's experiment and the plate stack do not change: same sequences counted
    feasible, and every join the same free directions (their contact cones are spanned by
    the axes, or are {0})."""
    path = Path(__file__).resolve().parents[2] / "examples" / design
    if not path.is_file():
        pytest.skip(f"{path} absent")
    from planning.analysis import SequenceOptions, analyse_sequences

    runs = [analyse_sequences(load_design(path), SequenceOptions(check=FeasibilityOptions(cone=c)), limit=0, design_file=path)
            for c in (True, False)]
    assert runs[0].feasible_count == runs[1].feasible_count and runs[0].count == runs[1].count
    on, off = ({k: (r.feasible, r.direction, r.free_directions) for k, r in run.results.items()} for run in runs)
    assert on == off and len(on) > 0
