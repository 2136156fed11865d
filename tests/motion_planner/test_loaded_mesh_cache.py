"""The triangles trimesh loads from mesh files, kept between runs (`collision.load_mesh`,
`fcm.cache`): the same arrays from the cache as trimesh loads, a changed file or material
file not served from the cache, an unreadable entry loaded again, no cache when switched off."""

from __future__ import annotations

import shutil
from pathlib import Path

import airo_models
import numpy as np
import pytest
import trimesh

from abilities.motion_planner.collision import load_mesh

UR5E = Path(airo_models.get_urdf_path("ur5e")).parent / "collision"
ROBOTIQ = Path(airo_models.get_urdf_path("robotiq_2f_85")).parent.parent / "meshes" / "collision"
STL = Path(__file__).resolve().parents[2] / "examples" / "paper_profiles" / "meshes" / "connector_cube_40.stl"


def _load(path: Path, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> trimesh.Trimesh:
    return load_mesh.__wrapped__(str(path), scale)  # past the in-process cache


def _entries(root: Path) -> list[Path]:
    return sorted((root / "auto-assembly" / "loaded-meshes").glob("*.npz"))


@pytest.mark.parametrize("path", [UR5E / "upperarm.obj", UR5E / "wrist3.obj", ROBOTIQ / "robotiq_arg2f_base_link.obj", STL])
def test_cached_triangles_equal_the_loaded_ones(path: Path, cache_home: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    scale = (0.001, 0.001, 0.001) if path.suffix == ".stl" else (1.0, 1.0, 1.0)
    truth = trimesh.load(str(path), force="mesh")  # independent of the cache
    truth.apply_scale(scale)
    first = _load(path, scale)  # loaded by trimesh, and written
    assert len(_entries(cache_home)) == 1

    def no_loading(*_a: object, **_k: object) -> None:
        raise AssertionError("trimesh.load called: the entry was not used")

    monkeypatch.setattr(trimesh, "load", no_loading)
    second = _load(path, scale)  # read back
    for m in (first, second):
        assert np.array_equal(m.vertices, truth.vertices) and np.array_equal(m.faces, truth.faces)
        assert m.vertices.dtype == truth.vertices.dtype and m.faces.dtype == truth.faces.dtype


def test_changed_files_are_loaded_again(tmp_path: Path, cache_home: Path) -> None:
    folder = tmp_path / "mesh"
    folder.mkdir()
    obj = folder / "wrist3.obj"
    shutil.copy(UR5E / "wrist3.obj", obj)
    shutil.copy(UR5E / "wrist3.mtl", folder / "wrist3.mtl")
    before = _load(obj)
    lines = obj.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("v "))
    lines[k] = "v 0.5 0.5 0.5"  # one vertex moved
    obj.write_text("\n".join(lines) + "\n")
    after = _load(obj)
    assert len(_entries(cache_home)) == 2
    assert np.isclose(after.vertices, 0.5).all(axis=1).any() and not np.isclose(before.vertices, 0.5).all(axis=1).any()
    (folder / "wrist3.mtl").write_text("newmtl None\nKd 0.1 0.2 0.3\n")  # its material file changed
    _load(obj)
    assert len(_entries(cache_home)) == 3


def test_an_unreadable_entry_is_loaded_again(cache_home: Path) -> None:
    path = UR5E / "wrist3.obj"
    good = _load(path)
    [entry] = _entries(cache_home)
    entry.write_bytes(b"not an npz file")
    again = _load(path)
    assert np.array_equal(again.vertices, good.vertices) and np.array_equal(again.faces, good.faces)
    assert entry.read_bytes()[:2] == b"PK"  # written again


def test_cache_switched_off(cache_home: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AUTO_ASSEMBLY_MESH_CACHE", "0")
    _load(UR5E / "wrist3.obj")
    assert _entries(cache_home) == []
