"""One-call helpers: source text or file → checked, compiled and run."""

from __future__ import annotations

from pathlib import Path
from typing import TextIO

from abilities.registry import REGISTRY, AbilityRegistry
from pl_lang.checker import check
from pl_lang.loader import Unit, load_file, load_source
from vm.backend import Backend, NullBackend
from vm.bytecode import Executable
from vm.codegen import compile_unit
from vm.hooks import Hooks
from vm.machine import DEFAULT_MAX_INSTRUCTIONS, Machine, RunResult


def build(unit: Unit, registry: AbilityRegistry = REGISTRY) -> Executable:
    """Check (raising `PLCheckErrors`) and compile a loaded unit."""
    check(unit, registry)
    return compile_unit(unit, registry)


def compile_source(text: str, file: str = "<string>", search_path: tuple[Path, ...] | None = None) -> Executable:
    return build(load_source(text, file, search_path))


def compile_file(path: str | Path) -> Executable:
    return build(load_file(path))


def run_source(text: str, file: str = "<string>", backend: Backend | None = None, *,
               out: TextIO | None = None, max_instructions: int = DEFAULT_MAX_INSTRUCTIONS,
               hooks: Hooks | None = None) -> RunResult:
    """Parse, check, compile and run `text`; syntax and check errors are raised."""
    exe = compile_source(text, file)
    return Machine(exe, backend if backend is not None else NullBackend(), out=out,
                   max_instructions=max_instructions, hooks=hooks).run()
