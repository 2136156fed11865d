"""Closed fingers into a mate of the held part at its assembled pose (planning/finger_clearance.py,
the plan-time test the reachability check runs), on the paper's cell and design v2.

The connector cube B (40 mm) goes onto the profile A along -z (joint j_ab). Grasped across
its 40 mm with the TCP low on it, the 2F-85's pads, closed to 40 mm, reach past the TCP and
into A once B is at its assembled pose. Ground truth is computed here, independently of the
checks: the URDF's finger links posed at the target flange (the TCP target times the tool's
TCP inverted) intersected with A's mesh by manifold3d.
"""

from __future__ import annotations

import math

import manifold3d as mf
import numpy as np
import pytest
import trimesh

from abilities.sim.backend import SimBackend
from abilities.sim.fingers import PADS, finger_meshes
from fcm.mesh import part_mesh
from fcm.pose import Pose
from planning.finger_clearance import FingerClearance

WIDTH = 0.040
"""B's width across the fingers [m]."""


def _thickness(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """Thickness [m] of the solid two meshes share (the smallest side of its box), -1 if none."""
    def solid(m: trimesh.Trimesh) -> mf.Manifold:
        return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                   tri_verts=np.asarray(m.faces, dtype=np.uint32)))
    common = solid(a) ^ solid(b)
    if common.is_empty():
        return -1.0
    lo, hi = np.asarray(common.bounding_box()).reshape(2, 3)
    return float(np.min(hi - lo))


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
    return max(_thickness(m.apply_transform(flange), a) for k, m in finger_meshes(WIDTH, tcp).items() if k in PADS)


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
