"""The plan-time closed-finger test in the reachability walk (planning/reachability.py,
planning/finger_clearance.py) on examples/bracket: with the bracket's former grasp (its foot
6 mm up, fingers across its 60 mm) the closed pads go into the plate at `op7 place B`, and
`aaplan plan` says so with the operation, the finger, the part and the depth; ground truth
from manifold3d on the URDF's finger links posed at the flange of the failing state."""

from __future__ import annotations

import json
from pathlib import Path

import manifold3d as mf
import numpy as np
import pytest
import trimesh

from abilities.sim.fingers import PADS, finger_meshes
from fcm.loaders import load_cell, load_design
from fcm.mesh import part_mesh
from planning.cli import main
from planning.finger_clearance import FingersCollide

ROOT = Path(__file__).resolve().parents[2]
BRACKET = ROOT / "examples" / "bracket"


def _thickness(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    def solid(m: trimesh.Trimesh) -> mf.Manifold:
        return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                   tri_verts=np.asarray(m.faces, dtype=np.uint32)))
    common = solid(a) ^ solid(b)
    if common.is_empty():
        return -1.0
    lo, hi = np.asarray(common.bounding_box()).reshape(2, 3)
    return float(np.min(hi - lo))


def test_the_brackets_former_grasp_fails_at_plan_time_naming_finger_part_and_depth(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    t = json.loads((BRACKET / "tooling.json").read_text())
    t["grippers"][0]["grasps"]["bracket_l_50x60x50"][0]["position"] = [0, 0, 0.006]
    tooling = tmp_path / "tooling.json"
    tooling.write_text(json.dumps(t))
    out = tmp_path / "bop.json"
    code = main(["plan", str(BRACKET / "design.json"), "--cell", str(BRACKET / "cell.json"), "--tooling", str(tooling),
                 "-o", str(out), "--json"])
    res = json.loads(capsys.readouterr().out)
    assert code == 1 and not out.exists()
    abdc = next(s for s in res["sequences"] if s["notation"] == "ABDC")
    assert abdc["cell_match"] is True and abdc["reachable"] is False
    reason = abdc["reason"]
    assert reason.startswith("op7 place B: closed fingers at the assembled pose of B: ur_right: the fingers of tool "
                             "'gripper' closed on part 'B' (60.0 mm) at its assembled pose: finger '")
    assert "' penetrates part 'A' by " in reason


def test_the_failure_carries_the_finger_and_the_depth_manifold3d_finds() -> None:
    from planning.bop import build_bop
    from planning.cell_matching import match_cell
    from planning.commands.plan import load_sequences
    from planning.reachability import ReachabilityError, check_reachability
    from planning.tool_matching import match_tools
    from planning.tooling_db import open_tooling
    from planning.workspace import schedule_workspace

    design, cell, db = load_design(BRACKET / "design.json"), load_cell(BRACKET / "cell.json"), open_tooling(BRACKET / "tooling.json")
    db.grippers[0].grasps["bracket_l_50x60x50"][0] = db.grippers[0].grasps["bracket_l_50x60x50"][0].model_copy(
        update={"position": (0.0, 0.0, 0.006)})
    seq = next(s for s in load_sequences(design, None) if s.notation == "ABDC")
    bop = schedule_workspace(build_bop(match_cell(match_tools(design, seq, db, None), cell, db), design, db), cell)
    with pytest.raises(ReachabilityError) as err:
        check_reachability(bop, cell, design)
    e = err.value
    assert e.operation == "op7 place B" and isinstance(e.failure, FingersCollide)
    f = e.failure
    assert f.clash.part == "A" and f.clash.finger in PADS and f.clash.width == pytest.approx(0.060, abs=1e-6)
    assert e.pairs == (("gripper", "A"),)
    # ground truth: the pads at the flange where the walk stood, closed to 60 mm, against A where it stands
    from abilities.motion_planner import MotionPlanner

    assert e.snapshot is not None
    flange = MotionPlanner(cell).kin["ur_right"].flange(np.asarray(e.snapshot.joints["ur_right"]))
    tcp = cell.tool("gripper").tcp.matrix()
    a = part_mesh(design, design.source, design.part("A")).copy().apply_transform(e.snapshot.parts["A"].matrix())
    want = max(_thickness(m.apply_transform(flange), a) for k, m in finger_meshes(0.060, tcp).items() if k in PADS)
    assert want > 0.001  # 1.6 mm: the pads' tips below the plate's top
    assert f.clash.depth == pytest.approx(want, abs=2e-4)
