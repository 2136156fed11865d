"""Screw-hole access at planning time: the access corridor against the parts present."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import manifold3d as mf
import pytest
from sequence_fixtures import PAPER, box, from_manifold, write_design

from fcm.loaders import load_design
from planning.cli import main
from planning.fastener_access import (
    ACCESS_RADIUS,
    AccessOptions,
    FastenerAccess,
    FastenerAccessError,
)

V1, V2, CELL, TOOLING = (PAPER / f for f in ("design_v1.json", "design_v2.json", "cell.json", "tooling.json"))
DOWN = [0.0, 1.0, 0.0, 0.0]  # hole +z (approach) pointing down, -z of the assembly frame
paper = pytest.mark.skipif(not all(p.is_file() for p in (V1, V2, CELL, TOOLING)),
                           reason="examples/paper_profiles is not complete")


def _with_fasteners(path: Path, holes: dict[str, tuple[float, float, float]], joint: str = "j0") -> Path:
    """Add one M5 fastener per hole (id -> entry position [m], approach straight down)."""
    data = json.loads(path.read_text())
    data["fasteners"] = [{"id": fid, "model": "M5x20", "joint": joint, "pose": {"position": list(p), "quaternion": DOWN}}
                         for fid, p in holes.items()]
    path.write_text(json.dumps(data))
    return path


def _plate_design(tmp_path: Path, holes: dict[str, tuple[float, float, float]]) -> FastenerAccess:
    """Base plate P (z 0..0.01 m); cover Q on P's top over x -0.05..-0.01 (z 0.01..0.02)."""
    parts = {"P": box((0.1, 0.1, 0.01), (0.0, 0.0, 0.005)), "Q": box((0.04, 0.1, 0.01), (-0.03, 0.0, 0.015))}
    design = load_design(_with_fasteners(write_design(tmp_path, parts, [("P", "Q")]), holes))
    return FastenerAccess(design)


def test_plate_over_the_hole_blocks_it_and_a_moved_hole_is_free(tmp_path: Path) -> None:
    access = _plate_design(tmp_path, {"under_q": (-0.03, 0.0, 0.01), "moved": (0.03, 0.0, 0.01)})
    under, moved = (access.design.fasteners[i] for i in (0, 1))
    assert access.check(under, ["P", "Q"]).blockers == ("Q",)
    assert access.check(under, ["P"]).free  # before Q is placed the hole is open
    assert access.check(moved, ["P", "Q"]).free
    with pytest.raises(FastenerAccessError) as info:
        access.require(under, ["P", "Q"], "op9 fasten under_q (join R = P+Q, base P)")
    assert info.value.reason == ("op9 fasten under_q (join R = P+Q, base P): hole covered by part Q "
                                 "(access corridor 100 mm along the approach axis)")
    assert info.value.result.blockers == ("Q",)
    assert any("move under_q to a hole not covered by part Q" in s for s in info.value.would_pass_with)


def test_corridor_radius_decides_near_an_edge(tmp_path: Path) -> None:
    """Q's edge at x = -0.01: 6.5 mm from the axis is clear of a 6 mm corridor, 5 mm is not."""
    access = _plate_design(tmp_path, {"clear": (-0.01 + 0.0065, 0.0, 0.01), "close": (-0.01 + 0.005, 0.0, 0.01)})
    clear, close = access.design.fasteners
    assert access.check(clear, ["P", "Q"]).free
    assert access.check(close, ["P", "Q"]).blockers == ("Q",)
    thin = FastenerAccess(access.design, options=AccessOptions(radius=0.004))
    assert thin.check(close, ["P", "Q"]).free


def _counterbored(tmp_path: Path, bore_radius: float) -> FastenerAccess:
    """Block K (0.04 m cube, top at z 0.04) with a counterbore 20 mm deep of `bore_radius` [m]
    on its top; the hole entry at the counterbore's floor, approach down; Q a plate above."""
    cube = mf.Manifold.cube((0.04, 0.04, 0.04), True).translate((0.0, 0.0, 0.02))
    bore = mf.Manifold.cylinder(0.021, bore_radius, bore_radius, 64).translate((0.0, 0.0, 0.02))
    parts = {"K": from_manifold(cube - bore), "Q": box((0.04, 0.04, 0.01), (0.1, 0.0, 0.045))}
    path = write_design(tmp_path, parts, [("K", "Q")])
    return FastenerAccess(load_design(_with_fasteners(path, {"s": (0.0, 0.0, 0.02)})))


def test_corridor_touching_only_its_own_hole_walls_is_free(tmp_path: Path) -> None:
    access = _counterbored(tmp_path / "wide", ACCESS_RADIUS)
    assert access.check(access.design.fasteners[0], ["K", "Q"]).free


