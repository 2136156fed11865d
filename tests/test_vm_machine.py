"""VM behaviour beyond the .pl cases: parallel overlap in backend time, cancellation,
ability errors with their cause, the backend protocol, hooks and breakpoints."""

from __future__ import annotations

import io

import pytest

from abilities.registry import REGISTRY
from pl_lang.errors import PLAbilityError
from vm.backend import AbilityCall, Backend, Completion, NullBackend
from vm.hooks import Breakpoints
from vm.machine import Machine
from vm.run import compile_source

TWO_ROBOTS = """
proc move(robot: str) {
    let t = plan_trajectory(get_cell_state(), robot, pose(z: 0.2))
    execute_trajectory(robot, t)
}
program "two robots" {
    step "setup" { spawn_part("A", "jig_a") }
    parallel {
        branch "left" { step "left move" { move("ur_left"); move("ur_left") } }
        branch "right" { step "right move" { move("ur_right") } }
    }
    step "after" { print("done") }
}
"""


def run(src: str, backend: Backend | None = None, **kw: object) -> tuple[object, str, Backend]:
    out = io.StringIO()
    b = backend if backend is not None else NullBackend()
    result = Machine(compile_source(src, "t.pl"), b, out=out, **kw).run()  # type: ignore[arg-type]
    return result, out.getvalue(), b


def test_parallel_branches_overlap_in_backend_time() -> None:
    result, out, b = run(TWO_ROBOTS)
    assert result.status == "completed"  # type: ignore[attr-defined]
    assert out == "done\n"
    assert isinstance(b, NullBackend)
    execs = [c for c in b.calls if c.name == "execute_trajectory"]
    left = [c for c in execs if c.args["robot"] == "ur_left"]
    right = [c for c in execs if c.args["robot"] == "ur_right"]
    assert [c.branch for c in left] == ["1", "1"] and right[0].branch == "2"
    # the right robot's motion runs during the left robot's first motion
    assert right[0].start == left[0].start == 0.0
    assert right[0].end == left[0].end == 1.0
    assert left[1].start == 1.0 and left[1].end == 2.0
    # the join waits for the slower branch: "after" starts at t = 2 s
    steps = {s.name: s for s in result.steps}  # type: ignore[attr-defined]
    assert steps["after"].start == 2.0
    assert steps["left move"].end == 2.0 and steps["right move"].end == 1.0
    assert b.part_poses().keys() == {"A"}


def test_failing_branch_cancels_sibling_and_reports_branch() -> None:
    src = """
program "p" {
    parallel {
        branch "slow" { step "long move" { execute_trajectory("ur_left", []); print("never") } }
        branch "bad" { step "grip" { fail "gripper jammed" } }
    }
}
"""
    result, out, b = run(src)
    assert result.status == "failed"  # type: ignore[attr-defined]
    assert out == ""
    err = result.error  # type: ignore[attr-defined]
    assert err.message == "gripper jammed" and err.branch == "branch 2 'bad'" and err.step == "grip"
    steps = {s.name: s.status for s in result.steps}  # type: ignore[attr-defined]
    assert steps == {"long move": "cancelled", "grip": "failed"}
    assert isinstance(b, NullBackend)
    assert b.calls[0].cancelled
    text = err.render()
    assert "t.pl:5:" in text and "in step 'grip'" in text and "branch 2 'bad'" in text


class Boom(Exception):
    pass


def test_ability_error_keeps_backend_exception_as_cause() -> None:
    def explode(call: AbilityCall) -> object:
        raise Boom("controller offline")

    src = 'program "p" {\n    step "move" {\n        execute_trajectory("ur_left", [])\n    }\n}\n'
    result, _, _ = run(src, NullBackend(answers={"execute_trajectory": explode}))
    err = result.error  # type: ignore[attr-defined]
    assert isinstance(err, PLAbilityError)
    assert isinstance(err.__cause__, Boom)
    assert "controller offline" in err.message and err.line == 3 and err.step == "move"
    assert [(t.span.line, t.function) for t in err.traceback] == [(3, "<program>")]


def test_ability_answers_and_error_recovery() -> None:
    src = """
let p = get_robot_pose("ur_left")
print(p.z)
try { execute_trajectory("ur_left", []) } recover (e) { print(e.kind, e.message) }
"""
    answers = {"get_robot_pose": REGISTRY["get_robot_pose"].default_result().translation(0, 0, 0.5),
               "execute_trajectory": lambda call: (_ for _ in ()).throw(Boom("stop"))}
    result, out, _ = run(src, NullBackend(answers=answers))
    assert result.status == "completed"  # type: ignore[attr-defined]
    assert out.splitlines() == ["0.5", "ability ability execute_trajectory failed: stop"]


