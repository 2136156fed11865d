"""Run a linked program on the null backend, attributing each ability call to its step."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from abilities.registry import REGISTRY
from pl_lang.loader import load_source
from vm.backend import AbilityCall, NullBackend
from vm.hooks import Action, Hooks, StepEvent
from vm.machine import Machine, RunResult
from vm.run import build


@dataclass
class Log:
    """Interleaved log: ("begin"|"completed"|..., step) and ("call", step, name, args)."""

    events: list[tuple[Any, ...]] = field(default_factory=list)
    open: dict[str, list[str]] = field(default_factory=dict)

    def calls_of(self, step: str) -> list[tuple[str, dict[str, Any]]]:
        return [(e[2], e[3]) for e in self.events if e[0] == "call" and e[1] == step]

    def index(self, kind: str, step: str) -> int:
        return next(i for i, e in enumerate(self.events) if e[0] == kind and e[1] == step)


class _Hooks(Hooks):
    def __init__(self, log: Log) -> None:
        self.log = log

    def on_step(self, event: StepEvent) -> Action:
        stack = self.log.open.setdefault(event.branch, [])
        if event.kind == "begin":
            stack.append(event.name)
        elif stack and stack[-1] == event.name:
            stack.pop()
        self.log.events.append((event.kind, event.name))
        return Action.CONTINUE


class _Backend(NullBackend):
    def __init__(self, log: Log) -> None:
        super().__init__(REGISTRY)
        self.log = log

    def start(self, call: AbilityCall) -> None:
        stack = self.log.open.get(call.branch) or []
        self.log.events.append(("call", stack[-1] if stack else None, call.name, dict(call.args)))
        super().start(call)


def run_logged(text: str, file: str = "assembly.pl") -> tuple[RunResult, Log]:
    log = Log()
    exe = build(load_source(text, file, ()))
    result = Machine(exe, _Backend(log), hooks=_Hooks(log)).run()
    return result, log
