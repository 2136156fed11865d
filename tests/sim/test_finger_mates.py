"""Closed fingers into a mate of the held part on its final approach: the twin's tool check
(abilities/sim/tool_check.py) and the plan-time test the reachability check runs
(planning/finger_clearance.py), on the paper's cell.

Twin: a generated design, a 16 x 16 x 50 mm peg P set on a 200 x 80 x 40 mm block A along
-z (a rigid joint), P grasped across its 16 mm with the TCP low on it: the 2F-85's pads,
closed to 16 mm, reach past the TCP and into A at the end of the final approach. Plan time:
the paper's design v2, the cube B grasped low onto the profile A (fingers along A's length).
Ground truth is computed here, independently of the checks: the URDF's finger links posed at
the target flange (the TCP target times the tool's TCP inverted) intersected with A's mesh
by manifold3d.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh
from sim_fixtures import CELL, TOOLING, Caller, common_thickness

from abilities.sim.backend import SimBackend, from_files
from abilities.sim.errors import ToolCollision
from abilities.sim.fingers import PADS, finger_meshes
from fcm.mesh import part_mesh
from fcm.pose import Pose
from planning.finger_clearance import FingerClearance

WIDTH = 0.040
"""B's width across the fingers [m]."""




def _reach(tcp: np.ndarray) -> float:
    """How far [m] the pads closed to `WIDTH` reach past the TCP along its z (from the URDF meshes)."""
    pads = finger_meshes(WIDTH, tcp)
    inv = np.linalg.inv(tcp)
    return max(float(np.max((np.asarray(pads[k].vertices) @ inv[:3, :3].T + inv[:3, 3])[:, 2])) for k in PADS)


def _grasp(backend: SimBackend, tip_below_face: float) -> Pose:
    """A grasp of B (TCP in B's frame, +z down, fingers along x: along A's length, so the
    pads come down onto A's top rather than beside it) whose closed pads end
    `tip_below_face` [m] below B's bottom face (B's origin is its centre, 20 mm above it)."""
    tcp = backend.services.ctx.cell.tool("gripper").tcp.matrix()
    height = -0.020 + _reach(tcp) - tip_below_face  # TCP height over B's centre
    return Pose.from_xyz_rpy(0, 0, height, math.pi, 0, -math.pi / 2)


def _truth(backend: SimBackend, target: Pose) -> float:
    """manifold3d: the thickest common solid of a closed pad at the target with A's mesh [m]."""
    s = backend.services
    tcp = s.ctx.cell.tool("gripper").tcp.matrix()
    flange = target.matrix() @ np.linalg.inv(tcp)
    d = s.ctx.design
    a = part_mesh(d, d.source, d.part("A")).copy().apply_transform(s.ctx.part_assembly_pose("A").matrix())
    return max(common_thickness(m.apply_transform(flange), a) for k, m in finger_meshes(WIDTH, tcp).items() if k in PADS)


def test_the_same_grasp_fails_at_plan_time_with_the_same_depth(backend: SimBackend) -> None:
    """`planning.finger_clearance`, the reachability check's test: the closed fingers at B's
    assembled pose with A present, the low grasp rejected with the twin's depth, the high one clear."""
    s = backend.services
    d = s.ctx.design
    check = FingerClearance(d, d.source)
    tool = s.ctx.cell.tool("gripper")
    a = s.ctx.part_assembly_pose("A").matrix()
    for below, hit in ((0.006, True), (-0.003, False), (check.tolerance / 3, False)):
        target = s.ctx.part_assembly_pose("B") * _grasp(backend, below)
        flange = target.matrix() @ np.linalg.inv(tool.tcp.matrix())
        width = check.width("B", s.ctx.part_assembly_pose("B").matrix(), target.matrix())
        assert width == pytest.approx(WIDTH, abs=1e-6)
        found = check.clashes(width, tool.tcp.matrix(), flange, {"A": a})
        assert bool(found) == hit, below
        if hit:
            assert found[0].finger in PADS and found[0].part == "A"
            assert found[0].depth == pytest.approx(_truth(backend, target), abs=2e-4)


PEG = 0.016
"""The peg's width across the fingers [m]."""


def _peg_design(tmp: Path) -> Path:
    """A (the paper's base profile's model, so the paper's assembly jig holds it) as a
    200 x 80 x 40 mm block, and the peg P (16 x 16 x 50 mm) standing on it at x -80 mm."""
    (tmp / "meshes").mkdir()
    trimesh.creation.box(extents=(200, 80, 40)).export(tmp / "meshes" / "block.stl")
    trimesh.creation.box(extents=(16, 16, 50)).export(tmp / "meshes" / "peg.stl")
    design = {"kind": "design", "name": "peg_on_block", "units": "mm",
              "parts": [{"id": "A", "model": "profile_40x40_l200", "mesh": "meshes/block.stl",
                         "pose": {"position": [0, 0, 0.02], "quaternion": [1, 0, 0, 0]}},
                        {"id": "P", "model": "connector_cube_40", "mesh": "meshes/peg.stl",
                         "pose": {"position": [-0.08, 0, 0.065], "quaternion": [1, 0, 0, 0]}}],
              "joints": [{"id": "j_ap", "type": "rigid", "parts": ["A", "P"], "axis": [0, 0, -1],
                          "origin": [-0.08, 0, 0.04]}]}
    path = tmp / "design.json"
    path.write_text(json.dumps(design))
    return path


