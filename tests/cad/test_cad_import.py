"""`aaplan import` on the bracket assembly written by examples/cad_bracket/make_cad.py as
STEP (mm, B-rep) and GLB (metres, meshes only): parts, shared models, poses, fasteners with
their hole poses, joints; and the bad inputs (exit 2, one line, nothing written)."""

from __future__ import annotations

import importlib.util
import json
import re
import sys
import warnings
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest
import trimesh

from fcm.__main__ import main as fcm_main
from fcm.errors import FCMError
from fcm.loaders import load_design
from fcm.mesh import MeshWarning
from fcm.paths import ALLOW_ENV
from planning.cli import main as aaplan

pytest.importorskip("OCP", reason="the `cad` extra (cadquery-ocp-novtk) is not installed")

ROOT = Path(__file__).resolve().parents[2]
MAKE = ROOT / "examples" / "cad_bracket" / "make_cad.py"

# the assembly as make_cad.py builds it [m]: part -> (position, yaw [deg])
POSES = {"base": ((0, 0, 0.005), 0.0), "riser_1": ((-0.04, 0, 0.0175), 0.0), "riser_2": ((0.04, 0, 0.0175), 180.0),
         "pin": ((0, 0, 0.010), 0.0)}
HOLES = {"screw_1": (-0.04, -0.01, 0.025), "screw_2": (0.04, 0.01, 0.025)}


