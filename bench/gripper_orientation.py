"""Diagnostic (issue #19): which way the Robotiq 2F-85's fingers lie, measured.

Prints, independently of the planner's collision code (pinocchio FK of the airo-models
URDFs, trimesh posing, manifold3d solids):

1. the URDF's pad-to-pad vector at q = 0 (its closing axis) and the planner's and the twin's
   open gripper bounds in the flange frame;
2. each example grasp's part width along the TCP x and y (`FINGER_AXIS` is y), against the
   85 mm stroke;
3. the plate stack's parked ur_right (wrist 3 at 0, the old home, and at the cell's home)
   against ur_left's forearm on the elbow-up solution 30 mm above the hole of s_ac:
   common volume [cm^3] and the box of the common solid [mm].

Run: `PYTHONPATH=$PWD .venv/bin/python -m bench.gripper_orientation` (as a module: bench/planning.py
would shadow the package)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from abilities.motion_planner.collision import bvh_mesh, tool_shapes
from abilities.sim.fingers import finger_meshes, max_opening
from fcm.loaders import load_cell, load_design, load_tooling
from fcm.mesh import part_mesh
from planning.physical import ray_hits
from tests.motion_planner.test_gripper_model import (
    CELL,
    LEFT_AT_S_AC,
    OLD_HOME,
    PADS,
    _flange,
    _solid,
    _true_gripper,
    _ur_meshes,
    _urdf,
)

ROOT = Path(__file__).resolve().parents[1]


def _width(mesh, centre: np.ndarray, axis: np.ndarray) -> float | None:
    hits = ray_hits(mesh, centre - axis, axis)
    return float(hits[-1] - hits[0]) if len(hits) >= 2 else None


def main() -> None:
    cell = load_cell(CELL)
    _m, _d, _meshes, poses = _urdf("robotiq_2f_85")
    pads = [poses[k][:3, 3] for k in poses if k.split("#")[0] in PADS]
    print(f"URDF pad-to-pad at q = 0 [mm]: {np.round((pads[0] - pads[1]) * 1000, 1)}")
    (shape,) = tool_shapes(cell, cell.tool("gripper"))
    planner = bvh_mesh(shape.geometry).copy().apply_transform(shape.local)
    twin = np.vstack([m.vertices for m in finger_meshes(max_opening(), cell.tool("gripper").tcp.matrix()).values()])
    print(f"planner gripper, flange frame [mm]: {np.round(planner.bounds * 1000, 1).tolist()}")
    print(f"twin fingers, flange frame [mm]:    {np.round([twin.min(0) * 1000, twin.max(0) * 1000], 1).tolist()}")
    for ex, dname in (("plate_stack", "design.json"), ("paper_profiles", "design_v2.json")):
        design, tooling = load_design(ROOT / "examples" / ex / dname), load_tooling(ROOT / "examples" / ex / "tooling.json")
        for g in tooling.grippers:
            for model, grasps in g.grasps.items():
                part = next((p for p in design.parts if p.model_name == model), None)
                if part is None:
                    continue
                mesh = part_mesh(design, design.source, part)
                for gr in grasps:
                    w = [_width(mesh, np.asarray(gr.position), gr.rotation() @ np.eye(3)[i]) for i in (0, 1)]
                    print(f"{ex} {model}: width along TCP x {w[0] and w[0] * 1000:.0f} mm, "
                          f"TCP y {w[1] and w[1] * 1000:.0f} mm (stroke {g.stroke and g.stroke * 1000:.0f} mm)")
    forearm = next(m for k, m in _ur_meshes(cell, "ur_left", LEFT_AT_S_AC).items() if k.startswith("forearm_link"))
    for label, right in (("old home (wrist 3 = 0)", OLD_HOME), ("cell home", list(cell.robot("ur_right").home))):
        vol, boxes = 0.0, []
        for g in _true_gripper(cell, _flange(cell, "ur_right", right)):
            common = _solid(forearm) ^ _solid(g)
            if not common.is_empty():
                vol += common.volume()
                lo, hi = np.asarray(common.bounding_box()).reshape(2, 3)
                boxes.append(np.round((hi - lo) * 1000, 1).tolist())
        print(f"ur_right at {label}: common solid with ur_left's forearm above s_ac {vol * 1e6:.2f} cm^3 {boxes}")


if __name__ == "__main__":
    main()
