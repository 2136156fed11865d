"""`plc`: linking from the command line, `--templates`, and bad inputs (one line, exit 2)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

from compiler.cli import main
from compiler.errors import BadValue, MissingParameter, ScheduleError, UnknownKind
from compiler.linker import link, link_file
from compiler.templates import TemplateSet, stdlib_dir
from fcm.loaders import load_bop

GOLDEN = Path(__file__).parent / "golden"
PAPER = GOLDEN / "paper_abdc.bop.json"
STD_KINDS = sorted(p.stem for p in stdlib_dir().glob("*.pl") if p.stem != "motion")


def _bop(tmp_path: Path, edit: Any) -> Path:
    data = json.loads(PAPER.read_text(encoding="utf-8"))
    edit(data)
    out = tmp_path / "bop.json"
    out.write_text(json.dumps(data), encoding="utf-8")
    return out


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def _one_line_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def test_writes_the_program_and_prints_it_without_o(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "assembly.pl"
    assert _run(capsys, str(PAPER), "-o", str(out)) == (0, "", "")
    code, stdout, _ = _run(capsys, str(PAPER))
    golden = (GOLDEN / "paper_abdc.pl").read_text(encoding="utf-8")
    # each names the BOP relative to where the program is: the output's folder, or the cwd
    here = Path(os.path.relpath(PAPER, Path.cwd())).as_posix()
    there = Path(os.path.relpath(PAPER, tmp_path)).as_posix()
    assert code == 0 and stdout == golden.replace("# bop: paper_abdc.bop.json", f"# bop: {here}")
    assert out.read_text(encoding="utf-8") == golden.replace("# bop: paper_abdc.bop.json", f"# bop: {there}")


def test_check_links_and_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _run(capsys, "--check", str(PAPER)) == (0, "", "")
    assert _run(capsys, str(PAPER), "--check", "-o", str(tmp_path / "a.pl")) == (0, "", "")
    assert not (tmp_path / "a.pl").exists()


def test_pl_check_and_fmt_still_work(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    stdlib = sorted(str(p) for p in stdlib_dir().glob("*.pl"))
    assert _run(capsys, "--check", *stdlib)[0] == 0
    assert _run(capsys, "fmt", "--check", *stdlib)[0] == 0
    bad = tmp_path / "bad.pl"
    bad.write_text("let x = \n", encoding="utf-8")
    code, _, err = _run(capsys, "--check", str(bad))
    assert code == 2 and "bad.pl:1:" in err


def test_unknown_kind_lists_the_known_templates(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bop = _bop(tmp_path, lambda d: d["operations"][3].update(kind="glue"))
    code, _, err = _run(capsys, str(bop))
    line = _one_line_error(err)
    assert code == 2
    assert f"{bop}: operations[3].kind: operation op4: unknown operation kind 'glue'" in line
    assert line.endswith("known templates: " + ", ".join(STD_KINDS))
    # a kind that is not a name is never looked up as a file
    assert main([str(_bop(tmp_path, lambda d: d["operations"][0].update(kind="../unload")))]) == 2
    assert "unknown operation kind '../unload'" in capsys.readouterr().err


def test_unknown_kind_through_the_api_with_a_partial_template_set(tmp_path: Path) -> None:
    (tmp_path / "unload.pl").write_text((stdlib_dir() / "unload.pl").read_text(), encoding="utf-8")
    ts = TemplateSet([tmp_path], include_stdlib=False)
    with pytest.raises(UnknownKind) as e:
        link(load_bop(PAPER), ts)
    assert (e.value.op_id, e.value.kind, e.value.known) == ("op4", "pick", ("unload",))


def test_missing_parameter_names_the_operation_and_the_parameter(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bop = _bop(tmp_path, lambda d: d["operations"][4]["parameters"].pop("grasp"))
    code, _, err = _run(capsys, str(bop))
    assert code == 2
    assert _one_line_error(err) == (f"plc: {bop}: operations[4].parameters: operation op5 (place): missing "
                                    "parameter 'grasp' required by template place.pl (stdlib)")
    with pytest.raises(MissingParameter) as e:
        link_file(bop)
    assert (e.value.op_id, e.value.parameter) == ("op5", "grasp")


@pytest.mark.parametrize(("param", "value", "expected"), [
    ("part_pose", 3, 'a pose {"position", "quaternion"}'),
    ("approach_distance", "far", "a number"),
    ("gripper", 7, "a string"),
    ("insertion_direction", {"x": 1}, "a list"),
])
def test_ill_typed_parameter_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str], param: str,
                                      value: Any, expected: str) -> None:
    bop = _bop(tmp_path, lambda d: d["operations"][4]["parameters"].update({param: value}))
    code, _, err = _run(capsys, str(bop))
    line = _one_line_error(err)
    assert code == 2 and f"operations[4].parameters.{param}: operation op5: parameter '{param}' must be {expected}" in line
    with pytest.raises(BadValue):
        link_file(bop)


def test_pose_with_a_bad_quaternion(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = {"position": [0, 0, 0], "quaternion": [2, 0, 0, 0]}
    bop = _bop(tmp_path, lambda d: d["operations"][3]["parameters"].update(grasp=bad))
    code, _, err = _run(capsys, str(bop))
    assert code == 2 and "parameter 'grasp' must be a pose" in _one_line_error(err) and "unit norm" in err


def test_dependency_on_the_same_level_is_a_schedule_error(tmp_path: Path) -> None:
    bop = _bop(tmp_path, lambda d: d["operations"][4].update(level=1))  # op5 depends on op4 (level 1)
    with pytest.raises(ScheduleError, match=r"operation op5 \(level 1\) depends on op4 \(level 1\)"):
        link_file(bop)


@pytest.mark.parametrize(("content", "expected"), [
    (None, "file not found"),
    ("{", "invalid JSON"),
    ('{"kind": "bop", "name": "x"}', "design"),
    ("[1, 2]", "object"),
])
def test_bad_bop_file_is_one_line_and_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                             content: str | None, expected: str) -> None:
    f = tmp_path / "bop.json"
    if content is not None:
        f.write_text(content, encoding="utf-8")
    code, _, err = _run(capsys, str(f))
    line = _one_line_error(err)
    assert code == 2 and line.startswith(f"plc: {f}") and expected in line


def test_unwritable_output_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, str(PAPER), "-o", str(tmp_path / "no" / "such" / "a.pl"))
    assert code == 2 and "cannot write" in _one_line_error(err)


def test_no_arguments_is_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main([])
    assert e.value.code == 2
