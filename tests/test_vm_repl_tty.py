"""`plvm --repl` at a terminal: driven through a pseudo-terminal (pexpect) as a user
would, screens compared with the expected transcripts. History, completion, every
command, every breakpoint kind, post-mortem, retry/skip, Ctrl-C."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

pexpect = pytest.importorskip("pexpect")
from repl_tty import Session, plvm  # noqa: E402

HERE = Path(__file__).resolve().parent

DEMO = """\
let speed = 0.5
proc approach(robot: str, target: pose) {
    let above = target * translate(z: -60 mm)
    execute_trajectory(robot,
                       [])
}
program "demo" {
    step "op1 unload A" { spawn_part("A", "jig_a") }
    parallel {
        branch "ur_left" { step "op2 left" { approach("ur_left", pose(x: 0.1)) } }
        branch "ur_right" { step "op3 right" { approach("ur_right", pose(x: 0.2)) } }
    }
    var n = 0
    while n < 3 {
        n += 1
    }
    print("assembled", n)
}
"""

FLAKY = """\
proc move_to(robot: str, target: pose) {
    let state = get_cell_state()
    let trajectory = plan_trajectory(state, robot, target)
    execute_trajectory(robot, trajectory)
}
program "flaky" {
    step "op1 unload A" { spawn_part("A", "jig_a") }
    step "op2 pick A" { move_to("ur_right", pose(x: 0.2)) }
    step "op3 jam" { fail "screw jammed" }
    print("done")
}
"""


def program(tmp_path: Path, text: str, name: str = "demo.pl") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_history_is_kept_from_one_run_to_the_next(tmp_path: Path) -> None:
    prog = program(tmp_path, DEMO)
    s = Session(plvm(prog), tmp_path)
    assert s.cmd("print 6 * 7") == ["42"]
    assert s.cmd("print speed") == ["error: undefined name 'speed'"]
    # the up arrow recalls the line before (not '^[[A')
    out = s.keys("\x1b[A\x1b[A\r", "(plvm) ")
    assert "^[[A" not in out and out.splitlines()[-1] == "42"
    assert s.quit() == 1
    assert (tmp_path / "history").read_text().splitlines()[-4:] == ["print 6 * 7", "print speed", "print 6 * 7",
                                                                    "quit"]
    s = Session(plvm(prog), tmp_path)  # a new run: the history of the last one
    out = s.keys("\x1b[A\x1b[A\r", "(plvm) ")
    assert out.splitlines()[-1] == "42"
    s.quit()


def test_tab_completes_commands_step_names_targets_and_variables(tmp_path: Path) -> None:
    s = Session(plvm(program(tmp_path, DEMO)), tmp_path)
    out = s.keys('brea\t"op2\t\r', "(plvm) ")
    assert "breakpoint 1: step 'op2 left'" in out
    out = s.keys("b execute_tr\t\r", "(plvm) ")
    assert "breakpoint 2: ability execute_trajectory" in out
    out = s.keys("b branch ur_r\t\r", "(plvm) ")
    assert "breakpoint 3: branch ur_right" in out
    out = s.keys("b appr\t\r", "(plvm) ")  # a proc (operations likewise)
    assert "breakpoint 4: proc approach" in out
    out = s.keys("b dem\t15\r", "(plvm) ")  # a file of the program
    assert "breakpoint 5: demo.pl:15" in out
    out = s.keys("disable 4 5\r", "(plvm) ")
    assert s.cmd("continue")[0].startswith("paused: breakpoint 1: begin step 'op2 left'")
    assert s.cmd("c")[0].startswith("paused: breakpoint 2: ability execute_trajectory(robot=\"ur_left\"")
    out = s.keys("p ab\t\r", "(plvm) ")  # a local of the paused frame
    assert out.splitlines()[-1] == "pose(0.1, 0, -0.06, 0, 0, 0)"
    out = s.keys("p spe\t * 2\r", "(plvm) ")  # a global
    assert out.splitlines()[-1] == "1.0"
    s.quit()


def test_stepping_vocabulary_in_the_selected_frame(tmp_path: Path) -> None:
    s = Session(plvm(program(tmp_path, DEMO)), tmp_path)
    assert s.cmd("step") == ["paused: in <program> (main)", "  demo.pl:1: let speed = 0.5"]
    assert s.cmd("n") == ["paused: in <program> (main)", '  demo.pl:8: step "op1 unload A" { spawn_part("A", "jig_a") }']
    assert s.cmd("s")[1] == "  demo.pl:9: parallel {"
    # step goes into the first branch and into the proc, not onto its parameter line
    assert s.cmd("s")[1].startswith("  demo.pl:10: branch \"ur_left\"")
    assert s.cmd("s") == ["paused: in approach (branch 1 'ur_left')",
                          "  demo.pl:3: let above = target * translate(z: -60 mm)"]
    # next: the call spread over two lines is one stop
    assert s.cmd("next")[1] == "  demo.pl:4: execute_trajectory(robot,"
    where = s.cmd("where")[1:]
    assert where[0] == "*#0  approach (branch 1 'ur_left') at " + str(tmp_path / "demo.pl") + ":4:24"
    assert where[2].startswith(" #1  <program> (branch 1 'ur_left')") and where[4].startswith(" #2  <program> (main)")
    assert where[6].startswith("  branch 2 'ur_right' [ready]")
    assert s.cmd("locals") == ['robot = "ur_left"', "target = pose(0.1, 0, 0, 0, 0, 0)",
                               "above = pose(0.1, 0, -0.06, 0, 0, 0)"]
    assert s.cmd("up")[0].startswith("*#1  <program> (branch 1 'ur_left')")
    assert s.cmd("print robot") == ["error: undefined name 'robot'"]  # not in this frame
    assert s.cmd("down")[0].startswith("*#0  approach")
    assert s.cmd("print robot") == ['"ur_left"']
    assert s.cmd("frame 2")[0].startswith("*#2  <program> (main)")
    assert s.cmd("frame 9") == ["no frame 9 (frames 0 to 2)"]
    assert s.cmd("f 0")[0].startswith("*#0")
    listing = s.cmd("list")
    assert listing[0] == "   1     let speed = 0.5" and "   4  -> " in listing[3]
    assert s.cmd("display above.z") == ["1: above.z = -0.06"]
    # finish: back in the caller (the step's line), the display shown at the stop
    assert s.cmd("finish") == ["paused: in <program> (branch 1 'ur_left')",
                               '  demo.pl:10: branch "ur_left" { step "op2 left" { approach("ur_left", pose(x: 0.1)) } }',
                               "1: above.z = error: undefined name 'above'"]
    assert s.cmd("undisplay") == ["deleted all display expressions"]
    assert s.cmd("b 15") == ["breakpoint 1: demo.pl:15"]
    assert s.cmd("c")[0] == "paused: breakpoint 1: demo.pl:15"
    assert s.cmd("disable 1") == ["disabled breakpoint 1"]
    # until: out of the loop, to the line after it
    assert s.cmd("until")[1] == '  demo.pl:17: print("assembled", n)'
    assert s.cmd("p n") == ["3"]
    assert s.cmd("cont") == ["assembled 3", "program completed (t=1.000 s)"]
    assert s.cmd("where") == ["no live task (the program has ended)"]
    assert s.quit() == 0


def test_prefixes_aliases_help_and_unknown_commands(tmp_path: Path) -> None:
    s = Session(plvm(program(tmp_path, DEMO)), tmp_path)
    assert s.cmd("help fin") == ["finish: run until the selected frame returns (also: r, fin)"]
    assert s.cmd("help n")[0] == "next: run to the next statement of this frame (over calls) (also: n)"
    helped = s.cmd("help")
    assert [h.split()[0] for h in helped[:-1]] == [
        "step", "next", "finish", "until", "nextstep", "continue", "break", "disable", "enable", "delete", "where",
        "up", "down", "frame", "locals", "list", "print", "display", "undisplay", "steps", "calls", "failure",
        "retry", "skip", "help", "quit"]
    assert s.cmd("di") == ["ambiguous command 'di': disable, display"]
    assert s.cmd("stpe") == ["unknown command 'stpe'; did you mean 'step'? ('help' lists the commands)"]
    assert s.cmd("nexts")[0] == "paused: begin step 'op1 unload A' (main, t=0.000 s)"
    assert s.cmd("ste")[1] == "  demo.pl:8: step \"op1 unload A\" { spawn_part(\"A\", \"jig_a\") }"  # step, not steps
    assert s.cmd("steps") == ["   1 running    'op1 unload A' main [0.000 .. … s] demo.pl:8"]  # steps
    assert s.cmd("calls") == ["no ability call yet"]
    assert s.cmd("con")[0].startswith("assembled")  # continue
    assert s.cmd("cal 1") == ['#3 [0.000 s .. 1.000 s] branch 2: execute_trajectory(robot="ur_right", trajectory=[])']
    assert s.quit() == 0


def test_every_breakpoint_kind_validated_conditional_listed_disabled_deleted(tmp_path: Path) -> None:
    s = Session(plvm(program(tmp_path, DEMO)), tmp_path)
    assert s.cmd("break op2 lfet") == ["error: no step, operation, proc, ability or branch named 'op2 lfet'; "
                                       "did you mean 'op2 left'?"]
    assert s.cmd("break execute_trajectori") == ["error: no step, operation, proc, ability or branch named "
                                                 "'execute_trajectori'; did you mean 'execute_trajectory' or 'plan_trajectory' or "
                                                 "'get_transform'?"]
    assert s.cmd("break 9999") == ["error: no statement begins at demo.pl:9999; nearest: demo.pl:15, demo.pl:17"]
    # line 5 continues the call of line 4: no statement begins there
    assert s.cmd("break 5") == ["error: no statement begins at demo.pl:5; nearest: demo.pl:3, demo.pl:4"]
    assert s.cmd("break nofile.pl:10") == ["error: no file 'nofile.pl' in the program (its files: demo.pl)"]
    assert s.cmd("break branch ur_middle") == ["error: no branch named 'ur_middle'; did you mean 'ur_left'?"]
    assert s.cmd("break print 1 +")[0].startswith("error: no step")
    assert s.cmd('break approach if robot == "ur_right"') == ['breakpoint 1: proc approach if robot == "ur_right"']
    assert s.cmd('break "op2 left"') == ["breakpoint 2: step 'op2 left'"]
    assert s.cmd("break branch 2") == ["breakpoint 3: branch 2"]
    assert s.cmd("break demo.pl:16") == ["error: no statement begins at demo.pl:16; nearest: demo.pl:15, demo.pl:17"]
    assert s.cmd("break demo.pl:15 if n == 2") == ["breakpoint 4: demo.pl:15 if n == 2"]
    assert s.cmd("break execute_trajectory if 1 +") [0].startswith("error: syntax error")
    assert s.cmd("break") == ['1: proc approach if robot == "ur_right"', "2: step 'op2 left'", "3: branch 2",
                              "4: demo.pl:15 if n == 2"]
    assert s.cmd("c")[0] == "paused: breakpoint 2: begin step 'op2 left' (branch 1, t=0.000 s)"
    assert s.cmd("c")[0] == "paused: breakpoint 3: branch 2 'ur_right' starts"
    assert s.cmd("c")[0] == "paused: breakpoint 3: begin step 'op3 right' (branch 2, t=0.000 s)"
    assert s.cmd("c")[0] == "paused: breakpoint 1: proc approach (branch 2 'ur_right')"  # not for ur_left
    assert s.cmd("p target.x") == ["0.2"]
    assert s.cmd("disable") == ["disabled breakpoints 1 2 3 4"]
    assert s.cmd("break")[0] == '1: proc approach if robot == "ur_right" (disabled), hit 1 time'
    assert s.cmd("enable 7") == ["no breakpoint 7; 'break' lists them"]
    assert s.cmd("delete 1 2 3") == ["deleted breakpoint 1 2 3"]
    assert s.cmd("enable") == ["enabled breakpoint 4"]
    assert s.cmd("c")[0] == "paused: breakpoint 4: demo.pl:15"
    assert s.cmd("p n") == ["2"]  # the condition held: n == 2 before the statement runs
    assert s.cmd("delete") == ["deleted all breakpoints"]
    assert s.cmd("c") == ["assembled 3", "program completed (t=1.000 s)"]
    assert s.quit() == 0


def flaky(tmp_path: Path, *args: str) -> Session:
    return Session([str(HERE / "repl_flaky.py"), str(program(tmp_path, FLAKY, "flaky.pl")), "--repl",
                    "--backend", "flaky", *args], tmp_path)


def events(path: Path) -> list[tuple[str, str | None]]:
    return [(e["event"], e.get("step")) for e in map(json.loads, path.read_text().splitlines())]


def test_post_mortem_retry_and_skip_recorded_in_the_journal(tmp_path: Path) -> None:
    journal = tmp_path / "run.jsonl"
    s = flaky(tmp_path, "--journal", str(journal))
    assert s.cmd("continue") == [
        "post-mortem: the failure is held, nothing unwound ('retry', 'skip', 'continue' lets it fail, 'quit')",
        "error: ability plan_trajectory failed: the start of ur_right is in collision [collision]",
        '  call #3: plan_trajectory(state={}, robot="ur_right", target=pose(0.2, 0, 0, 0, 0, 0))',
        '  robot: "ur_right"',
        '  pairs: [["ur_right/wrist_3_link", "jig_a"]]',
        "  in step 'op2 pick A' (main): 'retry' runs it again, 'skip' goes on after it",
        "  flaky.pl:3: let trajectory = plan_trajectory(state, robot, target)"]
    where = s.cmd("where")
    assert where[0] == "* main [ready] in step 'op2 pick A'"
    assert where[1].startswith("*#0  move_to (main) at") and where[1].endswith("flaky.pl:3:22")
    assert s.cmd("locals") == ['robot = "ur_right"', "target = pose(0.2, 0, 0, 0, 0, 0)", "state = {}"]
    assert s.cmd("p target.x * 1000") == ["200.0"]
    assert s.cmd("retry")[:2] == ["retrying step 'op2 pick A'",
                                  "post-mortem: the failure is held, nothing unwound ('retry', 'skip', 'continue' "
                                  "lets it fail, 'quit')"]
    assert s.cmd("failure") == ["error: screw jammed", "  in step 'op3 jam' (main): 'retry' runs it again, "
                                                       "'skip' goes on after it"]
    assert s.cmd("skip") == ["skipped step 'op3 jam' (recorded in the journal)", "done",
                             "program completed (t=1.000 s)"]
    assert s.cmd("steps")[1:] == ["   2 completed  'op2 pick A' main [0.000 .. 1.000 s] flaky.pl:8",
                                  "   3 skipped    'op3 jam' main [1.000 .. 1.000 s] flaky.pl:9: skipped by the "
                                  "operator in the debugger"]
    assert s.quit() == 0
    assert events(journal)[1:] == [
        ("begin", "op1 unload A"), ("completed", "op1 unload A"), ("begin", "op2 pick A"), ("failed", "op2 pick A"),
        ("begin", "op2 pick A"), ("completed", "op2 pick A"), ("begin", "op3 jam"), ("skipped", "op3 jam"),
        ("end", None)]
    # the operator's skip stands on --resume: every step is skipped, nothing is called
    s = flaky(tmp_path, "--resume", str(journal))
    assert s.cmd("c") == ["done", "program completed (t=0.000 s)"]
    assert [line.split()[1] for line in s.cmd("steps")] == ["skipped"] * 3
    assert s.quit() == 0


def test_quit_at_a_failure_leaves_a_resumable_journal(tmp_path: Path) -> None:
    journal = tmp_path / "run.jsonl"
    s = flaky(tmp_path, "--journal", str(journal))
    assert s.cmd("c")[0].startswith("post-mortem")
    assert s.cmd("skip") [0] == "skipped step 'op2 pick A' (recorded in the journal)"
    assert s.quit() == 1  # op3 jam failed: the failure was let go at quit
    assert events(journal)[-3:] == [("begin", "op3 jam"), ("failed", "op3 jam"), ("end", None)]
    s = flaky(tmp_path, "--resume", str(journal))  # op1 completed, op2 skipped by the operator: op3 runs again
    assert s.cmd("nextstep")[0] == "paused: skipped step 'op1 unload A' (main, t=0.000 s)"
    assert s.cmd("nextstep")[0] == "paused: skipped step 'op2 pick A' (main, t=0.000 s)"
    assert s.cmd("nextstep")[0] == "paused: begin step 'op3 jam' (main, t=0.000 s)"
    assert s.quit() == 1


def test_ctrl_c_pauses_and_a_second_asks_before_quitting(tmp_path: Path) -> None:
    prog = program(tmp_path, 'program "spin" {\n    var n = 0\n    step "spin" {\n        while true {\n'
                             '            n += 1\n        }\n    }\n}\n', "spin.pl")
    s = Session(plvm(prog, "--max-instructions", "2000000000"), tmp_path)
    s.child.send("continue\r")
    s.child.expect_exact("continue")
    s.child.sendintr()
    s.child.expect_exact("(plvm) ")
    out = s.child.before.replace("\r", "").splitlines()
    assert any(line.endswith("paused: interrupted (Ctrl-C)") for line in out)
    n = int(s.cmd("print n")[0])
    where = s.cmd("where")
    # paused at the next instruction boundary: inside the loop, at its condition (line 4) or
    # its body (line 5), wherever the Ctrl-C landed
    assert n > 0 and where[0] == "* main [ready] in step 'spin'", where
    assert re.fullmatch(rf"\*#0  <program> \(main\) at {re.escape(str(tmp_path / 'spin.pl'))}:[45]:\d+", where[1]), where
    s.child.send("continue\r")
    s.child.expect_exact("continue")
    s.child.sendintr()
    s.child.expect_exact("(plvm) ")
    assert int(s.cmd("print n")[0]) > n  # it ran on, and paused again
    s.child.sendintr()  # at the prompt: asks
    s.child.expect_exact("quit the debugger and stop the run? (y or n) ")
    assert s.cmd("n") == ["not quitting"]
    s.child.sendintr()
    s.child.expect_exact("quit the debugger and stop the run? (y or n) ")
    s.child.send("y\r")
    assert s.end() == 1  # stopped in the debugger
    history = (tmp_path / "history").read_text().splitlines()
    assert history == ["continue", "print n", "where", "continue", "print n"]  # the answers are not kept
