"""The step journal (`plvm --journal FILE`) and resuming from it (`plvm --resume FILE`).

A journal is a JSON-lines file, one object per line, flushed line by line (a crash leaves
a valid prefix):

* `{"event": "run", "journal": 1, "program": "p.pl", "sha256": "…", "resume": false,
  "wall": 1765682000.0}` opens every run (a resumed run appends its own);
* one line per step event: `{"event": "begin" | "completed" | "failed" | "cancelled" |
  "skipped", "step": "op1 unload A", "span": "p.pl:5:5", "occurrence": 0, "branch": "",
  "time": 0.0, "wall": 1765682000.1, "error": null}` with `time` the backend time [s]
  and `wall` the Unix time [s]; a `completed` line also has `"state": {…}` when the
  backend implements `vm.backend.SavesState` (`Journal.attach`): its world at that
  instant;
* `{"event": "end", "status": "completed" | "failed" | "stopped", "time": …, "wall": …}`
  closes a run that ended (no such line after a crash).

A step is identified by its **key**: name, span of its `step` header (file name without
folders, line, column), branch path and occurrence (0 the first time that name, span and
branch began in the run, 1 the next, …). `sha256` is the hash of the program's text (the
main file and every file it imports, in load order).

Resuming re-runs the program; a step whose key the journal records as completed (or
skipped, in an earlier resume) is **skipped**: its body does not run and the report
marks it `skipped`. Code outside steps runs again. Bindings made inside a step are local
to its block, so they cannot be read after it; what a step could still change outside
itself is refused up front: a completed step is only skipped if its body (lexically)
assigns no binding declared outside it, has no `return` and no `break`/`continue` of a
loop outside it, and calls no proc that (transitively) assigns a global (`vm.skippable`).
The world the steps changed (robots, parts, the database) is assumed to be where the
journal left it; a backend that saves its state is restored, before the run starts, to the
state saved with the last `completed` line that carries one (`Journal.attach`).
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from pl_lang.loader import Unit
from vm.backend import SavesState, StateMismatch
from vm.hooks import Action, Hooks, StepEvent
from vm.skippable import span_label, unskippable_steps

JOURNAL_VERSION = 1


class JournalError(Exception):
    """A journal that cannot be read or does not fit the program: `file`, `line` (0 if
    none) and `message`; str is `file:line: message`."""

    def __init__(self, file: str, line: int, message: str) -> None:
        self.file, self.line, self.message = file, line, message
        super().__init__(f"{file}:{line}: {message}" if line else f"{file}: {message}")


@dataclass(frozen=True)
class StepKey:
    """The stable identity of one execution of a step (see the module docstring)."""

    name: str
    span: str
    branch: str
    occurrence: int


def program_hash(unit: Unit) -> str:
    """SHA-256 (hex) of the text of every module of `unit`, in load order."""
    h = hashlib.sha256()
    for mod in unit.modules:
        try:
            data = Path(mod.file).read_bytes()
        except OSError:  # a source given as text: hash its syntax tree
            data = repr(mod).encode()
        h.update(len(data).to_bytes(8, "little") + data)
    return h.hexdigest()


@dataclass(frozen=True)
class SavedState:
    """The backend state saved with a `completed` line: the journal's `line` number, the
    `step` name and the `state` dict (`vm.backend.SavesState`)."""

    line: int
    step: str
    state: dict[str, Any]


# -- reading --------------------------------------------------------------------------
def read_journal(path: Path, digest: str) -> tuple[dict[StepKey, str], int]:
    """The keys of steps `path` records as completed (or skipped) → the step name, and the
    length [bytes] of its valid prefix (an unterminated last line is a crash's fragment).

    Raises `JournalError` if the file is unreadable, malformed or from another program."""
    done, valid, _ = scan_journal(path, digest)
    return done, valid


def scan_journal(path: Path, digest: str) -> tuple[dict[StepKey, str], int, SavedState | None]:
    """`read_journal`, plus the backend state saved with the last `completed` line (in file
    order) that carries one (None if no line does)."""
    saved: SavedState | None = None
    try:
        data = path.read_bytes()
    except OSError as e:
        raise JournalError(str(path), 0, f"cannot read journal: {e.strerror or e}") from None
    done: dict[StepKey, str] = {}
    valid = 0
    lines = data.split(b"\n")
    for no, raw in enumerate(lines[:-1], 1):  # the last piece is '' or an unterminated fragment
        try:
            obj = json.loads(raw)
            if not isinstance(obj, dict):
                raise ValueError("not an object")
            event = obj["event"]
            if no == 1 and event != "run":
                raise ValueError("the first line must be a 'run' header")
            if event == "run":
                if obj.get("journal") != JOURNAL_VERSION:
                    raise ValueError(f"journal version {obj.get('journal')!r}, expected {JOURNAL_VERSION}")
                if obj["sha256"] != digest:
                    raise JournalError(str(path), no, f"made from a different program (sha256 {str(obj['sha256'])[:12]}…, "
                                       f"this program {digest[:12]}…); run without --resume")
            elif event in ("completed", "skipped"):
                done[StepKey(obj["step"], obj["span"], obj["branch"], obj["occurrence"])] = obj["step"]
                if event == "completed" and "state" in obj:
                    if not isinstance(obj["state"], dict):
                        raise ValueError("'state' must be an object")
                    saved = SavedState(no, str(obj["step"]), obj["state"])
        except (ValueError, KeyError, TypeError) as e:
            raise JournalError(str(path), no, f"not a plvm journal line: {e}") from None
        valid += len(raw) + 1
    if valid == 0:
        raise JournalError(str(path), 0, "empty journal (no 'run' header)")
    return done, valid, saved


# -- writing --------------------------------------------------------------------------
class Journal(Hooks):
    """Writes the journal of a run to `stream` and skips the steps in `completed`.

    Use `Journal.create` / `Journal.resume`; give it to `Machine(hooks=...)` (with other
    hooks through `HookChain`), and call `close` when the run ends."""

    def __init__(self, stream: IO[str], completed: dict[StepKey, str] | None = None,
                 clock: Callable[[], float] = time.time, saved: SavedState | None = None,
                 path: str = "journal") -> None:
        self.stream = stream
        self.completed = completed or {}
        self.clock = clock
        self.saved = saved
        """The state to restore on resume (the last saved one), given to `attach`."""
        self.path = path
        self.backend: SavesState | None = None
        self.skipped: list[StepKey] = []
        self._keys: dict[int, StepKey] = {}
        self._seen: dict[tuple[str, str, str], int] = {}

    @classmethod
    def create(cls, path: Path, unit: Unit, program: str) -> Journal:
        """A new journal at `path` (replaced if it exists); raises `JournalError`."""
        try:
            stream = path.open("w", encoding="utf-8")
        except OSError as e:
            raise JournalError(str(path), 0, f"cannot write journal: {e.strerror or e}") from None
        j = cls(stream, path=str(path))
        j._write({"event": "run", "journal": JOURNAL_VERSION, "program": program,
                  "sha256": program_hash(unit), "resume": False, "wall": j.clock()})
        return j

    @classmethod
    def resume(cls, path: Path, unit: Unit, program: str) -> Journal:
        """Continue the journal at `path`, skipping the steps it records as completed.

        Raises `JournalError` if it belongs to another program or a completed step
        cannot be skipped (`unskippable_steps`)."""
        digest = program_hash(unit)
        done, valid, saved = scan_journal(path, digest)
        bad = unskippable_steps(unit)
        for key in done:
            if key.span in bad:
                raise JournalError(str(path), 0, f"cannot resume: step '{key.name}' ({key.span}) is recorded as "
                                   f"completed but {bad[key.span]}, so skipping it would change the program")
        try:
            stream = path.open("r+", encoding="utf-8")
            stream.truncate(valid)
            stream.seek(valid)
        except OSError as e:
            raise JournalError(str(path), 0, f"cannot write journal: {e.strerror or e}") from None
        j = cls(stream, done, saved=saved, path=str(path))
        j._write({"event": "run", "journal": JOURNAL_VERSION, "program": program, "sha256": digest,
                  "resume": True, "wall": j.clock()})
        return j

    def attach(self, backend: object) -> None:
        """Use `backend`'s state: if it implements `SavesState`, every `completed` line
        carries `save_state()`, and on resume the state saved with the journal's last
        completed step is restored into it now (call before the run starts). A backend
        without `SavesState` is left alone (saved states are then ignored).

        Raises `JournalError` (at the line of that step) if the state does not fit it."""
        if not isinstance(backend, SavesState):
            return
        self.backend = backend
        if self.saved is not None:
            try:
                backend.restore_state(self.saved.state)
            except StateMismatch as e:
                raise JournalError(self.path, self.saved.line, f"cannot resume: the state saved with step "
                                   f"'{self.saved.step}' does not fit the backend: {e}") from None

    def _write(self, obj: dict[str, Any]) -> None:
        self.stream.write(json.dumps(obj) + "\n")
        self.stream.flush()

    def skip_step(self, event: StepEvent) -> bool:
        span = span_label(event.span) if event.span is not None else "?"
        base = (event.name, span, event.branch)
        n = self._seen.get(base, 0)
        self._seen[base] = n + 1
        key = StepKey(event.name, span, event.branch, n)
        self._keys[event.seq] = key
        if key in self.completed:
            self.skipped.append(key)
            return True
        return False

    def on_step(self, event: StepEvent) -> Action:
        key = self._keys.get(event.seq)
        if key is None:  # a Machine without skip_step calls (cannot happen with this VM)
            key = StepKey(event.name, span_label(event.span) if event.span else "?", event.branch, -1)
        line = {"event": event.kind, "step": key.name, "span": key.span, "occurrence": key.occurrence,
                "branch": key.branch, "time": event.time, "wall": self.clock(), "error": event.error}
        if event.kind == "completed" and self.backend is not None:
            line["state"] = self.backend.save_state()
        self._write(line)
        return Action.CONTINUE

    def close(self, status: str, backend_time: float) -> None:
        """Write the `end` line (`status`: completed, failed or stopped) and close."""
        self._write({"event": "end", "status": status, "time": backend_time, "wall": self.clock()})
        self.stream.close()
