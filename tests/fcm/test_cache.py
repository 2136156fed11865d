"""`fcm.cache`: the cache folder's checks, npz entries and pruning by size."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from fcm.cache import cache_folder, load_arrays, prune, save_arrays


def test_prune_keeps_the_most_recent_within_the_size(tmp_path: Path) -> None:
    for k, size in enumerate((40, 30, 20, 10)):  # e0 the oldest
        p = tmp_path / f"e{k}.mjb"
        p.write_bytes(b"x" * size)
        os.utime(p, (1000 + k, 1000 + k))
    (tmp_path / "other.json").write_bytes(b"y" * 500)
    prune(tmp_path, "*.mjb", 60)  # e3 + e2 + e1 = 60
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e1.mjb", "e2.mjb", "e3.mjb", "other.json"]
    prune(tmp_path, "*.mjb", 5)  # the newest is kept even if it alone is over
    assert sorted(p.name for p in tmp_path.glob("*.mjb")) == ["e3.mjb"]


def test_folder_and_arrays(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("AUTO_ASSEMBLY_MESH_CACHE", raising=False)
    folder = cache_folder("things")
    assert folder == tmp_path / "auto-assembly" / "things" and (folder.stat().st_mode & 0o777) == 0o700
    v = np.arange(12.0).reshape(4, 3)
    save_arrays(folder, "k", v=v)
    [got] = load_arrays(folder, "k", ("v",)) or [None]
    assert np.array_equal(got, v)
    assert load_arrays(folder, "k", ("missing",)) is None and load_arrays(folder, "nothing", ("v",)) is None
    folder.chmod(0o777)  # others may write to it: not used
    assert cache_folder("things") is None
    monkeypatch.setenv("AUTO_ASSEMBLY_MESH_CACHE", "0")
    assert cache_folder("other") is None
