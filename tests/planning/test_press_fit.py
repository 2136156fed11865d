"""Press fits: the `press_fit` joint type (fcm), tool matching's `press` operation and its force
limit, the `press.pl` template, and the twin's alignment check (examples/bracket's pin)."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest

from compiler.cli import main as plc_main
from planning.cli import main
from vm.cli import main as plvm_main

BRACKET = Path(__file__).resolve().parents[2] / "examples" / "bracket"


def _copy(tmp_path: Path) -> Path:
    folder = tmp_path / "bracket"
    shutil.copytree(BRACKET, folder, ignore=shutil.ignore_patterns("*.md", "*.py"))
    return folder


def _plan(folder: Path, out: Path, *extra: str) -> list[str]:
    return ["plan", str(folder / "design.json"), "--cell", str(folder / "cell.json"), "--tooling", str(folder / "tooling.json"),
            "-o", str(out), "--sequence", "ABDC", "--json", *extra]


def _edit(path: Path, edit: object) -> None:
    data = json.loads(path.read_text())
    edit(data)  # type: ignore[operator]
    path.write_text(json.dumps(data))


def test_the_pin_is_pressed_with_its_force_and_tolerance(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "bop.json"
    assert main(_plan(BRACKET, out, "--no-reachability")) == 0
    capsys.readouterr()
    ops = json.loads(out.read_text())["operations"]
    press = [o for o in ops if o["kind"] == "press"]
    assert [(o["id"], o["parts"]) for o in press] == [("op14", ["C"])]
    prm = press[0]["parameters"]
    assert prm["force"] == 40.0 and prm["tolerance"] == 0.0005 and prm["insertion_direction"] == [0.0, 0.0, -1.0]
    assert [o["kind"] for o in ops].count("place") == 2  # the plate and the bracket are placed
    program = tmp_path / "a.pl"
    assert plc_main([str(out), "-o", str(program)]) == 0
    text = program.read_text()
    assert "operation press(" in text and "press_check(robot, part, force, tolerance)" in text
    assert plvm_main([str(program), "--backend", "null"]) == 0


def test_misaligned_press_fails_in_the_twin(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "bop.json"
    assert main(_plan(BRACKET, out)) == 0
    capsys.readouterr()

    def shift(data: dict) -> None:  # the TCP at the press 2 mm off the grasp the pin was picked with
        op = next(o for o in data["operations"] if o["kind"] == "press")
        op["parameters"]["grasp"]["position"][0] += 0.002

    _edit(out, shift)
    program, report = tmp_path / "a.pl", tmp_path / "r.json"
    assert plc_main([str(out), "-o", str(program)]) == 0
    # the kinematic twin: the press check finds the pin off its pose
    assert plvm_main([str(program), "--backend", "sim", "--report", str(report),
                      "--backend-option", "timeout=10", "--backend-option", "checks=kinematic"]) == 1
    rep = json.loads(report.read_text())
    failed = [s for s in rep["steps"] if s["status"] == "failed"]
    assert [s["name"] for s in failed] == ["op14 press C"]
    assert "part 'C' is 2.00 mm and 0.00 deg from its assembled pose (tolerance 0.5 mm): not aligned" in failed[0]["error"]
    # with the held-part check but no insertion physics, the pin already runs into B's hole rim on the way in
    assert plvm_main([str(program), "--backend", "sim", "--report", str(report), "--backend-option", "timeout=10",
                      "--backend-option", "insertion=kinematic"]) == 1
    rep = json.loads(report.read_text())
    failed = [s for s in rep["steps"] if s["status"] == "failed"]
    assert [s["name"] for s in failed] == ["op14 press C"]
    assert "part 'C' held by robot 'ur_right' penetrates part 'B'" in failed[0]["error"]
    # with the insertion physics (the default), the pin's end lands on the foot's top face and jams there: the
    # pin's end (z 22.5 - 12 = 10.5 mm at its pose) stops on the 8 mm foot (top at z 18 mm), 7.5 mm short
    assert plvm_main([str(program), "--backend", "sim", "--report", str(report), "--backend-option", "timeout=10"]) == 1
    rep = json.loads(report.read_text())
    failed = [s for s in rep["steps"] if s["status"] == "failed"]
    assert [s["name"] for s in failed] == ["op14 press C"]
    m = re.search(r"part 'C' held by robot 'ur_right' jammed on 'B': it went ([0-9.]+) of the 60.0 mm to its assembled "
                  r"pose \(([0-9.]+) mm short", failed[0]["error"])
    assert m is not None, failed[0]["error"]
    assert float(m.group(2)) == pytest.approx(7.5, abs=0.3)


def test_press_force_beyond_the_robot_fails_tool_matching(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _copy(tmp_path)
    _edit(folder / "design.json", lambda d: d["joints"][1].update(force=120.0))
    assert main(_plan(folder, tmp_path / "bop.json", "--no-reachability")) == 1
    row = json.loads(capsys.readouterr().out)["sequences"][0]
    assert row["cell_match"] is False
    assert row["reason"] == ("op14 press C (join F = A+B+C, base D): press fit j_bc needs 120 N; a UR5e presses up to 50 N "
                             "(its force sensing range): use a press, or an interference needing at most 50 N")


def test_press_fit_needs_axis_and_force(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _copy(tmp_path)
    _edit(folder / "design.json", lambda d: d["joints"][1].pop("force"))
    assert main(_plan(folder, tmp_path / "bop.json")) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "joints[1]" in err and "a press_fit joint needs 'axis'" in err
