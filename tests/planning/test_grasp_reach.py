"""The plan-time reachability walk's grasp contacts (planning/reachability.py) are the twin's
tool-check rule (abilities/sim/grasp_part.py): on the paper's cell, the pick of A with B set
down beside A (B's box 25 mm from A's grasp TCP, inside a 30 mm `grasp_tolerance`) fails on
the straight approach naming the gripper and B; with B in its jig the same pick passes.
Ground truth: the URDF's open finger links at the grasp (analytic IK) intersected with B's
mesh there by manifold3d."""

from __future__ import annotations

import json
from pathlib import Path

import manifold3d as mf
import numpy as np
import pytest
import trimesh

from abilities.sim.fingers import finger_meshes, max_opening
from fcm.bop import BOP
from fcm.loaders import load_cell, load_design
from fcm.mesh import part_mesh
from fcm.pose import Pose
from planning.reachability import ReachabilityError, ReachOptions, check_reachability

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_profiles"
GOLDEN = ROOT / "tests" / "compiler" / "golden" / "paper_abdc.bop.json"


def _pick_a(b_pose: list[float] | None) -> BOP:
    """The golden paper BOP's unloads of A and B and the pick of A; B set at `b_pose` (position)."""
    raw = json.loads(GOLDEN.read_text())
    ops = [o for o in raw["operations"] if o["id"] in ("op1", "op2", "op4")]
    if b_pose is not None:
        ops[1]["parameters"]["part_pose"]["position"] = b_pose
    raw["operations"] = ops
    return BOP.model_validate(raw)


def _solid(m: trimesh.Trimesh) -> mf.Manifold:
    return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                               tri_verts=np.asarray(m.faces, dtype=np.uint32)))


def test_a_neighbour_in_the_open_fingers_at_a_grasp_fails_the_walk_naming_it() -> None:
    from abilities.motion_planner import MotionPlanner

    cell, design = load_cell(PAPER / "cell.json"), load_design(PAPER / "design_v1.json")  # the golden BOP's
    bop = _pick_a([0.25, 0.345, 0.78])  # B's face 5 mm from A's (A 40 mm wide, at y = 0.30)
    pick = bop.operations[2]
    tcp = Pose.model_validate(pick.parameters["tcp_pose"])
    # ground truth: B's box 25 mm from the TCP, the open fingers at the grasp inside B
    b_pose = Pose.model_validate(bop.operations[1].parameters["part_pose"])
    b_mesh = part_mesh(design, design.source, design.part("B"))
    local = b_pose.inverse().apply(np.asarray([tcp.position]))[0]
    lo, hi = b_mesh.bounds
    assert float(np.linalg.norm(np.maximum(0, np.maximum(lo - local, local - hi)))) == pytest.approx(0.025, abs=1e-6)
    planner = MotionPlanner(cell)
    q = planner.ik("ur_right", tcp)[0]
    flange = planner.kin["ur_right"].flange(np.asarray(q))
    b = _solid(b_mesh.copy().apply_transform(b_pose.matrix()))
    fingers = finger_meshes(max_opening(), cell.tool("gripper").tcp.matrix())
    assert any(not (_solid(m.apply_transform(flange)) ^ b).is_empty() for m in fingers.values())
    with pytest.raises(ReachabilityError) as err:
        check_reachability(bop, cell, design, options=ReachOptions(grasp_tolerance=0.030), planner=planner)
    e = err.value
    assert e.operation == "op4 pick A" and e.move == "straight move onto the grasp of A"
    assert ("gripper", "B") in e.pairs or ("B", "gripper") in e.pairs
    assert all("A" not in pair for pair in e.pairs)  # the part grasped there is allowed
    # B in its jig: the same pick passes (the fingers may enter A, the part whose grasp it is)
    assert check_reachability(_pick_a(None), cell, design, options=ReachOptions(grasp_tolerance=0.030),
                              planner=planner) == 3  # above, onto, lift