def _peg_grasp(backend: SimBackend, tip_below_face: float) -> Pose:
    """A grasp of P (TCP in P's frame, +z down, fingers along y) whose pads, closed to the
    peg's 16 mm, end `tip_below_face` [m] below P's bottom face (25 mm below its origin)."""
    tcp = backend.services.ctx.cell.tool("gripper").tcp.matrix()
    pads = finger_meshes(PEG, tcp)
    inv = np.linalg.inv(tcp)
    reach = max(float(np.max((np.asarray(pads[k].vertices) @ inv[:3, :3].T + inv[:3, 3])[:, 2])) for k in PADS)
    return Pose.from_xyz_rpy(0, 0, -0.025 + reach - tip_below_face, math.pi, 0, 0)


def _peg_approach(tmp: Path, tip_below_face: float) -> tuple[SimBackend, Pose, list[list[float]]]:
    """A at its assembled pose; P waiting 60 mm above its own (as if just carried there),
    grasped there; the final approach planned. Returns the backend, the TCP target, the approach."""
    backend = from_files(CELL, _peg_design(tmp), tooling=TOOLING)
    call = Caller(backend)
    planner = backend.services.planner  # a loaded machine: planning time is CPU time, not geometry
    planner.options = replace(planner.options, timeout=10.0, wall_timeout=60.0)
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="P", jig="jig_b")
    ctx, twin = backend.services.ctx, backend.services.twin
    twin.parts["A"].pose = ctx.part_assembly_pose("A")
    twin.parts["P"].pose = Pose.translation(0, 0, 0.06) * ctx.part_assembly_pose("P")
    grasp = _peg_grasp(backend, tip_below_face)
    above = twin.parts["P"].pose * grasp
    for t, kind in ((Pose.translation(0, 0, 0.06) * above, "plan_trajectory"), (above, "plan_linear")):
        call("execute_trajectory", robot="ur_right",
             trajectory=call(kind, state=call("get_cell_state"), robot="ur_right", target=t))
    call("gripper_close", gripper="gripper", part="P")
    target = ctx.part_assembly_pose("P") * grasp
    backend.services.options = replace(backend.services.options, check_insertion=False)  # a rigid joint, no fit
    return backend, target, call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=target)


def _peg_truth(backend: SimBackend, target: Pose) -> float:
    """manifold3d: the thickest common solid of a closed pad at the target with A's mesh [m] (-1: none)."""
    s = backend.services
    tcp = s.ctx.cell.tool("gripper").tcp.matrix()
    flange = target.matrix() @ np.linalg.inv(tcp)
    d = s.ctx.design
    a = part_mesh(d, d.source, d.part("A")).copy().apply_transform(s.ctx.part_assembly_pose("A").matrix())
    return max(common_thickness(m.apply_transform(flange), a) for k, m in finger_meshes(PEG, tcp).items() if k in PADS)


def test_a_peg_grasped_near_its_inserted_end_fails_naming_finger_mate_and_depth(tmp_path: Path) -> None:
    backend, target, approach = _peg_approach(tmp_path, 0.005)
    want = _peg_truth(backend, target)
    assert want > 0.004  # the pads 5 mm into A (the common box's smallest side)
    with pytest.raises(ToolCollision) as e:
        Caller(backend)("execute_trajectory", robot="ur_right", trajectory=approach)
    err = e.value
    assert err.link in PADS and err.other == "A" and err.robot == "ur_right"
    assert err.depth == pytest.approx(want, abs=2e-4)
    assert f"penetrates part 'A' by {want * 1000:.1f} mm" in str(err)
    # the same grasp at plan time (the reachability walk's test at the end of the insertion)
    s = backend.services
    d, tcp = s.ctx.design, s.ctx.cell.tool("gripper").tcp.matrix()
    check = FingerClearance(d, d.source)
    width = check.width("P", s.ctx.part_assembly_pose("P").matrix(), target.matrix())
    assert width == pytest.approx(PEG, abs=1e-6)
    found = check.clashes(width, tcp, target.matrix() @ np.linalg.inv(tcp), {"A": s.ctx.part_assembly_pose("A").matrix()})
    assert found and found[0].finger in PADS and found[0].part == "A"
    assert found[0].depth == pytest.approx(want, abs=2e-4)


def test_a_peg_grasped_clear_of_its_mate_passes(tmp_path: Path) -> None:
    backend, target, approach = _peg_approach(tmp_path, -0.003)
    assert _peg_truth(backend, target) < 0  # the pads end 3 mm above A
    Caller(backend)("execute_trajectory", robot="ur_right", trajectory=approach)
    assert np.allclose(backend.part_poses()["P"].position, backend.services.ctx.part_assembly_pose("P").position, atol=1e-6)


def test_fingers_touching_the_mate_within_the_tolerance_pass(tmp_path: Path) -> None:
    tolerance = 1e-3 * float(np.linalg.norm([16, 16, 50])) / 1000  # the design's: 0.1 % of the smallest diagonal
    backend, target, approach = _peg_approach(tmp_path, tolerance / 3)
    assert backend.services.part_geometry().tolerance == pytest.approx(tolerance, rel=1e-3)
    assert _peg_truth(backend, target) > 0  # they do touch A, a third of the tolerance deep
    Caller(backend)("execute_trajectory", robot="ur_right", trajectory=approach)
