"""A corpus of physically wrong designs, recipes, tooling and cells (planning/physical.py and
the loaders' checks): each is `aaplan plan` exit 2 with one line naming the file, the place and
what to do, and nothing written. Each case edits a copy of an example."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh

from planning.cli import main

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = {"bracket": ROOT / "examples" / "bracket", "paper": ROOT / "examples" / "paper_profiles"}
FILES = {"bracket": ("design.json", "cell.json", "tooling.json", None), "paper": ("design_v1.json", "cell.json", "tooling.json", "recipes.json")}
Json = dict[str, Any]
Edit = Callable[[Json, Path], None]


def _d(edit: Callable[[Json], None]) -> Edit:
    return lambda data, _folder: edit(data)


def _set(path: str, value: Any) -> Edit:
    def edit(data: Json, _folder: Path) -> None:
        *head, last = path.split(".")
        node: Any = data
        for k in head:
            node = node[int(k)] if k.isdigit() else node[k]
        node[int(last) if last.isdigit() else last] = value
    return edit


def _scaled_mesh(part: int, factor: float) -> Edit:
    """The part's mesh file rewritten `factor` times bigger (a mesh in another unit)."""
    def edit(data: Json, folder: Path) -> None:
        path = folder / data["parts"][part]["mesh"]
        mesh = trimesh.load(path, force="mesh")
        mesh.apply_scale(factor)
        mesh.export(path)
    return edit


def _shift_all(dz: float) -> Edit:
    def edit(data: Json, _folder: Path) -> None:
        for item in [*data["parts"], *data["fasteners"]]:
            item["pose"]["position"][2] += dz
        for j in data["joints"]:
            if j.get("origin"):
                j["origin"][2] += dz
    return edit


def _gripper(edit: Callable[[Json], None]) -> Edit:
    return lambda data, _f: edit(data["grippers"][0])


DOWN = [0.0, 1.0, 0.0, 0.0]
CASES: list[tuple[str, str, str, Edit, str, tuple[str, ...]]] = [
    # (id, example, file edited, edit, where, needles)
    ("units-m-for-mm", "bracket", "design", _set("units", "m"), "design.json: parts[0].mesh",
     ("is 120 m across with units 'm'", 'set "units": "mm"')),
    ("units-cm-for-mm", "bracket", "design", _set("units", "cm"), "design.json: parts[1].pose", ("overlap", "'units'")),
    ("mesh-in-cm-declared-mm", "bracket", "design", _scaled_mesh(2, 0.1), "design.json: joints[1]",
     ("parts B and C are", "apart in the assembled pose", "check 'units' ('mm'")),
    ("mesh-in-mm-declared-cm", "bracket", "design", _scaled_mesh(2, 10.0), "design.json: parts[2].pose", ("parts A and C overlap",)),
    ("bracket-floating", "bracket", "design", _set("parts.1.pose.position", [0.0, 0.0, 0.015]), "design.json: joints[0]",
     ("parts A and B are 5 mm apart",)),
    ("bracket-sunk-into-plate", "bracket", "design", _set("parts.1.pose.position", [0.0, 0.0, 0.007]),
     "design.json: parts[1].pose", ("parts A and B overlap", "fix the pose")),
    ("pin-beside-its-bore", "bracket", "design", _set("parts.2.pose.position", [0.0, 0.0, 0.0225]), "design.json: parts[2].pose",
     ("parts B and C overlap",)),
    ("screw-points-up", "bracket", "design", _set("fasteners.0.pose.quaternion", [0.9659258, 0.2588190, 0.0, 0.0]),
     "design.json: fasteners[0].pose", ("fastener s1 does not point into a hole", "points away from them")),
    ("screw-xyzw", "bracket", "design", _set("fasteners.1.pose.quaternion", [1.0, 0.0, 0.0, 0.0]),
     "design.json: fasteners[1].pose", ("points away", "looks written x, y, z, w: write it w, x, y, z ([0.0, 1.0, 0.0, 0.0])")),
    ("screw-on-solid", "bracket", "design", _set("fasteners.0.pose.position", [0.005, -0.02, 0.018]),
     "design.json: fasteners[0].pose", ("material of part B", "no hole there")),
    ("screw-off-the-parts", "bracket", "design", _set("fasteners.0.pose.position", [0.2, 0.0, 0.018]),
     "design.json: fasteners[0].pose", ("meets neither part A nor B",)),
    ("part-quaternion-xyzw", "bracket", "design", _set("parts.1.pose.quaternion", [0.0, 0.0, 0.0, 1.0]),
     "design.json: parts[2].pose", ("parts B and C overlap", "(parts[1].pose; its quaternion [0.0, 0.0, 0.0, 1.0] looks written x, y, z, w")),
    ("payload-20kg-part", "bracket", "design", _set("parts.0.mass", 20.0), "tooling.json: grippers[0].payload",
     ("lifts 5 kg but serves 'plate_120x80x10' of 20 kg", "parts[0].mass", "payload >= 20 kg")),
    ("payload-too-small", "paper", "tooling", _gripper(lambda g: g.update(payload=0.2)), "tooling.json: grippers[0].payload",
     ("lifts 0.2 kg but serves 'profile_40x40_l200' of 0.53 kg",)),
    ("stroke-too-short", "bracket", "tooling", _gripper(lambda g: g.update(stroke=0.03)), "tooling.json: grippers[0].grasps.plate_120x80x10[0]",
     ("opens 30 mm but part A ('plate_120x80x10') is 80 mm wide along the fingers",)),
    ("grasp-along-the-long-side", "bracket", "tooling",
     _gripper(lambda g: g["grasps"]["plate_120x80x10"][0].update(quaternion=[0.0, 0.7071067811865476, 0.7071067811865476, 0.0])),
     "tooling.json: grippers[0].grasps.plate_120x80x10[0]", ("is 120 mm wide along the fingers", "turn the grasp")),
    ("recipe-grasp-too-wide", "paper", "recipes", _set("recipes.0.jig_grasp.quaternion", [0.0, 0.7071067811865476, 0.7071067811865476, 0.0]),
     "recipes.json: recipes[0].jig_grasp", ("is 200 mm wide along the fingers",)),
    ("recipe-gripper-does-not-serve", "paper", "tooling",
     _gripper(lambda g: g.update(serves=[s for s in g["serves"] if s != "connector_cube_40"])),
     "recipes.json: recipes[1].gripper_model", ("does not serve part model 'connector_cube_40'", "add 'connector_cube_40' to its 'serves'")),
    ("recipe-unknown-gripper", "paper", "recipes", _set("recipes.0.gripper_model", "robotiq_3f"), "recipes.json: recipes[0].gripper_model",
     ("unknown gripper model 'robotiq_3f'",)),
    ("cell-unknown-jig", "bracket", "cell", _set("jigs.0.model", "jig_mystery"), "cell.json: jigs[0].model", ("unknown jig model 'jig_mystery'",)),
    ("cell-no-robots", "bracket", "cell", _set("robots", []), "cell.json: robots", ("a cell needs at least one robot",)),
    ("cell-tool-unknown", "paper", "cell", _set("tools.0.model", "drill_9000"), "cell.json: tools[0].model",
     ("unknown screwdriver model 'drill_9000'",)),
    ("joint-unknown-part", "bracket", "design", _set("joints.1.parts", ["B", "Z"]), "design.json", ("joints[1]", "Z")),
    ("mass-negative", "bracket", "design", _set("parts.2.mass", -1.0), "design.json", ("parts[2].mass",)),
]


