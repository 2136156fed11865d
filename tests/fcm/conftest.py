"""Fixtures for the FCM tests (helpers live in fcm_fixtures.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
from fcm_fixtures import EXAMPLE, copy_example


@pytest.fixture(scope="session")
def example_dir() -> Path:
    """The committed paper example (read only)."""
    return EXAMPLE


@pytest.fixture
def example_copy(tmp_path: Path) -> Path:
    """A writable copy of the paper example's FCM files and meshes in `tmp_path`."""
    return copy_example(tmp_path)
