"""`plvm --backend sim`: a pick-and-place program end to end, the BOP as context, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from sim_fixtures import CELL, DESIGN, TOOLING

from abilities.sim.backend import create_backend
from abilities.sim.context import SimSetupError
from planning.cli import main as aaplan_main
from vm.backends import get_factory
from vm.cli import main as plvm_main

PROGRAM = (Path(__file__).resolve().parents[1] / "programs" / "pick_place_a.pl").read_text(encoding="utf-8")


def options(*extra: str) -> list[str]:
    out: list[str] = []
    for kv in (f"cell={CELL}", f"design={DESIGN}", *extra):
        out += ["--backend-option", kv]
    return out


def test_registered_as_sim() -> None:
    assert get_factory("sim") is create_backend


def test_pick_and_place_program(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prog = tmp_path / "p.pl"
    prog.write_text(PROGRAM, encoding="utf-8")
    report = tmp_path / "r.json"
    code = plvm_main([str(prog), "--backend", "sim", *options(f"tooling={TOOLING}"), "--report", str(report)])
    assert code == 0, capsys.readouterr().err
    assert capsys.readouterr().out == "placed\n"
    r = json.loads(report.read_text())
    assert r["status"] == "completed"
    steps = {s["name"]: s for s in r["steps"]}
    assert steps["pick A"]["start"] == steps["pick screw"]["start"] == 0.0
    # the branches overlap: the run is shorter than the two branches one after the other
    right = steps["place A"]["end"] - steps["pick A"]["start"]
    left = steps["pick screw"]["end"] - steps["pick screw"]["start"]
    assert 0 < left < right and r["time"] == pytest.approx(right)
    # A ends on the assembly jig, 30 mm above it (the tooling's part pose)
    np.testing.assert_allclose(r["parts"]["A"]["position"], [0.0, 0.0, 0.78], atol=1e-6)
    np.testing.assert_allclose(r["parts"]["A"]["quaternion"], [1.0, 0.0, 0.0, 0.0], atol=1e-6)


def test_bop_gives_the_context(tmp_path: Path) -> None:
    bop = tmp_path / "bop.json"
    assert aaplan_main(["plan", str(DESIGN), "--cell", str(CELL), "--tooling", str(TOOLING), "-o", str(bop)]) == 0
    prog = tmp_path / "p.pl"
    prog.write_text('# bop: bop.json\nprogram "x" { print(1) }\n', encoding="utf-8")
    from_header = create_backend({"program": str(prog)})
    with_tooling = create_backend({"cell": str(CELL), "design": str(DESIGN), "tooling": str(TOOLING)})
    assert from_header.ctx.bop is not None and from_header.ctx.tooling is None
    for part in ("A", "B", "C"):
        np.testing.assert_allclose(from_header.ctx.part_assembly_pose(part).matrix(),
                                   with_tooling.ctx.part_assembly_pose(part).matrix(), atol=1e-8)
    for f in ("s_ab1", "s_bc2"):
        np.testing.assert_allclose(from_header.ctx.fastener_pose(f).matrix(),
                                   with_tooling.ctx.fastener_pose(f).matrix(), atol=1e-8)
    np.testing.assert_allclose(from_header.ctx.jig_part_pose("jig_b", "B").matrix(),
                               with_tooling.ctx.jig_part_pose("jig_b", "B").matrix(), atol=1e-8)


def test_missing_context_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prog = tmp_path / "p.pl"
    prog.write_text('program "x" { print(1) }\n', encoding="utf-8")
    assert plvm_main([str(prog), "--backend", "sim"]) == 2
    err = capsys.readouterr().err
    assert "backend 'sim' could not start" in err and "needs a cell and a design" in err
    assert "Traceback" not in err
    with pytest.raises(SimSetupError, match="design missing"):
        create_backend({"cell": str(CELL)})


def test_bad_files_are_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prog = tmp_path / "p.pl"
    prog.write_text('program "x" { print(1) }\n', encoding="utf-8")
    bad = tmp_path / "cell.json"
    bad.write_text('{"kind": "cell", "name": "c", "robots": [{"id": "r"}]}', encoding="utf-8")
    assert plvm_main([str(prog), "--backend", "sim", "--backend-option", f"cell={bad}",
                      "--backend-option", f"design={DESIGN}"]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: robots[0].base:" in err and "Traceback" not in err
    assert plvm_main([str(prog), "--backend", "sim", "--backend-option", f"bop={tmp_path / 'none.json'}"]) == 2
    assert "none.json" in capsys.readouterr().err
    assert plvm_main([str(prog), "--backend", "sim", *options("timeout=soon")]) == 2
    assert "timeout='soon': expected a number of seconds" in capsys.readouterr().err


def test_runtime_failure_names_the_step(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prog = tmp_path / "p.pl"
    prog.write_text('program "x" {\n    step "reach far" {\n'
                    '        execute_trajectory("ur_left", plan_trajectory(get_cell_state(), "ur_left", pose(2, 0, 1)))\n'
                    '    }\n}\n', encoding="utf-8")
    report = tmp_path / "r.json"
    assert plvm_main([str(prog), "--backend", "sim", *options(), "--report", str(report)]) == 1
    err = capsys.readouterr().err
    assert "caused by: Unreachable: ur_left: target (2.0000, 0.0000, 1.0000) m unreachable: no IK solution" in err
    r = json.loads(report.read_text())
    assert r["status"] == "failed"
    assert r["steps"][0]["name"] == "reach far" and "out of reach" in r["steps"][0]["error"]
