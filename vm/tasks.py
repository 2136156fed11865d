"""Tasks, frames, blocks and step records: the state the VM's scheduler works on.

A `Task` is one thread of PL execution: the program's main task, or one per `parallel`
branch. A branch's base frame shares the locals of the frame that ran `parallel` (the
compiler gives branch-local bindings their own slots), so branches see the enclosing
bindings. `StepRecord`s form the step journal.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from pl_lang.ast import Span
from vm.backend import AbilityCall
from vm.bytecode import Code
from vm.quicken import quicken

TRY, STEP, TIMEOUT = 0, 1, 2
END_STATES = frozenset({"done", "failed", "cancelled"})


class TaskState(Enum):
    READY = "ready"
    WAITING = "waiting"      # on an ability call
    JOINING = "joining"      # on its parallel branches
    SYNCING = "syncing"      # at a `sync`, on its sibling branches
    DONE = "done"
    FAILED = "failed"
    CANCELLED = "cancelled"


@dataclass
class StepRecord:
    """One executed step: status "running", "completed", "failed", "cancelled" or
    "skipped" (a hook's `skip_step` said so: its body did not run); times are backend
    time [s]; `seq` is its index in the run's step list, `span` the `step` header."""

    name: str
    task: int
    branch: str
    start: float
    status: str = "running"
    error: str | None = None
    end: float | None = None
    seq: int = -1
    span: Span | None = None

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "status": self.status, "error": self.error,
                "branch": self.branch, "start": self.start, "end": self.end}


class Block:
    """An open `try` (handler pc, stack depth), `step` (its record; `handler` its undo pc or
    0) or `timeout` (its `deadline` [s] of backend time, `limit` [s] and the call id of its
    backend `timer`, or 0) of a frame. `old` marks the blocks that were open when their task
    was cancelled (`vm.cancel`): their `try`s no longer catch, their steps end `cancelled`."""

    __slots__ = ("deadline", "depth", "handler", "kind", "limit", "old", "step", "timer")

    def __init__(self, kind: int, handler: int = 0, depth: int = 0, step: StepRecord | None = None) -> None:
        self.kind = kind
        self.handler = handler
        self.depth = depth
        self.step = step
        self.deadline = 0.0
        self.limit = 0.0
        self.timer = 0
        self.old = False


class Frame:
    """An activation: its code, pc, locals, the stack height at entry and open blocks."""

    __slots__ = ("base", "blocks", "code", "fast", "instrs", "locals", "pc")

    def __init__(self, code: Code, locals_: list[Any], base: int, pc: int = 0) -> None:
        self.code = code
        self.instrs = code.instrs
        self.fast = code.fast or quicken(code)  # what the interpreter runs (vm.quicken)
        self.locals = locals_
        self.base = base
        self.pc = pc
        self.blocks: list[Block] = []


@dataclass(eq=False)
class Task:
    """A thread of PL execution (see the module docstring)."""

    id: int
    frames: list[Frame]
    branch: str = ""
    branch_name: str | None = None
    parent: Task | None = None
    depth_offset: int = 0
    stack: list[Any] = field(default_factory=list)
    state: TaskState = TaskState.READY
    children: list[Task] = field(default_factory=list)
    remaining: int = 0
    join_pc: int = 0
    call: AbilityCall | None = None
    last_line: tuple[str, int] | None = None
    last_error: Any = None  # the error a `try` handler (or retry) is handling
    pending: list[Any] = field(default_factory=list)  # errors re-raised after their undo block
    sync_name: str | None = None
    cancelling: bool = False  # cancelled, running its undo blocks (vm.cancel)
    failure: Any = None  # the error raised here once its branches have ended (a branch failed, a timeout)

    def ended(self) -> bool:
        return self.state.value in END_STATES

    def label(self) -> str:
        if not self.branch:
            return "main"
        return f"branch {self.branch}" + (f" '{self.branch_name}'" if self.branch_name else "")

    def open_steps(self) -> list[StepRecord]:
        """Open steps of this task, outermost first (not those of its parent)."""
        return [b.step for f in self.frames for b in f.blocks if b.kind == STEP and b.step is not None]

    def innermost_step(self) -> str | None:
        t: Task | None = self
        while t is not None:
            steps = t.open_steps()
            if steps:
                return steps[-1].name
            t = t.parent
        return None
