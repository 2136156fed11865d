"""The `--backend-option KEY=VALUE` keys each backend accepts, declared in one place.

`plvm` checks the keys before it builds a backend (so a misspelt key is bad input, exit 2,
with the known keys and a did-you-mean, as FCM files reject unknown fields), without
importing the backend's module. A backend's keys are a dict `key -> one-line help` in
`BACKEND_OPTIONS`, or, for a backend whose options are declared next to its code, a lazily
imported `"module:attribute"` in `LAZY_OPTIONS` (a mapping or a collection of keys). Adding
a key is one line in the backend's dict. The key `program` (the program path) is plvm's own.
A backend with no declaration accepts any key (a backend registered by a user).
"""

from __future__ import annotations

import difflib
import importlib
from collections.abc import Collection, Mapping

SIM_CONTEXT: dict[str, str] = {
    "bop": "BOP file; it names the design and the cell (relative to it)",
    "cell": "cell file (overrides the BOP's)",
    "design": "design file (overrides the BOP's)",
    "tooling": "tooling database (JSON or SQLite)",
}
"""Where the sim backend (and the ur backend) find the job: `abilities.sim.context`."""

BACKEND_OPTIONS: dict[str, dict[str, str]] = {
    "null": {},
    "sim": {
        **SIM_CONTEXT,
        "timeout": "motion planner timeout per query [s]",
        "snapshot": "PNG of the twin as the run left it, written when plvm closes the backend",
        "seed": "run seed of the motion planner (as plvm --seed)",
        "video": "MP4 file: the twin recorded at 30 fps of simulated time (docs/run_report.md)",
        "checks": "'all' (default) or 'kinematic': without the held-part, support, grasp-width, finger, tool and insertion checks (docs/sim.md)",
        "insertion": "'physics' (default) or 'kinematic': final approaches simulated with contacts and a compliant tool, or not (docs/sim.md)",
    },
}
"""Backend name -> its option keys with a one-line help each."""

LAZY_OPTIONS: dict[str, str] = {"ur": "abilities.ur.config:OPTION_KEYS"}
"""Backend name -> `module:attribute` holding its keys (imported only to check them)."""

OWN_KEYS = frozenset({"program", "output_dir"})
"""Keys plvm itself puts into the options."""


class UnknownOption(ValueError):
    """A `--backend-option` key the backend does not declare; `known` lists its keys."""

    def __init__(self, backend: str, key: str, known: list[str]) -> None:
        close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        super().__init__(f"--backend-option {key}: unknown option of backend '{backend}'{hint}; "
                         f"known: {', '.join(known) or 'none'}")
        self.backend, self.key, self.known = backend, key, known


def known_options(backend: str) -> list[str] | None:
    """The sorted keys `backend` accepts, or None when it declares none (any key goes)."""
    if backend in BACKEND_OPTIONS:
        return sorted(BACKEND_OPTIONS[backend])
    if backend in LAZY_OPTIONS:
        module, _, attr = LAZY_OPTIONS[backend].partition(":")
        keys: Collection[str] | Mapping[str, str] = getattr(importlib.import_module(module), attr)
        return sorted(keys)
    return None


def check_options(backend: str, options: Mapping[str, str]) -> None:
    """Raise `UnknownOption` for the first key of `options` that `backend` does not declare."""
    known = known_options(backend)
    if known is None:
        return
    for key in options:
        if key not in OWN_KEYS and key not in known:
            raise UnknownOption(backend, key, known)
