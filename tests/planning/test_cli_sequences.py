"""`aaplan sequences`: table, JSON, SVG, exit codes and bad input."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import manifold3d as mf
import pytest
from sequence_fixtures import PAPER, box, closed_box_design, from_manifold, write_design

from fcm.sequence import SequenceSet
from planning.cli import main


def paper() -> Path:
    path = PAPER / "design_v1.json"
    if not path.is_file():
        pytest.skip(f"{path} not written yet")
    return path


def test_json_is_the_fixed_form(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sequences", str(paper()), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["count"] == 8
    assert [s["notation"] for s in data["sequences"]] == ["ABDC", "BADC", "CABD", "CBAD", "BCEA", "CBEA", "ABCE", "ACBE"]
    assert all(s["feasible"] is True for s in data["sequences"])
    SequenceSet.model_validate(data)
    abdc = data["sequences"][0]["joins"]
    assert [(j["label"], j["base"], j["moving"], j["joints"]) for j in abdc] == [("D", "A", "B", ["j_ab"]), ("F", "D", "C", ["j_bc"])]


def test_table_and_limit(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sequences", str(paper()), "--limit", "3"]) == 0
    out = capsys.readouterr().out
    assert "ABDC" in out and "CABD" in out and "CBAD" not in out
    assert "8 sequences, 8 feasible; listed 3" in out


def test_svg_draws_parts_as_squares_and_subassemblies_as_circles(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    svg = tmp_path / "g.svg"
    assert main(["sequences", str(paper()), "--svg", str(svg), "--json"]) == 0
    root = ET.parse(svg).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    squares = [r for r in root.iter(ns + "rect") if r.get("width") != "100%"]
    texts = [t.text for t in root.iter(ns + "text")]
    assert len(squares) == 3
    assert {"A", "B", "C", "D", "E", "F"} <= set(texts)


def test_trapped_pin_table_names_the_blockers(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sequences", str(closed_box_design(tmp_path)), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    bad = [s for s in data["sequences"] if not s["feasible"]]
    assert len(bad) == 4
    msgs = [m for s in bad for j in s["joins"] if not j["feasible"] for m in j["blocked"]]
    assert "pin inserted along -z: blocked by lid" in msgs


def test_no_feasible_sequence_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # a pin sealed inside a hollow box: neither can be joined to the other
    shell = mf.Manifold.cube((0.1, 0.1, 0.1), True) - mf.Manifold.cube((0.06, 0.06, 0.06), True)
    parts = {"shell": from_manifold(shell), "pin": box((0.06, 0.02, 0.02))}
    path = write_design(tmp_path, parts, [("shell", "pin")])
    assert main(["sequences", str(path), "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["count"] == 2 and not any(s["feasible"] for s in data["sequences"])
    assert main(["sequences", str(path), "--no-feasibility", "--json"]) == 0
    capsys.readouterr()
    # the table does not claim feasibility it did not check
    assert main(["sequences", str(path), "--no-feasibility"]) == 0
    out = capsys.readouterr().out
    assert "feasibility not checked" in out and "2 feasible" not in out


def test_disconnected_design_exits_2_naming_groups(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    parts = {"A": box((0.1, 0.1, 0.1)), "B": box((0.1, 0.1, 0.1), (0.1, 0, 0)), "C": box((0.1, 0.1, 0.1), (0.5, 0, 0))}
    path = write_design(tmp_path, parts)
    assert main(["sequences", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "{A, B}; {C}" in err and str(path) in err


@pytest.mark.parametrize("args, expect", [
    (["--limit", "-1"], "--limit"), (["--substeps", "0"], "--substeps"), (["--tolerance", "-2"], "--tolerance"),
])
def test_bad_options_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], expect: str) -> None:
    parts = {"A": box((0.1, 0.1, 0.1)), "B": box((0.1, 0.1, 0.1), (0.1, 0, 0))}
    path = write_design(tmp_path, parts, [("A", "B")])
    assert main(["sequences", str(path), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: " + expect) and err.count("\n") == 1


def test_missing_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sequences", str(tmp_path / "nope.json")]) == 2
    assert "file not found" in capsys.readouterr().err