class ThreadedBackend:
    """A backend completing calls in reverse order of start, like a real cell might."""

    def __init__(self) -> None:
        self.started: list[AbilityCall] = []
        self.t = 0.0

    def start(self, call: AbilityCall) -> None:
        self.started.append(call)

    def wait_next(self) -> Completion:
        call = self.started.pop()
        self.t += 1
        return Completion(call.id, REGISTRY[call.name].default_result())

    def cancel(self, call_id: int) -> None:
        self.started = [c for c in self.started if c.id != call_id]

    def now(self) -> float:
        return self.t


def test_custom_backend_satisfies_protocol_and_completion_order_matters() -> None:
    b = ThreadedBackend()
    assert isinstance(b, Backend)
    src = """
parallel {
    branch { execute_trajectory("a", []); print("a") }
    branch { execute_trajectory("b", []); print("b") }
}
"""
    result, out, _ = run(src, b)
    assert result.status == "completed"  # type: ignore[attr-defined]
    assert out == "b\na\n"


def test_breakpoint_at_step_pauses_and_resumes() -> None:
    hooks = Breakpoints(steps={"two"})
    src = 'step "one" { print(1) }\nstep "two" { print(2) }\nstep "three" { print(3) }\n'
    out = io.StringIO()
    m = Machine(compile_source(src, "b.pl"), NullBackend(), out=out, hooks=hooks)
    r1 = m.run()
    assert r1.status == "paused" and out.getvalue() == "1\n"
    assert [s.name for s in r1.steps] == ["one", "two"] and r1.steps[1].status == "running"
    r2 = m.run()
    assert r2.status == "completed" and out.getvalue() == "1\n2\n3\n"
    assert hooks.hits == ["step two"]
    assert [(e.kind, e.name) for e in hooks.events][:3] == [("begin", "one"), ("completed", "one"), ("begin", "two")]


def test_line_breakpoints_pause_before_each_hit() -> None:
    hooks = Breakpoints(lines={("l.pl", 3)})
    src = "var i = 0\nwhile i < 3 {\n    i += 1\n}\nprint(i)\n"
    out = io.StringIO()
    m = Machine(compile_source(src, "l.pl"), NullBackend(), out=out, hooks=hooks)
    pauses = 0
    while m.run().status == "paused":
        pauses += 1
        assert pauses < 10
    assert out.getvalue() == "3\n"
    assert pauses == 3


def test_instruction_budget_is_not_catchable() -> None:
    src = "try {\n    while true { }\n} recover (e) { print(\"caught\") }\n"
    result, out, _ = run(src, max_instructions=5000)
    assert result.status == "failed" and out == ""  # type: ignore[attr-defined]
    assert "instruction budget of 5000 exceeded" in result.error.message  # type: ignore[attr-defined]


def test_traceback_lists_calls_outermost_first() -> None:
    src = "proc a() { b() }\nproc b() {\n    let x = [1][2]\n}\na()\n"
    result, _, _ = run(src)
    err = result.error  # type: ignore[attr-defined]
    assert [(t.span.line, t.function) for t in err.traceback] == [(5, "<program>"), (1, "a"), (3, "b")]
    assert "t.pl:3:13: in b" in err.render()


@pytest.mark.parametrize("depth", [10, 150])
def test_recursion_within_limit(depth: int) -> None:
    src = f"proc r(n: int) -> int {{\n    if n == 0 {{ return 0 }}\n    return 1 + r(n - 1)\n}}\nprint(r({depth}))\n"
    result, out, _ = run(src)
    assert result.status == "completed" and out == f"{depth}\n"  # type: ignore[attr-defined]


def test_stepper_pauses_on_each_line_of_both_branches() -> None:
    from vm.hooks import Stepper

    src = "parallel {\n    branch {\n        print(1)\n    }\n    branch {\n        print(2)\n    }\n}\n"
    hooks = Stepper()
    out = io.StringIO()
    m = Machine(compile_source(src, "s.pl"), NullBackend(), out=out, hooks=hooks)
    pauses = 0
    while m.run().status == "paused":
        pauses += 1
    assert out.getvalue() == "1\n2\n"
    assert [(t, ln) for t, _, ln in hooks.lines] == [(0, 1), (1, 3), (1, 4), (2, 6), (2, 7)]
    assert pauses == len(hooks.lines)
