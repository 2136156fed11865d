"""Designs for the sequence tests: synthetic solids written to a temp folder, and the
third-party assemblies of ../shared/testdata wrapped as designs (skipped when absent)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import manifold3d as mf
import numpy as np
import pytest
import trimesh

from fcm.pose import Pose

REPO = Path(__file__).resolve().parents[2]
TESTDATA = REPO.parent / "shared" / "testdata"
PAPER = REPO / "examples" / "paper_profiles"


def box(size: tuple[float, float, float], centre: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    m = trimesh.creation.box(extents=size)
    m.apply_translation(centre)
    return m


def from_manifold(solid: mf.Manifold) -> trimesh.Trimesh:
    out = solid.to_mesh()
    return trimesh.Trimesh(np.asarray(out.vert_properties)[:, :3], np.asarray(out.tri_verts), process=True)


def write_design(folder: Path, parts: dict[str, trimesh.Trimesh], joints: list[tuple[str, str]] | None = None,
                 name: str = "synthetic", axes: dict[int, tuple[float, float, float]] | None = None) -> Path:
    """A design in metres whose parts are the given meshes, already placed (pose identity)."""
    folder.mkdir(parents=True, exist_ok=True)
    entries = []
    for pid, mesh in parts.items():
        mesh.export(folder / f"{pid}.stl")
        entries.append({"id": pid, "mesh": f"{pid}.stl"})
    data: dict[str, Any] = {"kind": "design", "name": name, "units": "m", "parts": entries}
    if joints:
        data["joints"] = [{"id": f"j{i}", "parts": list(p), **({"axis": list(axes[i])} if axes and i in axes else {})}
                          for i, p in enumerate(joints)]
    path = folder / "design.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def chain_design(folder: Path, n: int) -> Path:
    """n cubes of 0.1 m in a row along x, touching, joined in a chain."""
    ids = [chr(65 + i) for i in range(n)]
    parts = {p: box((0.1, 0.1, 0.1), (0.1 * i, 0.0, 0.0)) for i, p in enumerate(ids)}
    return write_design(folder, parts, [(ids[i], ids[i + 1]) for i in range(n - 1)], name=f"chain{n}")


def closed_box_design(folder: Path) -> Path:
    """A pin on the floor of an open box (walls 10 mm) that a lid closes: the pin is trapped
    once the lid is on."""
    outer = mf.Manifold.cube((0.1, 0.1, 0.05), True)
    cavity = mf.Manifold.cube((0.08, 0.08, 0.05), True).translate((0.0, 0.0, 0.01))
    tray = from_manifold(outer - cavity)
    parts = {"bottom": tray, "pin": box((0.02, 0.02, 0.02), (0.0, 0.0, -0.005)),
             "lid": box((0.1, 0.1, 0.01), (0.0, 0.0, 0.03))}
    return write_design(folder, parts, [("pin", "bottom"), ("bottom", "lid")], name="closed box")


def shaft_design(folder: Path) -> Path:
    """A ring on a shaft between two collars: trapped once both collars are on."""
    def annulus(r0: float, r1: float, h: float, z: float) -> trimesh.Trimesh:
        solid = mf.Manifold.cylinder(h, r1, r1, 48) - mf.Manifold.cylinder(h + 0.002, r0, r0, 48).translate((0, 0, -0.001))
        return from_manifold(solid.translate((0.0, 0.0, z - h / 2)))

    shaft = from_manifold(mf.Manifold.cylinder(0.2, 0.01, 0.01, 48).translate((0.0, 0.0, -0.1)))
    parts = {"shaft": shaft, "collar1": annulus(0.01, 0.02, 0.02, -0.05), "ring": annulus(0.0102, 0.03, 0.02, 0.0),
             "collar2": annulus(0.01, 0.02, 0.02, 0.05)}
    return write_design(folder, parts, [("shaft", "collar1"), ("shaft", "ring"), ("shaft", "collar2")], name="shaft")


def need_testdata(sub: str) -> Path:
    path = TESTDATA / sub
    if not path.is_dir():
        pytest.skip(f"third-party test data not found at {path} (../shared/testdata beside the repo)")
    return path


def beam_design(folder: Path) -> Path:
    """The ASAP beam frame (5 OBJ parts, cm, no joints) as a design."""
    root = need_testdata("asap/beam_assembly/original")
    cfg = json.loads((root / "config.json").read_text())
    parts = []
    for pid, v in cfg.items():
        x, y, z, rx, ry, rz = v["final_state"]
        pose = Pose.from_xyz_rpy(x * 0.01, y * 0.01, z * 0.01, rx, ry, rz)
        parts.append({"id": f"P{pid}", "mesh": str(root / f"{pid}.obj"), "pose": pose.model_dump(mode="json")})
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "beam.json"
    path.write_text(json.dumps({"kind": "design", "name": "asap beam", "units": "cm", "parts": parts}))
    return path


def pegs_design(folder: Path, shape: str = "round") -> Path:
    """An IndustReal 8 mm peg fully inserted in its tray (metres, identity poses, no joints)."""
    root = need_testdata("industreal/pegs")
    parts = [{"id": "peg", "mesh": str(root / f"industreal_{shape}_peg_8mm.obj")},
             {"id": "tray", "mesh": str(root / f"industreal_tray_insert_{shape}_peg_8mm.obj")}]
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"pegs_{shape}.json"
    path.write_text(json.dumps({"kind": "design", "name": f"{shape} peg", "units": "m", "parts": parts}))
    return path
