"""Fixtures: the paper's two-UR5e cell and design v2 with its tooling, as a sim backend."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest
from sim_fixtures import CELL, DESIGN, TOOLING, Caller

from abilities.sim.backend import SimBackend, from_files


@pytest.fixture
def backend() -> SimBackend:
    return from_files(CELL, DESIGN, tooling=TOOLING)


@pytest.fixture
def call(backend: SimBackend) -> Callable[..., Any]:
    return Caller(backend)
