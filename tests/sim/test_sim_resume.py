"""`plvm --resume` on the sim backend starts from the twin the journal saved, not a fresh one."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from sim_fixtures import CELL, DESIGN, EXAMPLE, TOOLING
from test_sim_cli import PROGRAM, options

from abilities.sim.backend import SimBackend, from_files
from compiler.cli import main as plc_main
from planning.cli import main as aaplan_main
from vm.backend import StateMismatch
from vm.cli import main as plvm_main
from vm.journal_format import seal_all


def lines(journal: Path) -> list[dict[str, Any]]:
    return [json.loads(x) for x in journal.read_text().splitlines()]


def keep_until(journal: Path, step: str) -> dict[str, Any]:
    """Cut `journal` after the `completed` line of `step` (as a crash right then would
    leave it); returns that line."""
    kept: list[str] = []
    for raw in journal.read_text().splitlines(keepends=True):
        kept.append(raw)
        obj = json.loads(raw)
        if obj["event"] == "completed" and obj["step"] == step:
            journal.write_text("".join(kept))
            return obj
    raise AssertionError(f"no completed line for {step!r}")


def run(tmp_path: Path, *extra: str) -> tuple[int, dict[str, Any]]:
    prog, report = tmp_path / "p.pl", tmp_path / "r.json"
    if not prog.exists():
        prog.write_text(PROGRAM, encoding="utf-8")
    code = plvm_main([str(prog), "--backend", "sim", *options(f"tooling={TOOLING}"), "--report", str(report), *extra])
    return code, json.loads(report.read_text())


def test_resumed_step_finds_the_part_an_earlier_step_picked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    journal = tmp_path / "j.jsonl"
    code, first = run(tmp_path, "--journal", str(journal))
    assert code == 0, capsys.readouterr().err
    line = keep_until(journal, "pick A")
    state = line["state"]
    assert state["backend"] == "sim" and state["time"] == line["time"] > 0
    assert state["parts"]["A"]["robot"] == "ur_right" and state["parts"]["A"]["tool"] == "gripper"
    assert state["screw_on_bit"] == {"screwdriver": "M5x20"}  # "pick screw" completed earlier
    width = state["finger_width"]["gripper"]  # the opening the fingers closed to on A
    assert set(state["finger_width"]) == {"gripper"} and 0.0 < width < 0.085
    code, resumed = run(tmp_path, "--resume", str(journal))
    assert code == 0, capsys.readouterr().err
    status = {s["name"]: s["status"] for s in resumed["steps"]}
    assert status == {"unload A": "skipped", "pick A": "skipped", "pick screw": "skipped", "place A": "completed"}
    place = next(s for s in resumed["steps"] if s["name"] == "place A")
    first_place = next(s for s in first["steps"] if s["name"] == "place A")
    # the clock continues from the saved time; "place A" runs from where "pick A" left ur_right
    assert place["start"] == pytest.approx(line["time"])
    assert place["end"] - place["start"] == pytest.approx(first_place["end"] - first_place["start"], rel=0.05)
    np.testing.assert_allclose(resumed["parts"]["A"]["position"], [0.0, 0.0, 0.78], atol=1e-6)
    assert resumed["kpis"]["moving_time"]["ur_left"] == pytest.approx(first["kpis"]["moving_time"]["ur_left"])


def test_without_the_saved_state_the_resumed_step_fails(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The control: the same cut journal with its states removed resumes in a fresh twin."""
    journal = tmp_path / "j.jsonl"
    assert run(tmp_path, "--journal", str(journal))[0] == 0
    keep_until(journal, "pick A")
    journal.write_bytes(seal_all([{k: v for k, v in o.items() if k != "state"} for o in lines(journal)]))
    code, resumed = run(tmp_path, "--resume", str(journal))
    assert code == 1 and "part 'A' is not in the cell" in resumed["error"]["message"]


