"""examples/cad_bracket: from the STEP assembly to a completed twin run through the
command lines (aaplan import, aaplan plan, plc, plvm --backend sim), and the committed CAD
files are what make_cad.py writes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("OCP", reason="the `cad` extra (cadquery-ocp-novtk) is not installed")

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples" / "cad_bracket"


def _tool(name: str) -> str:
    return str(Path(sys.executable).with_name(name))


def _run(argv: list[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, check=False, timeout=300)


def test_committed_step_is_what_make_cad_writes(tmp_path: Path) -> None:
    made = _run([sys.executable, str(EX / "make_cad.py"), str(tmp_path)])
    assert made.returncode == 0, made.stderr
    # OCCT numbers the colour styles differently from run to run: compare what imports
    from planning import api

    made_d = api.import_cad(tmp_path / "bracket.step", tmp_path / "made" / "design.json").design
    kept_d = api.import_cad(EX / "bracket.step", tmp_path / "kept" / "design.json").design
    assert made_d.model_dump() == kept_d.model_dump()
    for mesh in {p.mesh for p in kept_d.parts}:
        assert (tmp_path / "made" / mesh).read_bytes() == (tmp_path / "kept" / mesh).read_bytes()

def test_step_to_completed_twin_run(tmp_path: Path) -> None:
    design = tmp_path / "out" / "design.json"
    # --meshes is relative to the design's folder: the design loads from any working folder
    imp = _run([_tool("aaplan"), "import", str(EX / "bracket.step"), "-o", str(design), "--meshes", "out_meshes/",
                "--press-force", "40", "--json"])
    assert imp.returncode == 0, imp.stderr
    rep = json.loads(imp.stdout)
    assert rep["fastener_models"] == ["M5x20"] and rep["review"] == []
    assert {j["type"] for j in rep["joints"]} == {"fastened", "press_fit"}
    assert (tmp_path / "out" / "out_meshes" / "dowel_pin_8x30.ply").is_file()
    check = subprocess.run([sys.executable, "-m", "fcm", "check", str(design)], cwd=tmp_path / "out" / "out_meshes",
                           capture_output=True, text=True, check=False, timeout=300)
    assert check.returncode == 0, check.stdout + check.stderr
    bop = tmp_path / "bop.json"
    plan = _run([_tool("aaplan"), "plan", str(design), "--cell", str(EX / "cell.json"), "--tooling",
                 str(EX / "tooling.json"), "-o", str(bop), "--json"])
    assert plan.returncode == 0, plan.stderr
    out = json.loads(plan.stdout)
    passing = sorted(s["notation"] for s in out["sequences"] if s["cell_match"])
    # the assembly jig holds the base plate: base first, the risers and the pin in any order
    assert len(passing) == 6 and all(n.startswith("base ") for n in passing)
    # the closed fingers at the pin's and the standoffs' grasps clear the base: all 6 pass reachability
    assert all(s["reachable"] is True for s in out["sequences"] if s["cell_match"])
    assert all("assembly jig" in s["reason"] for s in out["sequences"] if not s["cell_match"])
    program = tmp_path / "assembly.pl"
    plc = _run([_tool("plc"), str(bop), "-o", str(program)])
    assert plc.returncode == 0, plc.stderr
    report = tmp_path / "report.json"
    sim = _run([_tool("plvm"), str(program), "--backend", "sim", "--report", str(report)])
    assert sim.returncode == 0, sim.stderr
    rep = json.loads(report.read_text())
    assert rep["status"] == "completed"
    fastened = sorted(s["name"].split()[-1] for s in rep["steps"] if " fasten " in s["name"])
    assert fastened == ["screw_1", "screw_2"]
    assert [s["name"].split()[1:] for s in rep["steps"] if " press " in s["name"]] == [["press", "pin"]]
    parts = {k: np.array(v["position"]) for k, v in rep["parts"].items()}
    # relative to the base, each part where the CAD model put it [m]
    for pid, want in {"riser_1": (-0.04, 0, 0.0125), "riser_2": (0.04, 0, 0.0125), "pin": (0, 0, 0.005)}.items():
        assert np.allclose(parts[pid] - parts["base"], want, atol=1e-6), pid


def test_generated_grasps_complete_in_the_twin(tmp_path: Path) -> None:
    """Without grasps in the tooling db: aaplan import --tooling writes generated recipes,
    and the twin completes with them."""
    t = json.loads((EX / "tooling.json").read_text())
    for g in t["grippers"]:
        g["grasps"] = {}
    tooling = tmp_path / "tooling.json"
    tooling.write_text(json.dumps(t))
    design = tmp_path / "design.json"
    imp = _run([_tool("aaplan"), "import", str(EX / "bracket.step"), "-o", str(design), "--tooling", str(tooling),
                "--press-force", "40", "--json"])
    assert imp.returncode == 0, imp.stderr
    assert len(json.loads(imp.stdout)["generated_recipes"]) == 3
    bop, program, report = tmp_path / "bop.json", tmp_path / "assembly.pl", tmp_path / "report.json"
    plan = _run([_tool("aaplan"), "plan", str(design), "--cell", str(EX / "cell.json"), "--tooling", str(tooling), "-o", str(bop)])
    assert plan.returncode == 0, plan.stderr
    assert _run([_tool("plc"), str(bop), "-o", str(program)]).returncode == 0
    sim = _run([_tool("plvm"), str(program), "--backend", "sim", "--report", str(report)])
    assert sim.returncode == 0, sim.stderr
    assert json.loads(report.read_text())["status"] == "completed"
