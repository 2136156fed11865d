"""Fixtures shared by the tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from fcm.paths import ALLOW_ENV


@pytest.fixture
def outside_paths(monkeypatch: pytest.MonkeyPatch) -> None:
    """Lift the project rule of `fcm.paths` for one test: the third-party test data
    (`../shared/testdata`) lives outside the folder of the designs that name its meshes."""
    monkeypatch.setenv(ALLOW_ENV, "1")


@pytest.fixture
def cache_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty user cache folder (`XDG_CACHE_HOME`) for one test, the geometry caches on
    (`fcm.cache`): the caches between runs are tested without the user's own."""
    root = tmp_path / "cache"
    monkeypatch.setenv("XDG_CACHE_HOME", str(root))
    monkeypatch.delenv("AUTO_ASSEMBLY_MESH_CACHE", raising=False)
    return root
