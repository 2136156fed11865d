"""The replay sampled on the poses-only scene (`build_scene(poses_only=True)`) with its layout
kept between runs (`model_cache.replay_layout`): the same poses as the full scene, and the
same replay file, byte for byte, as the full scene gives with no cache at all."""

from __future__ import annotations

import base64
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import trimesh
from sim_fixtures import CELL, EXAMPLE, TOOLING

import abilities.sim  # noqa: F401
from abilities.sim import recording
from abilities.sim.model_cache import replay_layout
from abilities.sim.scene import build_scene
from fcm.loaders import load_cell, load_design
from fcm.pose import Pose
from vm.cli import main as plvm_main

PROGRAM = Path(__file__).resolve().parents[1] / "programs" / "pick_place_a.pl"
OPTIONS = ["--backend", "sim", "--backend-option", f"cell={CELL}", "--backend-option",
           f"design={EXAMPLE / 'design_v2.json'}", "--backend-option", f"tooling={TOOLING}"]


def test_poses_only_scene_has_the_full_scenes_poses(cache_home: Path) -> None:
    cell, design = load_cell(CELL), load_design(EXAMPLE / "design_v2.json")
    full, light = build_scene(cell, design), build_scene(cell, design, poses_only=True)
    names = [full.model.body(i).name for i in range(full.model.nbody)]
    assert names == [light.model.body(i).name for i in range(light.model.nbody)]
    assert light.model.nmesh == 0 and full.model.nmesh > 0 and light.inputs_key == full.inputs_key is not None
    assert light.mocap == full.mocap and light.qpos_adr.keys() == full.qpos_adr.keys()
    rng = np.random.default_rng(5)
    for k in range(4):
        for s in (full, light):
            for r, adr in s.qpos_adr.items():
                s.set_joints(r, rng.uniform(-3, 3, 6) if s is full else full.data.qpos[adr])
            s.set_part("A", Pose.from_xyz_rpy(0.1 * k, 0.2, 0.8, 0.3, 0.0, 0.5))
            s.set_fingers("ur_right", 0.01 + 0.02 * k)
            s.forward()
        np.testing.assert_array_equal(full.data.xpos, light.data.xpos)
        np.testing.assert_array_equal(full.data.xquat, light.data.xquat)


def _replay(tmp_path: Path, name: str) -> bytes:
    report = tmp_path / name / "r.json"
    report.parent.mkdir()
    assert plvm_main([str(PROGRAM), *OPTIONS, "--quiet", "--report", str(report)]) == 0
    return report.with_name(json.loads(report.read_text())["replay"]).read_bytes()


def test_replay_file_equals_the_full_scenes(tmp_path: Path, cache_home: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AUTO_ASSEMBLY_MESH_CACHE", "0")
    truth = _replay(tmp_path, "no-cache")  # sampled on the full scene, as before the cache
    monkeypatch.delenv("AUTO_ASSEMBLY_MESH_CACHE")
    assert _replay(tmp_path, "cold") == truth  # layout from the full scene, poses from the light one
    [layout] = (cache_home / "auto-assembly" / "replay-layouts").glob("*.json")
    with monkeypatch.context() as m:
        def no_layout(*_a: object, **_k: object) -> None:
            raise AssertionError("layout computed: the cache entry was not used")

        m.setattr(recording, "replay_layout", no_layout)
        assert _replay(tmp_path, "warm") == truth  # layout from the cache
    layout.write_text("{not json")
    assert _replay(tmp_path, "corrupt") == truth  # computed again
    assert set(json.loads(layout.read_text())) >= {"meshes", "geoms", "bodies", "camera", "body_ids", "moving_ids"}


def test_a_changed_mesh_gets_its_own_layout(tmp_path: Path, cache_home: Path) -> None:
    def layout(folder: Path) -> dict[str, object]:
        cell, design = load_cell(folder / "cell.json"), load_design(folder / "design_v2.json")
        light = build_scene(cell, design, poses_only=True)
        return replay_layout(light.inputs_key, lambda: build_scene(cell, design), recording.REPLAY_MESH_FACES)

    def extent(lay: dict[str, object], part: str) -> np.ndarray:
        [g] = [g for g in lay["geoms"] if g["name"] == f"part/{part}"]  # type: ignore[attr-defined]
        v = np.frombuffer(base64.b64decode(lay["meshes"][g["mesh"]]["vertices"]), dtype=np.float32)  # type: ignore[index]
        return np.ptp(v.reshape(-1, 3), axis=0)

    folder = tmp_path / "example"
    shutil.copytree(EXAMPLE, folder)
    before = layout(folder)
    part = load_design(folder / "design_v2.json").parts[0]
    mesh = trimesh.load((folder / part.mesh).resolve(), force="mesh")
    mesh.apply_scale(1.25)
    mesh.export((folder / part.mesh).resolve())
    after = layout(folder)
    assert len(list((cache_home / "auto-assembly" / "replay-layouts").glob("*.json"))) == 2
    np.testing.assert_allclose(extent(after, part.id), 1.25 * extent(before, part.id), rtol=1e-5)