def make_cad() -> ModuleType:
    spec = importlib.util.spec_from_file_location("make_cad", MAKE)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["make_cad"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("cad")
    mc = make_cad()
    mc.write_step(mc.bracket(), out / "bracket.step")
    mc.write_glb(mc.bracket(), out / "bracket.glb")
    mc.write_step(mc.bracket(), out / "bracket_inch.step", unit="INCH")
    mc.write_step(mc.Node("nothing", mc.gp_Trsf()), out / "empty.step")
    flat = mc.bracket()
    flat.children.append(mc.Node("sheet", mc.placement(0, 0, 40), mc.flat_square(), "sheet_20x20"))
    mc.write_step(flat, out / "flat.step")
    for schema in ("AP203", "AP242DIS"):
        mc.write_step(mc.bracket(), out / f"bracket_{schema}.step", schema=schema)
    multi = mc.bracket()
    multi.children.append(mc.Node("blocks", mc.placement(0, 0, 40), mc.two_blocks(), "block_pair"))
    mc.write_step(multi, out / "multi.step")
    (out / "notes.step").write_text("these are not CAD data\n")
    (out / "notes.txt").write_text("these are not CAD data\n")
    return {p.stem: p for p in out.iterdir()}


def _import(capsys: pytest.CaptureFixture[str], src: Path, out: Path, *extra: str) -> tuple[int, dict[str, Any] | None, str]:
    code = aaplan(["import", str(src), "-o", str(out), "--json", *extra])
    captured = capsys.readouterr()
    return code, (json.loads(captured.out) if code == 0 else None), captured.err


def _yaw_quat(deg: float) -> np.ndarray:
    h = np.radians(deg) / 2
    return np.array([np.cos(h), 0, 0, np.sin(h)])


def _check_design(design_file: Path, units: str) -> None:
    d = load_design(design_file)
    assert d.units == units
    assert sorted(p.id for p in d.parts) == sorted(POSES)
    for p in d.parts:
        pos, yaw = POSES[p.id]
        assert np.allclose(p.pose.position, pos, atol=1e-6), p.id
        assert abs(abs(float(np.dot(p.pose.quaternion, _yaw_quat(yaw)))) - 1) < 1e-9, p.id
    models = {p.id: p.model for p in d.parts}
    assert models["riser_1"] == models["riser_2"] == "standoff_20x40x15"
    assert d.part("riser_1").mesh == d.part("riser_2").mesh
    assert len({p.mesh for p in d.parts}) == 3
    for mesh in {p.mesh for p in d.parts}:
        assert (design_file.parent / mesh).is_file()
    base = trimesh.load(design_file.parent / d.part("base").mesh, force="mesh")
    assert np.allclose(base.extents * d.unit_scale, (0.160, 0.080, 0.010), atol=1e-6)
    assert sorted(f.id for f in d.fasteners) == sorted(HOLES)
    for f in d.fasteners:
        assert f.model == "M5x20"
        assert np.allclose(f.pose.position, HOLES[f.id], atol=1e-6), f.id
        assert np.allclose(f.approach, (0, 0, -1), atol=1e-9), f.id
        joint = d.joint(f.joint)
        assert joint.type == "fastened" and joint.parts[0] == "base"
        assert joint.parts[1] == ("riser_1" if f.id == "screw_1" else "riser_2")
        assert np.allclose(joint.axis, (0, 0, -1))
    assert sorted(tuple(sorted(j.parts)) for j in d.joints) == [("base", "pin"), ("base", "riser_1"), ("base", "riser_2")]


def test_step_assembly(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "d" / "design.json"
    code, rep, err = _import(capsys, files["bracket"], out)
    assert code == 0, err
    assert rep is not None and rep["file_unit"] == "mm" and rep["parts"] == 4 and rep["fasteners"] == 2
    _check_design(out, "mm")
    pin = next(j for j in load_design(out).joints if "pin" in j.parts)
    # the press-fit pin: a boss in a bore of the same radius; it goes in along -z, from the top face
    assert pin.parts == ("base", "pin") and pin.type == "press_fit"
    assert pin.axis is not None and np.allclose(pin.axis, (0, 0, -1))
    assert pin.origin is not None and np.allclose(pin.origin, (0, 0, 0.010), atol=1e-6)
    # modelled line to line (8 mm in an 8 mm bore, 8 mm deep): the force of an H7/p6 fit's
    # largest interference at 8 mm (ISO 286: p6 is +15..+24 um over 6-10 mm), steel, mu 0.2,
    # a solid hub: F = mu pi E delta L / 2
    assert pin.force == pytest.approx(0.2 * np.pi * 210e9 * 24e-6 * 0.008 / 2, abs=0.1)
    assert len(rep["review"]) == 1 and rep["review"][0].startswith("press fit pin in base: 1.267e+04 N estimated for 24 um")
    assert "--press-force" in rep["review"][0]


def test_press_force_option(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "design.json"
    code, rep, err = _import(capsys, files["bracket"], out, "--press-force", "40")
    assert code == 0, err
    assert rep is not None and rep["review"] == []
    pin = next(j for j in load_design(out).joints if "pin" in j.parts)
    assert pin.type == "press_fit" and pin.force == 40.0
    for bad in ("0", "-5", "2e6"):
        code, _, err = _import(capsys, files["bracket"], tmp_path / "x" / "design.json", "--press-force", bad)
        assert code == 2 and err.count("\n") == 1 and "--press-force: expected a press force > 0" in err, err
        assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("schema", ["AP203", "AP242DIS"])
def test_other_step_schemas(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str], schema: str) -> None:
    header = files[f"bracket_{schema}"].read_text().split("ENDSEC;")[0]
    assert ("CONFIG_CONTROL_DESIGN" if schema == "AP203" else "'AP242_MANAGED_MODEL_BASED_3D_ENGINEERING") in header
    code, _, err = _import(capsys, files[f"bracket_{schema}"], tmp_path / "design.json")
    assert code == 0, err
    _check_design(tmp_path / "design.json", "mm")


def test_multi_body_product_is_split(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, rep, err = _import(capsys, files["multi"], tmp_path / "design.json")
    assert code == 0, err
    assert rep is not None and [r for r in rep["review"] if not r.startswith("press fit pin")] == [
        "product 'block_pair' holds 2 solids: imported as 2 parts 'block_pair.1'..."]
    d = load_design(tmp_path / "design.json")
    blocks = sorted((p for p in d.parts if p.id.startswith("blocks")), key=lambda p: p.id)
    assert [(p.id, p.model) for p in blocks] == [("blocks.1", "block_pair.1"), ("blocks.2", "block_pair.2")]


def test_meshes_folder_option(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str],
                              monkeypatch: pytest.MonkeyPatch) -> None:
    """A relative --meshes is relative to the design's folder: the design loads from any
    working folder without --allow-outside-paths; a folder outside it is refused (exit 2,
    nothing written) unless --allow-outside-paths is given."""
    out = tmp_path / "designs" / "design.json"
    code, _, err = _import(capsys, files["bracket"], out, "--meshes", "out_meshes/")
    assert code == 0, err
    assert (tmp_path / "designs" / "out_meshes" / "plate_base_160x80x10.ply").is_file()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # neither the design's folder nor its parent
    d = load_design(out)
    assert d.part("base").mesh == "out_meshes/plate_base_160x80x10.ply"
    assert fcm_main(["check", str(out)]) == 0
    capsys.readouterr()
    # an absolute folder inside the design's folder is written relative to it
    code, _, err = _import(capsys, files["bracket"], out, "--meshes", str(tmp_path / "designs" / "m2"))
    assert code == 0, err
    assert load_design(out).part("base").mesh == "m2/plate_base_160x80x10.ply"
    # a sibling folder: refused, one line, nothing written
    fresh = tmp_path / "fresh" / "design.json"
    for meshes in ("../shared_meshes", str(tmp_path / "shared_meshes")):
        code, _, err = _import(capsys, files["bracket"], fresh, "--meshes", meshes)
        assert code == 2 and err.count("\n") == 1, err
        assert "--meshes: the meshes folder '../shared_meshes' is outside the folder of design.json" in err
        assert "--allow-outside-paths" in err
        assert not (tmp_path / "fresh").exists() and not (tmp_path / "shared_meshes").exists()
    # lifted on purpose: written, and said so
    monkeypatch.setenv(ALLOW_ENV, "0")  # restored after the test: aaplan sets it for its process
    code = aaplan(["--allow-outside-paths", "import", str(files["bracket"]), "-o", str(fresh), "--json",
                   "--meshes", "../shared_meshes"])
    rep = json.loads(capsys.readouterr().out)
    assert code == 0 and (tmp_path / "shared_meshes" / "plate_base_160x80x10.ply").is_file()
    assert any("outside the design's folder" in r for r in rep["review"])


def test_step_colours_kept_in_the_meshes(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "design.json"
    assert _import(capsys, files["bracket"], out)[0] == 0
    riser = trimesh.load(out.parent / load_design(out).part("riser_1").mesh, force="mesh")
    assert tuple(riser.visual.face_colors[0][:3]) == (51, 89, 204)  # make_cad's BLUE (0.2, 0.35, 0.8)


def test_glb_scene(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "design.json"
    code, rep, err = _import(capsys, files["bracket"].with_suffix(".glb"), out, "--units", "mm")
    assert code == 0, err
    assert rep is not None and rep["file_unit"] == "m"
    _check_design(out, "mm")


def test_inches_need_units(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "design.json"
    code, _, err = _import(capsys, files["bracket_inch"], out)
    assert code == 2 and err.count("\n") == 1
    assert "bracket_inch.step" in err and "'inch'" in err and "--units mm" in err
    assert not out.exists() and not (tmp_path / "meshes").exists()
    code, _, err = _import(capsys, files["bracket_inch"], out, "--units", "m")
    assert code == 0, err
    _check_design(out, "m")  # OCCT converts inches: the same poses in metres


@pytest.mark.parametrize(("name", "expected"), [
    ("notes", "not a STEP file (expected 'ISO-10303-21;')"),
    ("notes_txt", "not a CAD file: expected a STEP"),
    ("empty", "the assembly is empty (expected at least one solid)"),
    ("flat", "'sheet': solid 'sheet_20x20' has zero volume"),
])
def test_bad_input_is_one_line(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str],
                               name: str, expected: str) -> None:
    src = files["notes"].with_suffix(".txt") if name == "notes_txt" else files[name]
    out = tmp_path / "design.json"
    code, _, err = _import(capsys, src, out)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith(f"error: {src}"), err
    assert expected in err
    assert list(tmp_path.iterdir()) == []


def test_summary_table(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert aaplan(["import", str(files["bracket"]), "-o", str(tmp_path / "design.json"), "--mesh-format", "stl"]) == 0
    text = capsys.readouterr().out
    assert "screw_1 (M5x20)" in text and "base-pin press_fit 12666.9 N" in text
    assert sorted(p.name for p in (tmp_path / "meshes").iterdir()) == [
        "dowel_pin_8x30.stl", "plate_base_160x80x10.stl", "standoff_20x40x15.stl"]


def test_step_as_a_part_mesh_names_the_package(outside_paths: None, files: dict[str, Path], tmp_path: Path) -> None:
    if importlib.util.find_spec("cascadio") is not None:
        pytest.skip("cascadio is installed: trimesh reads STEP meshes")
    design = {"kind": "design", "name": "x", "units": "mm",
              "parts": [{"id": "A", "mesh": str(files["bracket"])}]}
    (tmp_path / "d.json").write_text(json.dumps(design))
    with pytest.raises(FCMError, match=r"parts\[0\]\.mesh: .*needs the optional package 'cascadio' "
                                       r"\(pip install cascadio\) or import the assembly with `aaplan import`"):
        load_design(tmp_path / "d.json")


def test_assembly_glb_as_a_part_mesh_warns(outside_paths: None, files: dict[str, Path], tmp_path: Path) -> None:
    design = {"kind": "design", "name": "x", "units": "m", "parts": [{"id": "A", "mesh": str(files["bracket"].with_suffix(".glb"))}]}
    (tmp_path / "d.json").write_text(json.dumps(design))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_design(tmp_path / "d.json")
    msgs = [str(w.message) for w in caught if issubclass(w.category, MeshWarning)]
    # six solids; the loader welds vertices by position, which joins solids that share
    # vertices where they touch (the screw heads on the risers), so at least two remain
    assert len(msgs) == 1
    found = re.search(r"bracket\.glb' holds (\d+) disconnected bodies, loaded as one part 'A'", msgs[0])
    assert found is not None and 2 <= int(found.group(1)) <= 6, msgs[0]


def test_unwelded_triangle_soup_is_not_an_assembly(tmp_path: Path) -> None:
    """A mesh of many loose triangles (an OBJ exported without shared vertices) is one part:
    no warning; two closed boxes in one file are two bodies."""
    rng = np.random.default_rng(1)
    soup = trimesh.Trimesh(rng.random((300, 3)) * 0.01, np.arange(300).reshape(100, 3), process=False)
    soup.export(tmp_path / "soup.stl")
    boxes = trimesh.util.concatenate([trimesh.creation.box((0.01, 0.01, 0.01)),
                                      trimesh.creation.box((0.01, 0.01, 0.01)).apply_translation((0.05, 0, 0))])
    boxes.export(tmp_path / "boxes.stl")
    for name, want in (("soup", 0), ("boxes", 1)):
        design = {"kind": "design", "name": name, "units": "m", "parts": [{"id": "A", "mesh": f"{name}.stl"}]}
        (tmp_path / f"{name}.json").write_text(json.dumps(design))
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            load_design(tmp_path / f"{name}.json")
        msgs = [str(w.message) for w in caught if issubclass(w.category, MeshWarning)]
        assert len(msgs) == want, (name, msgs)
        if want:
            assert "'boxes.stl' holds 2 disconnected bodies" in msgs[0]


def test_planar_and_clearance_contacts_give_axes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A block on a plate: a planar joint along the block's bottom normal; a shaft with 0.05 mm
    clearance standing in a blind bore: a cylindrical joint along the bore, into it."""
    mc = make_cad()
    plate = mc.cut(mc.box(-30, -20, -5, 60, 40, 10), mc.cyl(15, 0, -1, 3.0, 7))
    root = mc.Node("stack", mc.gp_Trsf(), children=[
        mc.Node("plate", mc.placement(0, 0, 5), plate, "plate"),
        mc.Node("block", mc.placement(-15, 0, 15), mc.box(-5, -5, -5, 10, 10, 10), "block"),
        mc.Node("shaft", mc.placement(15, 0, 14), mc.cyl(0, 0, -10, 2.95, 20), "shaft"),
    ])
    mc.write_step(root, tmp_path / "stack.step")
    code, _, err = _import(capsys, tmp_path / "stack.step", tmp_path / "design.json")
    assert code == 0, err
    joints = {tuple(sorted(j.parts)): j for j in load_design(tmp_path / "design.json").joints}
    assert sorted(joints) == [("block", "plate"), ("plate", "shaft")]
    planar = joints["block", "plate"]
    assert planar.type == "planar" and planar.parts == ("plate", "block")
    assert planar.axis is not None and np.allclose(planar.axis, (0, 0, -1))
    fit = joints["plate", "shaft"]
    assert fit.type == "cylindrical" and fit.parts == ("plate", "shaft")
    assert fit.axis is not None and np.allclose(fit.axis, (0, 0, -1))
    assert fit.origin is not None and np.allclose(fit.origin, (0.015, 0, 0.010), atol=1e-6)


def test_tessellation_tolerance(files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    faces = {}
    for tol in ("0.01", "0.5"):
        out = tmp_path / tol / "design.json"
        assert _import(capsys, files["bracket"], out, "--tolerance", tol)[0] == 0
        pin = trimesh.load(out.parent / load_design(out).part("pin").mesh, force="mesh")
        assert pin.is_watertight
        faces[tol] = len(pin.faces)
        # the chord error of the 4 mm radius stays within the tolerance [mm]
        radial = np.linalg.norm(pin.triangles_center[:, :2], axis=1)
        assert float(4.0 - radial[np.abs(pin.face_normals[:, 2]) < 0.1].min()) <= float(tol) + 1e-9
    assert faces["0.01"] > faces["0.5"]
    code, _, err = _import(capsys, files["bracket"], tmp_path / "x" / "design.json", "--tolerance", "0")
    assert code == 2 and "--tolerance: expected a tessellation tolerance > 0 m, got 0" in err


def test_api_mesh_dir_checked(files: dict[str, Path], tmp_path: Path) -> None:
    from planning import api
    from planning.cad.errors import CadImportError

    for mesh_dir, msg in (("", "expected a folder name, got an empty string"), ("../up", "'../up' is outside the folder")):
        with pytest.raises(CadImportError, match=msg):
            api.import_cad(files["bracket"], tmp_path / "d" / "design.json", mesh_dir=mesh_dir)
    assert list(tmp_path.iterdir()) == []
