"""The fused pairs of `vm.quicken` behave exactly as the instructions they fuse: same
output, instruction counts, budget errors at the same instruction, error messages and
positions, slice boundaries (parallel interleaving) and single-stepping."""

from __future__ import annotations

import io

import pytest

from vm.backend import NullBackend
from vm.bytecode import Executable
from vm.hooks import Stepper
from vm.machine import Machine
from vm.quicken import CMP_JUMP, FIRST_FUSED, LC_ADD, LL_LC, LLC_CMP_JUMP, SL_JUMP, SL_LL, quicken
from vm.run import compile_source

LOOP = 'program "p" {\n    var i = 0\n    while i < 3 {\n        i = i + 1\n    }\n    print(i)\n}\n'

PROGRAMS = {
    "loop": LOOP,
    "arith": """program "a" {
    var i = 0
    var s = 0
    var f = 0.5
    var t = "x"
    while i <= 6 {
        s = s + i % 4 * 3 - 1
        f = f * 2 + 1
        if i != 2 and i >= 1 and s > 0 or i == 5 { t = t + "y" }
        if f > 20 { t = t + "f" }
        i += 1
    }
    print(s, f, t)
}
""",
    "globals": "var s = 0\nfor i in range(5) {\n    s += i * 2 - 1\n}\nprint(s)\n",
    "proc": "proc f(a: int, b: int) -> int {\n    return a + b\n}\nvar i = 0\nvar s = 0\n"
            "while i < 4 {\n    s = f(s, i) % 1000\n    i = i + 1\n}\nprint(s)\n",
    "mod_zero": 'program "z" {\n    var i = 5\n    var k = 0\n    while i > 0 {\n        i = i - 1\n'
                '        k = k + i % 0\n    }\n}\n',
    "strs": 'program "c" {\n    var a = "b"\n    var n = 0\n    while a < "bbbb" {\n        a = a + "b"\n'
            '        n = n + 1\n    }\n    print(a, n)\n}\n',
    "unset_cmp": "proc g() -> int {\n    if b < 3 { return 0 }\n    return a + b\n}\nprint(g())\nvar a = 1\nvar b = 2\n",
    "unset_second": "var a = 1\nproc g() -> int {\n    return a + b\n}\nprint(g())\nvar b = 2\n",
    "bad_argument": 'proc id(x) {\n    return x\n}\nproc f(a: int, b: str) -> int {\n    return a\n}\n'
                    'print(f(1, "x"))\nprint(f(2, id(3)))\n',
    "bad_result": 'proc id(x) {\n    return x\n}\nproc g(a: int) -> int {\n    return id("x")\n}\nprint(g(1))\n',
    "parallel": "var a = 0\nvar b = 0\nparallel {\n    branch { var i = 0\n while i < 40000 { i = i + 1 }\n"
                " print(\"one\", i) }\n    branch { var j = 0\n while j < 30000 { j += 1 }\n print(\"two\", j) }\n}\n",
}


def _exe(src: str, fused: bool) -> Executable:
    exe = compile_source(src, "q.pl")
    if not fused:  # the interpreter then runs the compiled instructions themselves
        for code in [exe.main, *exe.procs]:
            code.fast = list(code.instrs)
    return exe


def _run(src: str, fused: bool, **kw: object) -> tuple[str, int, str, str]:
    out = io.StringIO()
    r = Machine(_exe(src, fused), NullBackend(), out=out, **kw).run()  # type: ignore[arg-type]
    err = "" if r.error is None else f"{r.error.span.line}:{r.error.span.column} {r.error.message}"
    return r.status, r.instructions, err, out.getvalue()


def test_the_loop_fuses_and_counts_each_instruction() -> None:
    exe = compile_source(LOOP, "q.pl")
    fast = quicken(exe.main)
    assert [op for op, _ in fast if op >= FIRST_FUSED] == [SL_LL, LLC_CMP_JUMP, CMP_JUMP, LC_ADD, SL_JUMP]
    assert exe.main.fast is fast and len(fast) == len(exe.main.instrs)
    # by hand: var i (2), 3 x (i < 3, jump: 4; i = i + 1: 4; back: 1), the last test (4), print (3), halt
    assert _run(LOOP, True) == ("completed", 2 + 3 * 9 + 4 + 3 + 1, "", "3\n")


@pytest.mark.parametrize("name", sorted(PROGRAMS))
def test_fused_runs_as_the_plain_instructions(name: str) -> None:
    plain = _run(PROGRAMS[name], False)
    assert _run(PROGRAMS[name], True) == plain
    if name == "mod_zero":
        assert plain[0] == "failed" and plain[2] == "6:17 modulo by zero"
    if name.startswith("bad_"):  # the run-time type checks, renumbered in the fused copy
        assert plain[2] == ("8:7 argument 'b' of f must be str, not int" if name == "bad_argument"
                            else "5:5 the result of g must be int, not str")
    if name.startswith("unset"):
        assert plain[2] == ("2:8 'b'" if name == "unset_cmp" else "3:16 'b'") + " is used before its definition"


@pytest.mark.parametrize("name", ["loop", "arith", "globals", "proc", "strs"])
def test_every_budget_ends_at_the_same_instruction(name: str) -> None:
    total = _run(PROGRAMS[name], False)[1]
    statuses = []
    for budget in range(1, total + 2):
        plain = _run(PROGRAMS[name], False, max_instructions=budget)
        assert _run(PROGRAMS[name], True, max_instructions=budget) == plain, budget
        statuses.append(plain[0])
    assert statuses[0] == "failed" and statuses[-1] == "completed"


@pytest.mark.parametrize("name", ["arith", "globals", "proc"])
def test_single_stepping_pauses_on_the_same_lines(name: str) -> None:
    logs = []
    for fused in (False, True):
        hooks = Stepper()
        out = io.StringIO()
        m = Machine(_exe(PROGRAMS[name], fused), NullBackend(), out=out, hooks=hooks)
        while (r := m.run()).status == "paused":
            pass
        logs.append((hooks.lines, out.getvalue(), r.instructions))
    assert logs[0] == logs[1] and len(logs[0][0]) > 10


def test_loads_pair_with_a_following_constant_operator() -> None:
    exe = compile_source('program "x" {\n    var i = 2\n    print(i + 1, i < 5)\n}\n', "q.pl")
    assert LLC_CMP_JUMP not in [op for op, _ in quicken(exe.main)]  # no branch follows `i < 5`
    ops = [op for op, _ in quicken(exe.main)]
    assert LC_ADD in ops and LL_LC in ops  # `i + 1`: the constant pairs with `+`; `i < 5`: with its load


def test_the_budget_programs_exercise_every_fused_opcode() -> None:
    import vm.quicken as q

    fused = {v for k, v in vars(q).items() if k.isupper() and type(v) is int and v >= FIRST_FUSED}
    used = set()
    for name in ["loop", "arith", "globals", "proc", "strs"]:
        exe = compile_source(PROGRAMS[name], "q.pl")
        used |= {op for code in [exe.main, *exe.procs] for op, _ in quicken(code) if op >= FIRST_FUSED}
    assert used == fused and len(fused) == 15