def test_state_saved_while_another_branch_moves(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """"pick screw" completes while ur_right is still on its way to A: the saved state has
    ur_right where it was then (neither home nor at A); resuming re-runs "pick A" from there."""
    journal = tmp_path / "j.jsonl"
    code, first = run(tmp_path, "--journal", str(journal))
    assert code == 0
    line = keep_until(journal, "pick screw")
    q = np.asarray(line["state"]["robots"]["ur_right"]["joints"])
    home = np.asarray(next(r.home for r in from_files(CELL, DESIGN).ctx.cell.robots if r.id == "ur_right"))
    assert np.linalg.norm(q - home) > 0.05
    assert line["state"]["robots"]["ur_right"]["moving_time"] == pytest.approx(line["time"])  # moving since 0 s
    assert "robot" not in line["state"]["parts"]["A"]  # not picked yet
    code, resumed = run(tmp_path, "--resume", str(journal))
    assert code == 0, capsys.readouterr().err
    status = {s["name"]: s["status"] for s in resumed["steps"]}
    assert status == {"unload A": "skipped", "pick screw": "skipped", "pick A": "completed", "place A": "completed"}
    np.testing.assert_allclose(resumed["parts"]["A"]["position"], first["parts"]["A"]["position"], atol=1e-6)


def test_paper_v1_fasten_fails_again_against_a_and_b(tmp_path: Path) -> None:
    """The paper's v1 program fails at `op10 fasten s_ab1` (A and B block ur_left);
    resumed, only op10 runs, and it fails the same way: A and B are where the run left them."""
    bop, prog, journal, report = (tmp_path / n for n in ("bop.json", "a.pl", "j.jsonl", "r.json"))
    assert aaplan_main(["plan", str(EXAMPLE / "design_v1.json"), "--cell", str(CELL), "--tooling", str(TOOLING),
                        "-o", str(bop), "--no-reachability"]) == 0
    assert plc_main([str(bop), "-o", str(prog)]) == 0
    if plvm_main([str(prog), "--backend", "sim", "--journal", str(journal)]) == 0:
        pytest.skip("the v1 program now completes: nothing fails to resume")
    assert plvm_main([str(prog), "--backend", "sim", "--resume", str(journal), "--report", str(report)]) == 1
    failed = [o for o in lines(journal) if o["event"] == "failed"]
    assert len(failed) == 2 and failed[0]["step"] == failed[1]["step"]
    assert failed[1]["error"] == failed[0]["error"] and failed[1]["time"] == failed[0]["time"]
    if failed[0]["step"] == "op10 fasten s_ab1":
        assert "-A," in failed[1]["error"] and "-B," in failed[1]["error"]
    r = json.loads(report.read_text())
    ran = [s["name"] for s in r["steps"] if s["status"] not in ("skipped", "not_run")]
    assert ran == [failed[0]["step"]]


def edit_state(journal: Path, change: Any) -> None:
    objs = lines(journal)
    for o in objs:
        if "state" in o:
            change(o["state"])
    journal.write_bytes(seal_all(objs))


@pytest.mark.parametrize(("change", "expected"), [
    (lambda s: s["robots"].update(ur_other=s["robots"].pop("ur_left")), "robots differ: saved ur_other, ur_right"),
    (lambda s: s["parts"].update(Z=s["parts"].pop("A")), "part 'Z' is not in the design"),
    (lambda s: s["parts"]["A"].update(jig="jig_z"), "jig 'jig_z' is not in cell 'two_ur5e_cell'"),
    (lambda s: s["screw_on_bit"].update(driver2="M5x20"), "the tool is not in cell"),
    (lambda s: s["finger_width"].update(screwdriver=0.01), "gripper 'screwdriver': the gripper holds no part"),
    (lambda s: s["finger_width"].update(gripper=-0.01), "a finger width must be a number of metres >= 0"),
    (lambda s: s["finger_width"].update(gripper=True), "a finger width must be a number of metres >= 0"),
    (lambda s: s["robots"]["ur_left"].update(joints=[0.0, 1.0]), "joints must be 6 finite numbers"),
    (lambda s: s.update(backend="ur"), "not a sim backend state"),
    (lambda s: s.pop("parts"), "malformed sim state"),
    (lambda s: s["parts"]["A"].update(pose=[0, 0, 0, 2, 0, 0, 0]), "unit norm"),
])
def test_a_state_that_does_not_fit_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                              change: Any, expected: str) -> None:
    journal = tmp_path / "j.jsonl"
    assert run(tmp_path, "--journal", str(journal), "--quiet")[0] == 0
    keep_until(journal, "pick A")
    edit_state(journal, change)
    before = journal.read_text()
    prog = tmp_path / "p.pl"
    assert plvm_main([str(prog), "--backend", "sim", *options(f"tooling={TOOLING}"), "--resume", str(journal)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"plvm: {journal}:") and "cannot resume" in err[0], err
    assert expected in err[0]
    assert journal.read_text() == before  # a refused resume leaves the journal as it was


def test_the_journal_is_bound_to_the_design_and_cell(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A journal of design v2 is refused on resume with design v1 (one line naming the
    journal's header, file unchanged); the header holds the hashes of the inputs."""
    journal = tmp_path / "j.jsonl"
    assert run(tmp_path, "--journal", str(journal))[0] == 0
    keep_until(journal, "pick A")
    header = lines(journal)[0]
    assert set(header["inputs"]) == {"design", "cell", "tooling"} and all(len(v) == 64 for v in header["inputs"].values())
    before = journal.read_bytes()
    capsys.readouterr()
    prog = tmp_path / "p.pl"
    code = plvm_main([str(prog), "--backend", "sim", "--backend-option", f"cell={CELL}", "--backend-option",
                      f"design={EXAMPLE / 'design_v1.json'}", "--backend-option", f"tooling={TOOLING}",
                      "--resume", str(journal)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert err[0].startswith(f"plvm: {journal}:1: cannot resume: made with another design (sha256 "), err
    assert journal.read_bytes() == before
    # without the tooling database it is refused too (the journal was made with one)
    code = plvm_main([str(prog), "--backend", "sim", *options(), "--resume", str(journal)])
    assert code == 2 and "the journal was made with a tooling" in capsys.readouterr().err
    assert journal.read_bytes() == before


def test_save_restore_round_trip(backend: SimBackend, call: Any) -> None:
    call("spawn_part", part="A", jig="jig_a")
    call("db_publish", topic="t", value={"p": call("get_robot_pose", robot="ur_left"), "n": [1, 2.5, "x"]})
    state = backend.save_state()
    json.dumps(state)  # serialisable
    fresh = from_files(CELL, DESIGN, tooling=TOOLING)
    fresh.restore_state(json.loads(json.dumps(state)))
    assert fresh.save_state() == state and fresh.now() == backend.now()
    assert fresh.services.db["t"]["p"] == backend.services.db["t"]["p"]
    with pytest.raises(StateMismatch, match="robots differ"):
        fresh.restore_state({**state, "robots": {}})
    assert fresh.save_state() == state  # a refused state changes nothing


def test_held_part_keeps_its_finger_opening(tmp_path: Path) -> None:
    """The width the gripper closed to on A comes back with the state (the scene draws the
    fingers there, not open); a state saved before `finger_width` existed still resumes."""
    journal = tmp_path / "j.jsonl"
    assert run(tmp_path, "--journal", str(journal), "--quiet")[0] == 0
    state = keep_until(journal, "pick A")["state"]
    fresh = from_files(CELL, DESIGN, tooling=TOOLING)
    fresh.restore_state(json.loads(json.dumps(state)))
    assert fresh.services.twin.finger_width == state["finger_width"] and fresh.save_state() == state
    old = from_files(CELL, DESIGN, tooling=TOOLING)
    old.restore_state({k: v for k, v in state.items() if k != "finger_width"})
    assert old.services.twin.finger_width == {} and old.save_state()["parts"] == state["parts"]
