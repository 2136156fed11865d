"""`plvm PROGRAM --repl`: an interactive debugger on the VM's hooks.

Commands are read from `inp` one per line (a pipe works; no terminal needed); the
program starts paused before its first instruction. `step` runs to the next step
boundary (a step begins, completes or is skipped: the paper's "operations"), `next`
to the next source line of any task, `continue` to the next breakpoint or the end.
`print EXPR` evaluates a PL expression in the paused frame (`vm.debuginfo`), read-only.
End of input is `quit`. Run `help` for the list.
"""

from __future__ import annotations

import difflib
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

from pl_lang import ast as A
from pl_lang.errors import source_line
from pl_lang.loader import Unit
from pl_lang.types import short_repr, value_repr
from vm.backend import Backend
from vm.bytecode import Op
from vm.debugger import CallLog, DebugHooks, tasks
from vm.debuginfo import EvalError, debug_build, evaluate
from vm.hooks import HookChain, Hooks
from vm.machine import _UNSET as UNSET  # globals not set yet
from vm.machine import DEFAULT_MAX_DEPTH, DEFAULT_MAX_INSTRUCTIONS, Machine, RunResult
from vm.skippable import steps_of
from vm.tasks import Task, TaskState

PROMPT = "(plvm) "
_ENDED = (TaskState.DONE, TaskState.FAILED, TaskState.CANCELLED)


def _fn_name(code: Any) -> str:
    if code.kind == "operation":
        return f"operation {code.name}"
    return code.name if code.kind == "proc" else "<program>"


