"""The replay's decimated meshes kept between runs: the same result from the cache as
computed, an unreadable entry computed again, and no cache when it is switched off."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from abilities.sim.recording import decimated


def _sphere() -> tuple[np.ndarray, np.ndarray]:
    m = trimesh.creation.icosphere(subdivisions=3)  # 1280 triangles
    return np.asarray(m.vertices, dtype=np.float32), np.asarray(m.faces, dtype=np.int32)


def _entries(root: Path) -> list[Path]:
    return sorted((root / "auto-assembly" / "replay-meshes").glob("*.npz"))


def test_cached_result_equals_the_computed_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("AUTO_ASSEMBLY_MESH_CACHE", raising=False)
    v, f = _sphere()
    tm = trimesh.Trimesh(v, f, process=True).simplify_quadric_decimation(face_count=200)  # independent of the cache
    v1, f1 = decimated(v, f, 200)
    assert np.array_equal(v1, tm.vertices) and np.array_equal(f1, tm.faces)
    assert 0 < len(f1) <= 400 < len(f)
    [entry] = _entries(tmp_path)
    v2, f2 = decimated(v, f, 200)  # read back from the entry
    assert np.array_equal(v1, v2) and np.array_equal(f1, f2)
    entry.write_bytes(b"not an npz file")  # unreadable: computed again, and rewritten
    v3, f3 = decimated(v, f, 200)
    assert np.array_equal(v1, v3) and np.array_equal(f1, f3)
    assert entry.read_bytes()[:2] == b"PK"
    decimated(v, f, 300)  # another face count, another entry
    assert len(_entries(tmp_path)) == 2


def test_cache_switched_off(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("AUTO_ASSEMBLY_MESH_CACHE", "0")
    v, f = _sphere()
    decimated(v, f, 200)
    assert _entries(tmp_path) == []
