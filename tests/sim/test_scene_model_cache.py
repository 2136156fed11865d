"""The compiled scene kept between runs (`abilities.sim.model_cache`): the same model from the
cache as compiled without it, a changed mesh not served from the cache, a corrupt entry
compiled again, no cache when switched off, and two processes filling it at once."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh
from sim_fixtures import EXAMPLE

import abilities.sim  # noqa: F401
from abilities.sim.scene import CellScene, build_scene
from fcm.loaders import load_cell, load_design

ROOT = Path(__file__).resolve().parents[2]


def _entries(root: Path) -> list[Path]:
    return sorted((root / "auto-assembly" / "scene-models").glob("*.mjb"))


def _bytes(model: mujoco.MjModel) -> bytes:
    buf = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    return buf.tobytes()


def _example(tmp_path: Path) -> Path:
    """A copy of the paper's example (its meshes can be changed)."""
    folder = tmp_path / "example"
    shutil.copytree(EXAMPLE, folder)
    return folder


def _scene(folder: Path) -> CellScene:
    return build_scene(load_cell(folder / "cell.json"), load_design(folder / "design_v2.json"))


def test_cached_model_equals_the_compiled_one(tmp_path: Path, cache_home: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = _example(tmp_path)
    monkeypatch.setenv("AUTO_ASSEMBLY_MESH_CACHE", "0")
    compiled = _scene(folder)  # the ground truth: compiled, no cache
    assert compiled.spec is not None and _entries(cache_home) == []
    monkeypatch.delenv("AUTO_ASSEMBLY_MESH_CACHE")
    first = _scene(folder)  # compiled, and written
    assert first.spec is not None and len(_entries(cache_home)) == 1
    second = _scene(folder)  # from the cache
    assert second.spec is None
    assert _bytes(second.model) == _bytes(compiled.model) == _bytes(first.model)  # the whole model, byte for byte
    np.testing.assert_array_equal(compiled.model.mesh_vert, second.model.mesh_vert)
    np.testing.assert_array_equal(compiled.model.geom_rgba, second.model.geom_rgba)
    np.testing.assert_array_equal(compiled.data.xpos, second.data.xpos)
    assert compiled.mocap == second.mocap and compiled.qpos_adr.keys() == second.qpos_adr.keys()
    assert compiled.finger_bodies.keys() == second.finger_bodies.keys()
    q = [0.3, -1.2, 1.1, -0.4, 0.9, 0.2]
    for s in (compiled, second):
        s.set_joints("ur_right", q)
        s.set_fingers("ur_right", 0.03)
        s.forward()
    np.testing.assert_array_equal(compiled.data.xpos, second.data.xpos)
    np.testing.assert_array_equal(compiled.data.xquat, second.data.xquat)


def test_a_changed_mesh_is_compiled_again(tmp_path: Path, cache_home: Path) -> None:
    folder = _example(tmp_path)
    before = _scene(folder)
    design = load_design(folder / "design_v2.json")
    part = design.parts[0]
    path = (folder / part.mesh).resolve()
    mesh = trimesh.load(path, force="mesh")
    mesh.apply_scale(1.25)  # a different part, same file name
    mesh.export(path)
    after = _scene(folder)
    assert after.spec is not None  # not served from the cache
    assert len(_entries(cache_home)) == 2
    k = after.model.geom_dataid[after.model.geom(f"part/{part.id}").id]
    m = after.model
    verts = m.mesh_vert[m.mesh_vertadr[k]:m.mesh_vertadr[k] + m.mesh_vertnum[k]]
    kb = before.model.geom_dataid[before.model.geom(f"part/{part.id}").id]
    mb = before.model
    old = mb.mesh_vert[mb.mesh_vertadr[kb]:mb.mesh_vertadr[kb] + mb.mesh_vertnum[kb]]
    extent_new, extent_old = np.ptp(verts, axis=0), np.ptp(old, axis=0)
    np.testing.assert_allclose(extent_new, 1.25 * extent_old, rtol=1e-5)


def test_a_corrupt_entry_is_compiled_again(tmp_path: Path, cache_home: Path, capfd: pytest.CaptureFixture[str]) -> None:
    folder = _example(tmp_path)
    good = _bytes(_scene(folder).model)
    [entry] = _entries(cache_home)
    written = entry.read_bytes()
    for broken in (entry.read_bytes()[: len(good) // 2], b"not a model", b""):
        entry.write_bytes(broken)
        capfd.readouterr()
        again = _scene(folder)
        assert again.spec is not None and _bytes(again.model) == good
        assert "WARNING" not in capfd.readouterr().err  # MuJoCo's warning about the file is kept quiet
        assert entry.read_bytes() == written  # written again
    assert _scene(folder).spec is None


def test_a_copy_of_the_inputs_shares_the_entry(tmp_path: Path, cache_home: Path) -> None:
    assert _scene(_example(tmp_path)).spec is not None
    moved = _example(tmp_path / "elsewhere")  # the same files in another folder
    assert _scene(moved).spec is None and len(_entries(cache_home)) == 1


def test_cache_switched_off(tmp_path: Path, cache_home: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AUTO_ASSEMBLY_MESH_CACHE", "0")
    folder = _example(tmp_path)
    assert _scene(folder).spec is not None and _scene(folder).spec is not None
    assert _entries(cache_home) == []


BUILD = """
import sys
import abilities.sim
from pathlib import Path
from abilities.sim.scene import build_scene
from fcm.loaders import load_cell, load_design
f = Path(sys.argv[1])
s = build_scene(load_cell(f / "cell.json"), load_design(f / "design_v2.json"))
print(s.model.nmesh, s.model.ngeom)
"""


def test_two_processes_fill_the_cache_at_once(tmp_path: Path, cache_home: Path) -> None:
    folder = _example(tmp_path)
    env = {**os.environ, "XDG_CACHE_HOME": str(cache_home), "PYTHONPATH": str(ROOT)}
    procs = [subprocess.Popen([sys.executable, "-c", BUILD, str(folder)], env=env, cwd=ROOT,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [o[1] for o in outs]
    assert outs[0][0] == outs[1][0] and outs[0][0].strip()
    [entry] = _entries(cache_home)
    assert not [p for p in entry.parent.iterdir() if p.suffix != ".mjb"]  # no temporary file left
    loaded = _scene(folder)
    assert loaded.spec is None and f"{loaded.model.nmesh} {loaded.model.ngeom}" == outs[0][0].strip()
