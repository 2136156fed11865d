"""Grasp recipes from geometry (planning.grasps) on the imported bracket: parallel faces
within the stroke, nearest the centre of mass, approach along the mating axis; marked
generated; a narrow gripper leaves the wide parts without a recipe and says why."""

from __future__ import annotations

import json
from pathlib import Path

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
        assert np.linalg.norm(r.jig_grasp.position) < 1e-3, model  # at the centre of mass
    assert abs(closing["plate_base_160x80x10"][1]) == pytest.approx(1.0)  # across the 80 mm, not the 160 mm
    assert abs(closing["standoff_20x40x15"][0]) == pytest.approx(1.0)  # across the 20 mm
    assert abs(closing["dowel_pin_8x30"][2]) < 1e-9  # across the pin's diameter


def test_narrow_gripper_says_why(tmp_path: Path) -> None:
    api.import_cad(EX / "bracket.step", tmp_path / "design.json")
    design = load_design(tmp_path / "design.json")
    db = ToolingDatabase.model_validate_json(_tooling(tmp_path, 0.012).read_text())
    rep = generate_recipes(design, tmp_path / "design.json", db)
    assert [r.part_model for r in rep.recipes] == ["dowel_pin_8x30"]
    # the 10 mm plate thickness fits, but the line through the centre of mass runs up the open pin bore
    assert rep.skipped["plate_base_160x80x10"] == "robotiq_2f85: no pair of parallel faces within the 12 mm stroke"
    assert rep.skipped["standoff_20x40x15"] == "robotiq_2f85: no pair of parallel faces within the 12 mm stroke"
