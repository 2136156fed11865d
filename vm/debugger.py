"""The debugger's machinery, without the command loop (`vm.repl`): its hooks (step and
line breakpoints, stepping by steps or lines) and a backend wrapper that logs every
ability call with its backend times.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pl_lang import ast as A
from vm.backend import AbilityCall, Backend, Completion
from vm.hooks import Action, Hooks, StepEvent
from vm.tasks import Task


@dataclass
class LoggedCall:
    """An ability call seen by `CallLog`; times are backend time [s]."""

    id: int
    name: str
    args: dict[str, Any]
    branch: str
    start: float
    end: float | None = None
    error: str | None = None
    cancelled: bool = False


class CallLog:
    """A backend wrapper that logs every call with its backend start and end time."""

    def __init__(self, inner: Backend) -> None:
        self.inner = inner
        self.calls: list[LoggedCall] = []
        self._by_id: dict[int, LoggedCall] = {}

    def start(self, call: AbilityCall) -> None:
        rec = LoggedCall(call.id, call.name, dict(call.args), call.branch, self.inner.now())
        self.calls.append(rec)
        self._by_id[call.id] = rec
        try:
            self.inner.start(call)
        except Exception as e:
            rec.end, rec.error = self.inner.now(), str(e)
            raise

    def wait_next(self) -> Completion:
        c = self.inner.wait_next()
        rec = self._by_id.get(c.call_id)
        if rec is not None:
            rec.end = self.inner.now()
            rec.error = None if c.error is None else str(c.error)
        return c

    def cancel(self, call_id: int) -> None:
        self.inner.cancel(call_id)
        rec = self._by_id.get(call_id)
        if rec is not None:
            rec.cancelled, rec.end = True, self.inner.now()

    def now(self) -> float:
        return self.inner.now()


@dataclass
class Stop:
    """Why the run paused: `task` id, a description, and the place if known."""

    task: int
    text: str
    span: A.Span | None = None


@dataclass
class DebugHooks(Hooks):
    """The debugger's hooks: `mode` "step" pauses at every step boundary, "line" before
    every new source line, "run" only at breakpoints (`(kind, value)`, kind "step" with
    a step name or "line" with `(file name or "*", line)`)."""

    mode: str = "run"
    breakpoints: dict[int, tuple[str, Any]] = field(default_factory=dict)
    stop: Stop | None = None
    ignore_line: Callable[[int], bool] = lambda task: False
    """True for a task whose next instruction is not worth a stop (the final HALT)."""

    @property
    def wants_lines(self) -> bool:  # type: ignore[override]
        return self.mode == "line" or any(k == "line" for k, _ in self.breakpoints.values())

    def on_step(self, event: StepEvent) -> Action:
        where = f"branch {event.branch}" if event.branch else "main"
        text = f"{event.kind} step '{event.name}' ({where}, t={event.time:.3f} s)"
        if event.kind == "begin":
            for n, (kind, value) in self.breakpoints.items():
                if kind == "step" and value == event.name:
                    self.stop = Stop(event.task, f"breakpoint {n}: {text}", event.span)
                    return Action.PAUSE
        if self.mode == "step" and event.kind in ("begin", "completed", "skipped"):
            self.stop = Stop(event.task, text, event.span)
            return Action.PAUSE
        return Action.CONTINUE

    def on_line(self, task: int, span: A.Span) -> Action:
        if self.ignore_line(task):
            return Action.CONTINUE
        for n, (kind, value) in self.breakpoints.items():
            if kind == "line" and value[1] == span.line and value[0] in ("*", Path(span.file).name):
                self.stop = Stop(task, f"breakpoint {n}: line {span.line}", span)
                return Action.PAUSE
        if self.mode == "line":
            self.stop = Stop(task, "line", span)
            return Action.PAUSE
        return Action.CONTINUE


def tasks(task: Task) -> Iterator[Task]:
    """`task` and all its branch tasks, depth first in source order."""
    yield task
    for child in task.children:
        yield from tasks(child)