class Repl:
    """The debugger of one run; `loop()` reads commands until `quit` or end of input."""

    def __init__(self, unit: Unit, backend: Backend, *, hooks: Hooks | None = None, inp: TextIO, out: TextIO,
                 max_instructions: int = DEFAULT_MAX_INSTRUCTIONS, max_depth: int = DEFAULT_MAX_DEPTH) -> None:
        exe, self.info = debug_build(unit)
        self.log = CallLog(backend)
        self.dbg = DebugHooks(ignore_line=self._at_halt)
        self.machine = Machine(exe, self.log, out=out, max_instructions=max_instructions, max_depth=max_depth,
                               hooks=self.dbg if hooks is None else HookChain(hooks, self.dbg))
        self.inp, self.out = inp, out
        self.result: RunResult | None = None
        self.step_names = sorted({s.name.value for s in steps_of(unit) if isinstance(s.name, A.Str)})
        self._next_bp = 1
        self.commands: dict[str, tuple[Callable[[str], bool | None], str]] = {
            "step": (lambda a: self._run("step"), "run to the next step boundary (begin, completed, skipped)"),
            "next": (lambda a: self._run("line"), "run to the next source line (of any task)"),
            "continue": (lambda a: self._run("run"), "run to the next breakpoint or the end"),
            "break": (self._break, "break STEP_NAME | LINE | FILE:LINE: add a breakpoint; no argument lists them"),
            "delete": (self._delete, "delete [N]: delete breakpoint N, or all"),
            "where": (lambda a: self._where(), "PL traceback of every live task (* = the paused one)"),
            "print": (self._print, "print EXPR: evaluate a PL expression in the paused frame (read-only)"),
            "steps": (lambda a: self._steps(), "the steps so far with their status"),
            "calls": (self._calls, "calls [N]: the last N ability calls (default 10) with backend times"),
            "help": (lambda a: self._help(), "this list"),
            "quit": (lambda a: True, "stop the program and leave (end of input does the same)"),
        }
        self.aliases = {"s": "step", "n": "next", "line": "next", "c": "continue", "cont": "continue",
                        "b": "break", "d": "delete", "bt": "where", "w": "where", "p": "print",
                        "q": "quit", "exit": "quit", "h": "help", "?": "help"}

    def say(self, text: str) -> None:
        self.out.write(text + "\n")
        self.out.flush()

    # -- the loop ---------------------------------------------------------------------
    def loop(self) -> RunResult:
        """Read and run commands; the result of the run (status "paused" if it was
        stopped before it ended)."""
        tty = self.inp.isatty()
        self.say(f"plvm debugger: {self.machine.exe.program_name or '<module>'}; paused before the first "
                 "instruction; 'help' lists the commands")
        while True:
            line = self._read(tty)
            if line is None:
                break
            line = line.strip()
            if not tty:
                self.say(PROMPT + line)
            if not line or line.startswith("#"):
                continue
            word, _, arg = line.partition(" ")
            name = self.aliases.get(word, word)
            if name not in self.commands:
                close = difflib.get_close_matches(word, [*self.commands, *self.aliases], n=1, cutoff=0.5)
                hint = f"; did you mean '{self.aliases.get(close[0], close[0])}'?" if close else ""
                self.say(f"unknown command '{word}'{hint} ('help' lists the commands)")
                continue
            if self.commands[name][0](arg.strip()):
                break
        if self.result is None:
            m = self.machine
            return RunResult("paused", tuple(m.steps), None, m.executed, m.backend.now())
        return self.result

    def _read(self, tty: bool) -> str | None:
        """The next command line, or None at the end of input (or Ctrl-C at a terminal)."""
        if tty and self.inp is sys.stdin:
            try:
                return input(PROMPT)  # line editing where the readline module is loaded
            except (EOFError, KeyboardInterrupt):
                self.say("")
                return None
        if tty:
            self.out.write(PROMPT)
            self.out.flush()
        line = self.inp.readline()
        return line if line else None

    def _run(self, mode: str) -> None:
        if self.result is not None and self.result.status != "paused":
            self.say(f"the program has {self.result.status}")
            return
        self.dbg.mode, self.dbg.stop = mode, None
        self.result = self.machine.run()
        if self.result.status == "paused" and self.dbg.stop is not None:
            stop = self.dbg.stop
            self.say(f"paused: {stop.text}" if stop.text != "line" else f"paused: next line ({self._task_label(stop.task)})")
            if stop.span is not None:
                src = source_line(stop.span.file, stop.span.line)
                self.say(f"  {Path(stop.span.file).name}:{stop.span.line}: {src.strip() if src else ''}")
        elif self.result.error is not None:
            self.say(f"program failed: {self.result.error.render()}")
        else:
            self.say(f"program {self.result.status} (t={self.result.time:.3f} s)")

    # -- commands ---------------------------------------------------------------------
    def _break(self, arg: str) -> None:
        if not arg:
            if not self.dbg.breakpoints:
                self.say("no breakpoints")
            for n, (kind, value) in self.dbg.breakpoints.items():
                where = "any file" if kind == "line" and value[0] == "*" else ""
                self.say(f"{n}: step '{value}'" if kind == "step" else
                         f"{n}: line {value[1]} ({where or value[0]})")
            return
        file, sep, line = arg.rpartition(":")
        if arg.isdigit() or (sep and line.isdigit() and file):
            self.dbg.breakpoints[self._next_bp] = ("line", (Path(file).name if sep else "*", int(line or arg)))
            self.say(f"breakpoint {self._next_bp}: line {arg}")
        else:
            name = arg[1:-1] if len(arg) > 1 and arg[0] == arg[-1] == '"' else arg
            self.dbg.breakpoints[self._next_bp] = ("step", name)
            self.say(f"breakpoint {self._next_bp}: step '{name}'")
            if name not in self.step_names:
                close = difflib.get_close_matches(name, self.step_names, n=1)
                self.say(f"  (no step literally named '{name}' in the source"
                         + (f"; did you mean '{close[0]}'?" if close else "") + ")")
        self._next_bp += 1

    def _delete(self, arg: str) -> None:
        if not arg:
            self.dbg.breakpoints.clear()
            self.say("deleted all breakpoints")
        elif arg.isdigit() and int(arg) in self.dbg.breakpoints:
            del self.dbg.breakpoints[int(arg)]
            self.say(f"deleted breakpoint {arg}")
        else:
            self.say(f"no breakpoint {arg}; 'break' lists them")

    def _at_halt(self, task_id: int) -> bool:
        t = self._task(task_id)
        return t is not None and bool(t.frames) and t.frames[-1].instrs[t.frames[-1].pc][0] == Op.HALT

    def _task(self, task_id: int) -> Task | None:
        return next((t for t in tasks(self.machine.root) if t.id == task_id), None)

    def _task_label(self, task_id: int) -> str:
        t = self._task(task_id)
        return t.label() if t is not None else f"task {task_id}"

    def _current(self) -> Task:
        """The paused task if it is still live, else the main task."""
        t = self._task(self.dbg.stop.task) if self.dbg.stop is not None else None
        return t if t is not None and t.state not in _ENDED and t.frames else self.machine.root

    def _where(self) -> None:
        current = self._current()
        live = [t for t in tasks(self.machine.root) if t.state not in _ENDED and t.frames]
        if not live:
            self.say("no live task (the program has ended)")
        for t in live:
            state = t.state.value + (f" on {t.call.name} #{t.call.id}" if t.call is not None else "")
            step = t.innermost_step()
            self.say(f"{'*' if t is current else ' '} {t.label()} [{state}]" + (f" in step '{step}'" if step else ""))
            for i, f in enumerate(t.frames):
                top = i == len(t.frames) - 1 and t.state is TaskState.READY
                pc = min(f.pc if top else max(0, f.pc - 1), len(f.code.spans) - 1)
                self.say(f"    {f.code.spans[pc]}: in {_fn_name(f.code)}")

    def _print(self, arg: str) -> None:
        if not arg:
            self.say("print EXPR: an expression is expected")
            return
        m = self.machine
        names: dict[str, Any] = {n: m.globals[i] for n, i in self.info.globals.items()
                                 if m.globals[i] is not UNSET}
        task = self._current()
        if task.frames:
            f = task.frames[-1]
            for n, slot in self.info.locals_at(f.code, f.pc).items():
                names[n] = f.locals[slot]
        try:
            value, printed = evaluate(arg, names)
        except EvalError as e:
            self.say(f"error: {e}")
            return
        if printed:
            self.out.write(printed)
        self.say(value_repr(value))

    def _steps(self) -> None:
        if not self.machine.steps:
            self.say("no step has begun")
        for rec in self.machine.steps:
            where = f"branch {rec.branch}" if rec.branch else "main"
            end = "…" if rec.end is None else f"{rec.end:.3f}"
            at = f"{Path(rec.span.file).name}:{rec.span.line}" if rec.span else "?"
            self.say(f"{rec.seq + 1:4d} {rec.status:<10} {rec.name!r} {where} [{rec.start:.3f} .. {end} s] {at}"
                     + (f": {rec.error}" if rec.error else ""))

    def _calls(self, arg: str) -> None:
        n = int(arg) if arg.isdigit() else 10
        calls = self.log.calls[-n:] if n else []
        if not calls:
            self.say("no ability call yet")
        for c in calls:
            args = ", ".join(f"{k}={short_repr(v)}" for k, v in c.args.items())
            end = "running" if c.end is None else f"{c.end:.3f} s"
            state = " cancelled" if c.cancelled else (f" error: {c.error}" if c.error else "")
            where = f"branch {c.branch}" if c.branch else "main"
            self.say(f"#{c.id} [{c.start:.3f} s .. {end}] {where}: {c.name}({args}){state}")

    def _help(self) -> None:
        for name, (_, text) in self.commands.items():
            short = [a for a, t in self.aliases.items() if t == name]
            self.say(f"  {name:<9} {text}" + (f" (also: {', '.join(short)})" if short else ""))


def run_repl(unit: Unit, backend: Backend, *, hooks: Hooks | None = None, inp: TextIO | None = None,
             out: TextIO | None = None, max_instructions: int = DEFAULT_MAX_INSTRUCTIONS,
             max_depth: int = DEFAULT_MAX_DEPTH) -> RunResult:
    """Debug `unit` (checked already) on `backend` with commands from `inp` (stdin):
    the run's result, status "paused" if the user quit before it ended."""
    repl = Repl(unit, backend, hooks=hooks, inp=inp or sys.stdin, out=out or sys.stdout,
                max_instructions=max_instructions, max_depth=max_depth)
    return repl.loop()
