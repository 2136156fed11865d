"""Backends by name, for `plvm --backend NAME`.

A backend factory takes the options given on the command line (`--backend-option k=v`,
plus "program" → the program path) and returns a `vm.backend.Backend`. Register one with
`register_backend("name", factory)`, or add a lazily imported entry `"module:function"`
to `LAZY_BACKENDS` (so `sim` and `ur` need not be imported to run with `null`).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping

from vm.backend import Backend, NullBackend

BackendFactory = Callable[[Mapping[str, str]], Backend]

BACKENDS: dict[str, BackendFactory] = {"null": lambda options: NullBackend()}
LAZY_BACKENDS: dict[str, str] = {
    "sim": "abilities.sim.backend:create_backend",
    "ur": "abilities.ur.backend:create_backend",
}


class UnknownBackend(LookupError):
    """No backend of that name (or its module cannot be imported)."""


def register_backend(name: str, factory: BackendFactory) -> None:
    """Make `factory` available as `--backend name` (replacing any lazy entry)."""
    BACKENDS[name] = factory
    LAZY_BACKENDS.pop(name, None)


def available() -> list[str]:
    return sorted({*BACKENDS, *LAZY_BACKENDS})


def get_factory(name: str) -> BackendFactory:
    """The factory of backend `name`; raises `UnknownBackend` listing what is available."""
    if name in BACKENDS:
        return BACKENDS[name]
    if name in LAZY_BACKENDS:
        module, _, attr = LAZY_BACKENDS[name].partition(":")
        try:
            factory: BackendFactory = getattr(importlib.import_module(module), attr)
        except (ImportError, AttributeError) as e:
            raise UnknownBackend(f"backend '{name}' is not available ({LAZY_BACKENDS[name]}: {e})") from None
        return factory
    raise UnknownBackend(f"unknown backend '{name}'; available: {', '.join(available())}")
