"""Grasp recipes from geometry (planning.grasps) on the imported bracket: parallel faces
within the stroke, nearest the centre of mass, approach along the mating axis; marked
generated; a narrow gripper leaves the wide parts without a recipe and says why."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fcm.loaders import load_design, load_recipes
from fcm.tooling import ToolingDatabase
from planning import api
from planning.grasps import generate_recipes

pytest.importorskip("OCP", reason="the `cad` extra (cadquery-ocp-novtk) is not installed")

EX = Path(__file__).resolve().parents[2] / "examples" / "cad_bracket"


def _tooling(tmp: Path, stroke: float) -> Path:
    t = json.loads((EX / "tooling.json").read_text())
    for g in t["grippers"]:
        g["grasps"], g["stroke"] = {}, stroke
    path = tmp / f"tooling_{stroke}.json"
    path.write_text(json.dumps(t))
    return path


def test_recipes_from_geometry(tmp_path: Path) -> None:
    rep = api.import_cad(EX / "bracket.step", tmp_path / "design.json", tooling=_tooling(tmp_path, 0.085))
    assert rep.grasps is not None and rep.grasps.skipped == {}
    design = load_design(tmp_path / "design.json")
    assert design.recipes == "recipes.json"
    book = load_recipes(tmp_path / "recipes.json", design)
    by_model = {r.part_model: r for r in book.recipes}
    assert sorted(by_model) == ["dowel_pin_8x30", "plate_base_160x80x10", "standoff_20x40x15"]
    closing = {}
    for model, r in by_model.items():
        assert r.generated and r.gripper_model == "robotiq_2f85" and r.jig_grasp == r.assembly_grasp
        rot = r.jig_grasp.rotation()
        assert np.allclose(rot[:, 2], (0, 0, -1), atol=1e-9), model  # approach along the mating axis (down)
        closing[model] = rot[:, 1]
    heights = {model: r.jig_grasp.position[2] for model, r in by_model.items()}
    assert np.linalg.norm(by_model["plate_base_160x80x10"].jig_grasp.position) < 1e-3  # at the centre of mass
    assert abs(closing["plate_base_160x80x10"][1]) == pytest.approx(1.0)  # across the 80 mm, not the 160 mm
    assert abs(closing["dowel_pin_8x30"][2]) < 1e-9  # across the pin's diameter
    # the closed fingers reach 13.2 mm (8 mm) and 11.3 mm (40 mm) past the TCP: at the centre of mass
    # they would go into the base, so the pin and the standoff are grasped higher, clear of it
    for model, r in by_model.items():
        part = next(p for p in design.parts if p.model_name == model)
        assert _closed_fingers_in(design, tmp_path / "design.json", part, r.jig_grasp) == [], model
    pin = next(p for p in design.parts if p.model_name == "dowel_pin_8x30")
    com = by_model["dowel_pin_8x30"].jig_grasp.model_copy(update={"position": (0.0, 0.0, 0.007)})  # the pin's centre of mass (z -8..22)
    assert _closed_fingers_in(design, tmp_path / "design.json", pin, com) == ["base"]
    assert heights["dowel_pin_8x30"] > 0.0132 and heights["standoff_20x40x15"] > 0.0  # above the centre of mass


def _closed_fingers_in(design: Any, design_file: Path, part: Any, grasp: Any) -> list[str]:
    """Parts a 2F-85's fingers (TCP 150 mm from the flange), closed to the part's width along
    the TCP y at `grasp`, share more than 0.1 mm of solid with at the assembled pose (manifold3d)."""
    import manifold3d as mf

    from abilities.sim.fingers import finger_meshes
    from fcm.mesh import part_mesh

    def solid(m: Any) -> Any:
        return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                   tri_verts=np.asarray(m.faces, dtype=np.uint32)))
    local = part_mesh(design, design_file, part)
    axis = grasp.rotation()[:, 1]
    along = np.asarray(local.vertices) @ axis
    near = np.abs((np.asarray(local.vertices) - np.asarray(grasp.position)) @ grasp.rotation()[:, 2]) < 1e-3
    width = float(np.ptp(along[near])) if near.any() else float(np.ptp(along))
    tcp = np.eye(4)
    tcp[2, 3] = 0.15
    flange = (part.pose * grasp).matrix() @ np.linalg.inv(tcp)
    out = []
    for other in design.parts:
        if other.id == part.id:
            continue
        placed = part_mesh(design, design_file, other, placed=True)
        for m in finger_meshes(width, tcp).values():
            common = solid(m.copy().apply_transform(flange)) ^ solid(placed)
            if not common.is_empty() and float(np.min(np.ptp(np.asarray(common.bounding_box()).reshape(2, 3), axis=0))) > 1e-4:
                out.append(other.id)
                break
    return out


def test_narrow_gripper_says_why(tmp_path: Path) -> None:
    api.import_cad(EX / "bracket.step", tmp_path / "design.json")
    design = load_design(tmp_path / "design.json")
    db = ToolingDatabase.model_validate_json(_tooling(tmp_path, 0.012).read_text())
    rep = generate_recipes(design, tmp_path / "design.json", db)
    assert [r.part_model for r in rep.recipes] == ["dowel_pin_8x30"]
    # the 10 mm plate thickness fits, but the line through the centre of mass runs up the open pin bore
    assert rep.skipped["plate_base_160x80x10"] == "robotiq_2f85: no pair of parallel faces within the 12 mm stroke"
    assert rep.skipped["standoff_20x40x15"] == "robotiq_2f85: no pair of parallel faces within the 12 mm stroke"