def test_counterbore_narrower_than_the_corridor_blocks(tmp_path: Path) -> None:
    access = _counterbored(tmp_path / "narrow", 0.004)
    assert access.check(access.design.fasteners[0], ["K", "Q"]).blockers == ("K",)


def test_corridor_inside_a_solid_is_blocked(tmp_path: Path) -> None:
    """No surface crossed: the containment test catches it."""
    parts = {"P": box((0.3, 0.3, 0.3), (0.0, 0.0, 0.0)), "Q": box((0.02, 0.02, 0.02), (0.0, 0.0, 0.16))}
    design = load_design(_with_fasteners(write_design(tmp_path, parts, [("P", "Q")]), {"s": (0.0, 0.0, -0.1)}))
    access = FastenerAccess(design)
    assert access.check(design.fasteners[0], ["P", "Q"]).blockers == ("P",)


def test_bad_options_and_unknown_parts(tmp_path: Path) -> None:
    access = _plate_design(tmp_path, {"s": (0.03, 0.0, 0.01)})
    with pytest.raises(KeyError, match="'Z'"):
        access.check(access.design.fasteners[0], ["P", "Z"])
    for bad in (AccessOptions(length=0.0), AccessOptions(radius=0.0005), AccessOptions(offset=-0.001)):
        with pytest.raises(ValueError, match="access corridor needs"):
            FastenerAccess(access.design, options=bad)


@paper
def test_paper_v2_holes() -> None:
    """v2: the A-B screws go down into B's top, which C covers; the B-C screws are open."""
    access = FastenerAccess(load_design(V2))
    by_id = {f.id: f for f in access.design.fasteners}
    for fid in ("s_ab1", "s_ab2"):
        assert access.check(by_id[fid], ["A", "B"]).free
        assert access.check(by_id[fid], ["A", "B", "C"]).blockers == ("C",)
    for fid in ("s_bc1", "s_bc2"):
        assert access.check(by_id[fid], ["A", "B", "C"]).free


@paper
def test_paper_v1_jig_side_holes_are_free_but_b_c_holes_face_a() -> None:
    """v1's A-B holes face the jig and table (not parts: free here); its B-C holes are in B's
    bottom, which lies on A's top."""
    access = FastenerAccess(load_design(V1))
    by_id = {f.id: f for f in access.design.fasteners}
    assert all(access.check(by_id[f], ["A", "B", "C"]).free for f in ("s_ab1", "s_ab2"))
    assert all(access.check(by_id[f], ["A", "B", "C"]).blockers == ("A",) for f in ("s_bc1", "s_bc2"))
    assert access.check(by_id["s_bc1"], ["B", "C"]).free


def _plan(capsys: pytest.CaptureFixture[str], tmp_path: Path, design: Path, *extra: str) -> dict[str, Any]:
    code = main(["plan", str(design), "--cell", str(CELL), "--tooling", str(TOOLING), "-o", str(tmp_path / "bop.json"),
                 "--json", *extra])
    result: dict[str, Any] = json.loads(capsys.readouterr().out)
    assert code == (0 if result["chosen"] else 1)
    return {r["notation"]: r for r in result["sequences"]}


@paper
def test_plan_v2_fails_sequences_driving_a_b_screws_under_c(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rows = _plan(capsys, tmp_path, V2, "--fastener-access")
    assert rows["ABDC"]["cell_match"] and rows["ABDC"]["reason"] is None
    for seq in ("BCEA", "CBEA"):
        r = rows[seq]
        assert set(r) >= {"notation", "feasible", "cell_match", "reason"} and r["feasible"] and not r["cell_match"]
        assert r["reason"].endswith("fasten s_ab1 (join F = A+B+C, base E): hole covered by part C "
                                    "(access corridor 100 mm along the approach axis)"), r["reason"]
        assert r["would_pass_with"][0].startswith("drive s_ab1 before part C is placed (a sequence joining A+B first")
    without = _plan(capsys, tmp_path, V2)  # off: BCEA fails on the missing assembly jig, as before
    assert "no assembly jig" in without["BCEA"]["reason"]


@paper
def test_plan_v1_with_access_names_a_over_the_b_c_holes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rows = _plan(capsys, tmp_path, V1, "--fastener-access")
    assert not rows["ABDC"]["cell_match"]
    assert "fasten s_bc1 (join F = A+B+C, base D): hole covered by part A" in rows["ABDC"]["reason"]
    assert _plan(capsys, tmp_path, V1)["ABDC"]["cell_match"]  # off by default: the twin finds it
