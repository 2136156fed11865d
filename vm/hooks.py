"""Hooks for stepping and breakpoints, at steps and at source lines.

A `Hooks` object is given to `Machine`; its methods are called at step boundaries and
(only if `wants_lines` is true) before each new source line a task executes. Returning
`Action.PAUSE` makes `Machine.run()` return with status "paused"; calling `run()` again
resumes exactly where it stopped. Line hooks make the machine run one instruction per
slice, so they cost nothing when unused.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from pl_lang.ast import Span


class Action(Enum):
    CONTINUE = "continue"
    PAUSE = "pause"


@dataclass(frozen=True)
class StepEvent:
    """A step boundary: `kind` is "begin", "completed", "failed", "cancelled" or
    "skipped"; `time` is backend time [s]; `seq` is the step's index in the run's step
    list (the same for its begin and its end); `span` is the `step` header."""

    kind: str
    name: str
    task: int
    branch: str
    time: float
    error: str | None = None
    seq: int = -1
    span: Span | None = None


class Hooks:
    """Base class: override what you need; the defaults do nothing."""

    wants_lines: bool = False

    def on_step(self, event: StepEvent) -> Action:
        return Action.CONTINUE

    def on_line(self, task: int, span: Span) -> Action:
        return Action.CONTINUE

    def skip_step(self, event: StepEvent) -> bool:
        """Asked with the "begin" event before a step's body runs: true skips the body
        (the step is recorded as "skipped" and `on_step` gets a "skipped" event instead
        of "begin"). Used by `plvm --resume` (`vm.journal`)."""
        return False


class HookChain(Hooks):
    """Several hooks as one: every hook sees every event; the run pauses if any hook
    asks to, and a step is skipped if any hook skips it."""

    def __init__(self, *hooks: Hooks) -> None:
        self.hooks = hooks

    @property
    def wants_lines(self) -> bool:  # type: ignore[override]
        return any(h.wants_lines for h in self.hooks)

    def on_step(self, event: StepEvent) -> Action:
        actions = [h.on_step(event) for h in self.hooks]
        return Action.PAUSE if Action.PAUSE in actions else Action.CONTINUE

    def on_line(self, task: int, span: Span) -> Action:
        actions = [h.on_line(task, span) for h in self.hooks if h.wants_lines]
        return Action.PAUSE if Action.PAUSE in actions else Action.CONTINUE

    def skip_step(self, event: StepEvent) -> bool:
        return any([h.skip_step(event) for h in self.hooks])


@dataclass
class Breakpoints(Hooks):
    """Pause before steps named in `steps` begin and before lines `(file, line)` in `lines`.

    `events` logs every step event; `hits` every breakpoint hit."""

    steps: set[str] = field(default_factory=set)
    lines: set[tuple[str, int]] = field(default_factory=set)
    events: list[StepEvent] = field(default_factory=list)
    hits: list[str] = field(default_factory=list)

    @property
    def wants_lines(self) -> bool:  # type: ignore[override]
        return bool(self.lines)

    def on_step(self, event: StepEvent) -> Action:
        self.events.append(event)
        if event.kind == "begin" and event.name in self.steps:
            self.hits.append(f"step {event.name}")
            return Action.PAUSE
        return Action.CONTINUE

    def on_line(self, task: int, span: Span) -> Action:
        if (span.file, span.line) in self.lines or ("*", span.line) in self.lines:
            self.hits.append(f"line {span.line}")
            return Action.PAUSE
        return Action.CONTINUE


@dataclass
class Stepper(Hooks):
    """Single-stepping: pause before every new source line of any task (`lines` logs
    `(task, file, line)` of each pause). Set `enabled = False` to run on."""

    enabled: bool = True
    lines: list[tuple[int, str, int]] = field(default_factory=list)

    @property
    def wants_lines(self) -> bool:  # type: ignore[override]
        return self.enabled

    def on_line(self, task: int, span: Span) -> Action:
        self.lines.append((task, span.file, span.line))
        return Action.PAUSE
