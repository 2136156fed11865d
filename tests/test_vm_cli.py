"""`plvm` and `plc` command lines: exit codes, reports, disassembly, error text."""

from __future__ import annotations

import json
from pathlib import Path
from typing import ClassVar

import pytest

from compiler.cli import main as plc_main
from vm.backend import NullBackend
from vm.backends import (
    BACKENDS,
    LAZY_BACKENDS,
    UnknownBackend,
    available,
    get_factory,
    register_backend,
)
from vm.cli import main as plvm_main

PROGRAM = """\
operation unload(jig: str, part: str) {
    spawn_part(part, jig)
}
program "demo" {
    step "op1 unload A" { unload(jig: "jig_a", part: "A") }
    parallel {
        branch { step "op2 move" { execute_trajectory("ur_left", []) } }
        branch { step "op3 move" { execute_trajectory("ur_right", []) } }
    }
    print("assembled")
}
"""


def write(tmp_path: Path, text: str, name: str = "p.pl") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_run_null_backend_with_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prog = write(tmp_path, PROGRAM)
    report = tmp_path / "report.json"
    assert plvm_main([str(prog), "--backend", "null", "--report", str(report)]) == 0
    assert capsys.readouterr().out == "assembled\n"
    data = json.loads(report.read_text())
    assert data["status"] == "completed"
    assert [(s["name"], s["status"], s["error"]) for s in data["steps"]] == [
        ("op1 unload A", "completed", None), ("op2 move", "completed", None), ("op3 move", "completed", None)]
    assert data["parts"] == {"A": {"position": [0.0, 0.0, 0.0], "quaternion": [1.0, 0.0, 0.0, 0.0]}}
    calls = [(c["name"], c["branch"], c["start"], c["end"]) for c in data["calls"]]
    assert calls == [("spawn_part", "", 0.0, 0.0), ("execute_trajectory", "1", 0.0, 1.0),
                     ("execute_trajectory", "2", 0.0, 1.0)]
    assert data["calls"][1]["args"] == {"robot": "ur_left", "trajectory": []}


def test_runtime_failure_exits_1_with_pl_traceback(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prog = write(tmp_path, 'proc f() {\n    fail "no part in jig"\n}\nprogram "p" {\n    step "s1" { f() }\n}\n')
    report = tmp_path / "r.json"
    assert plvm_main([str(prog), "--report", str(report)]) == 1
    err = capsys.readouterr().err
    assert f"{prog}:2:5: no part in jig" in err
    assert f"{prog}:5:17: in <program>" in err and "in step 's1'" in err
    data = json.loads(report.read_text())
    assert data["status"] == "failed"
    assert data["steps"] == [{"name": "s1", "status": "failed", "error": "no part in jig", "branch": "",
                              "start": 0.0, "end": 0.0}]


@pytest.mark.parametrize(("text", "message"), [
    ("let x = (1 +\n", ":1:13: syntax error: unexpected end of line"),
    ("exectue_trajectory(\"r\", [])\n", ":1:1: unknown proc or ability 'exectue_trajectory'; did you mean 'execute_trajectory'?"),
    ("let a = 1\na = 2\n", ":2:1: cannot assign to 'a'"),
])
def test_bad_input_exits_2_with_caret(tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, message: str) -> None:
    prog = write(tmp_path, text)
    assert plvm_main([str(prog)]) == 2
    err = capsys.readouterr().err
    assert str(prog) + message in err
    assert "^" in err and "Traceback" not in err


def test_unreadable_file_and_unknown_backend_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert plvm_main([str(tmp_path / "missing.pl")]) == 2
    assert "cannot read" in capsys.readouterr().err
    prog = write(tmp_path, "print(1)\n")
    assert plvm_main([str(prog), "--backend", "nosuch"]) == 2
    assert "unknown backend 'nosuch'; available: null" in capsys.readouterr().err
    (tmp_path / "bin.pl").write_bytes(b"\xff\xfe\x00")
    assert plvm_main([str(tmp_path / "bin.pl")]) == 2


def test_disasm(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prog = write(tmp_path, "proc f(x: int) -> int {\n    return x + 1\n}\nprint(f(1))\n")
    assert plvm_main(["--disasm", str(prog)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("; PL bytecode version 1")
    assert "proc f (params=1, locals=1)" in out
    assert "CHECK_TYPE     0 int" in out and "CALL           f argc=1" in out and "HALT" in out


def test_backend_registry() -> None:
    made: list[object] = []

    def factory(options: object) -> NullBackend:
        made.append(options)
        return NullBackend()

    register_backend("test-null", factory)
    LAZY_BACKENDS["test-broken"] = "no_such_module_here:create_backend"
    try:
        assert get_factory("test-null") is factory
        assert {"null", "test-null", "test-broken", "sim", "ur"} <= set(available())
        with pytest.raises(UnknownBackend, match="backend 'test-broken' is not available"):
            get_factory("test-broken")
    finally:
        BACKENDS.pop("test-null")
        LAZY_BACKENDS.pop("test-broken")


def test_plc_check_and_fmt(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = write(tmp_path, PROGRAM, "good.pl")
    assert plc_main(["--check", str(good)]) == 0
    bad = write(tmp_path, "plan_trajectory(1)\n", "bad.pl")
    assert plc_main(["--check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "missing arguments 'robot', 'target'" in err
    messy = write(tmp_path, "let   x=1 # one\nif x>0 {print( x )}\n", "messy.pl")
    assert plc_main(["fmt", str(messy)]) == 0
    assert capsys.readouterr().out == "let x = 1  # one\nif x > 0 {\n    print(x)\n}\n"
    assert plc_main(["fmt", "--check", str(messy)]) == 1
    assert plc_main(["fmt", "--write", str(messy)]) == 0
    assert plc_main(["fmt", "--check", str(messy)]) == 0


class _ClosingNull(NullBackend):
    """A null backend that records when plvm closes it."""

    closed: ClassVar[list[float]] = []

    def close(self) -> None:
        _ClosingNull.closed.append(self.now())


def test_failed_run_lists_steps_never_reached_and_closes_the_backend(tmp_path: Path) -> None:
    prog = write(tmp_path, """\
program "p" {
    step "s1" { spawn_part("A", "jig_a") }
    step "s2" { fail "the second step fails" }
    step "s3" { spawn_part("B", "jig_b") }
}
""")
    _ClosingNull.closed.clear()
    register_backend("test-closing", lambda options: _ClosingNull())
    try:
        report = tmp_path / "r.json"
        assert plvm_main([str(prog), "--backend", "test-closing", "--report", str(report)]) == 1
    finally:
        BACKENDS.pop("test-closing")
    rep = json.loads(report.read_text(encoding="utf-8"))
    assert [(s["name"], s["status"]) for s in rep["steps"]] == [("s1", "completed"), ("s2", "failed"), ("s3", "not_run")]
    assert "the second step fails" in rep["steps"][1]["error"]
    assert len(_ClosingNull.closed) == 1
    assert not list(tmp_path.glob(".*.tmp"))  # the report went through a temporary file