def _copy(tmp_path: Path, example: str) -> Path:
    folder = tmp_path / example
    shutil.copytree(EXAMPLES[example], folder, ignore=shutil.ignore_patterns("*.md", "*.py", "*.db"))
    return folder


def _argv(folder: Path, example: str, out: Path) -> list[str]:
    design, cell, tooling, _ = FILES[example]
    return ["plan", str(folder / design), "--cell", str(folder / cell), "--tooling", str(folder / tooling), "-o", str(out),
            "--no-reachability", "--json"]


@pytest.mark.parametrize(("case", "example", "file", "edit", "where", "needles"), CASES, ids=[c[0] for c in CASES])
def test_physically_wrong_input_is_one_line_exit_2(case: str, example: str, file: str, edit: Edit, where: str,
                                                    needles: tuple[str, ...], tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    folder = _copy(tmp_path, example)
    names = dict(zip(("design", "cell", "tooling", "recipes"), FILES[example], strict=True))
    target = folder / str(names[file])
    data = json.loads(target.read_text())
    edit(data, folder)
    target.write_text(json.dumps(data))
    out = tmp_path / "out" / "bop.json"
    assert main(_argv(folder, example, out)) == 2, case
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert captured.out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert str(folder / where.split(": ")[0]) in err or where.split(": ")[0] in err, err
    assert where in err.replace(str(folder) + "/", ""), err
    for n in needles:
        assert n in err, f"{n!r} not in {err!r}"
    assert not out.parent.exists()


def test_examples_pass_the_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for example in EXAMPLES:
        assert main(_argv(EXAMPLES[example], example, tmp_path / f"{example}.json")) == 0
        assert json.loads(capsys.readouterr().out)["warnings"] == []


def test_a_part_under_the_table_is_a_warning(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _copy(tmp_path, "bracket")
    data = json.loads((folder / "design.json").read_text())
    _shift_all(-0.02)(data, folder)
    (folder / "design.json").write_text(json.dumps(data))
    assert main(_argv(folder, "bracket", tmp_path / "bop.json")) == 0
    captured = capsys.readouterr()
    warnings = json.loads(captured.out)["warnings"]
    assert len(warnings) == 3 and warnings[0].endswith("parts[0].pose: part A reaches 20 mm below the assembly frame's z = 0 "
                                                        "(under the jig or the table)")
    assert "aaplan: warning: " + warnings[0] in captured.err


def test_a_part_without_recipe_or_grasp_warns_and_the_bop_records_it(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _copy(tmp_path, "bracket")
    data = json.loads((folder / "tooling.json").read_text())
    del data["grippers"][0]["grasps"]["pin_6x24"]
    (folder / "tooling.json").write_text(json.dumps(data))
    out = tmp_path / "bop.json"
    assert main(_argv(folder, "bracket", out)) == 0
    captured = capsys.readouterr()
    chosen = next(s for s in json.loads(captured.out)["sequences"] if s["notation"] == "ABDC")
    assert len(chosen["warnings"]) == 1
    msg = chosen["warnings"][0]
    assert msg.startswith("op13 pick C: no recipe and no tooling-db grasp for part model 'pin_6x24'") and "add a recipe" in msg
    assert f"aaplan: warning: {msg}" in captured.err
    bop = json.loads(out.read_text())
    ops = [o for o in bop["operations"] if o["parameters"].get("grasp_warning")]
    assert [o["kind"] for o in ops] == ["pick", "press"] and all(o["parameters"]["grasp_source"] == "joint axis" for o in ops)
    # TCP on the pin's axis, moved up from its origin (the centre, 4.5 mm above the foot's top) until the
    # closed pads, which reach 13.1 mm past the TCP at 6 mm, clear the foot: at least 8.6 mm up
    pos = ops[0]["parameters"]["grasp"]["position"]
    assert np.allclose(pos[:2], [0.0, 0.0]) and 0.0086 <= float(pos[2]) <= 0.012
