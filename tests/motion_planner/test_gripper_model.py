"""The motion planner's Robotiq 2F-85 is placed like the grasps close it (fingers along the
TCP y), and the parked gripper's open fingers are a real obstacle to the other robot.

Ground truth here is independent of the planner's collision code: the URDF loaded with
pinocchio, its collision meshes posed with trimesh, solids intersected with manifold3d.
"""

from __future__ import annotations

from pathlib import Path

import airo_models
import fcl
import manifold3d as mf
import numpy as np
import pinocchio as pin
import trimesh

from abilities.motion_planner import CellState, MotionPlanner, PlannerOptions
from abilities.motion_planner.collision import bvh_mesh, tool_shapes
from abilities.motion_planner.kinematics import BASE_LINK_IN_BASE
from fcm.loaders import load_cell
from planning.physical import FINGER_AXIS

CELL = Path(__file__).resolve().parents[2] / "examples" / "plate_stack" / "cell.json"
PADS = ("left_inner_finger_pad", "right_inner_finger_pad")


def _solid(m: trimesh.Trimesh) -> mf.Manifold:
    m = m.copy()
    m.merge_vertices()
    return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                               tri_verts=np.asarray(m.faces, dtype=np.uint32)))


def _common(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """Volume [m^3] of the solid two meshes share."""
    return float((_solid(a) ^ _solid(b)).volume())


def _urdf(name: str, q: np.ndarray | None = None) -> tuple[pin.Model, pin.Data, dict[str, trimesh.Trimesh], dict[str, np.ndarray]]:
    """The airo-models URDF `name` at `q` (neutral if None): each collision geometry's mesh
    (in its own frame) and placement (URDF base frame), keyed by link name and index."""
    urdf = airo_models.get_urdf_path(name)
    model = pin.buildModelFromUrdf(urdf)
    geom = pin.buildGeomFromUrdf(model, urdf, pin.COLLISION, package_dirs=[str(Path(urdf).parent)])
    data, gdata = model.createData(), pin.GeometryData(geom)
    pin.framesForwardKinematics(model, data, pin.neutral(model) if q is None else np.asarray(q, dtype=float))
    pin.updateGeometryPlacements(model, data, geom, gdata)
    meshes, poses = {}, {}
    for i, go in enumerate(geom.geometryObjects):
        key = f"{model.frames[go.parentFrame].name}#{i}"
        kind = type(go.geometry).__name__
        if kind == "Box":
            m = trimesh.creation.box(extents=2 * np.asarray(go.geometry.halfSide))
        elif kind == "Sphere":
            m = trimesh.creation.icosphere(3, radius=float(go.geometry.radius))
        else:
            m = trimesh.load(go.meshPath, force="mesh")
            m.apply_scale(np.asarray(go.meshScale))
        meshes[key], poses[key] = m, gdata.oMg[i].homogeneous.copy()
    return model, data, meshes, poses


def _true_gripper(cell, flange: np.ndarray) -> list[trimesh.Trimesh]:
    """The open 2F-85 from its URDF on `flange` (4x4, cell frame), turned about the flange z
    so that its pads' line is the TCP's `FINGER_AXIS`."""
    tcp = cell.tool("gripper").tcp.matrix()
    _model, _data, meshes, poses = _urdf("robotiq_2f_85")
    pads = [poses[k][:3, 3] for k in poses if k.split("#")[0] in PADS]
    have = pads[1] - pads[0]
    want = tcp[:3, :3] @ np.asarray(FINGER_AXIS, dtype=float)
    turn = np.eye(4)
    turn[:3, :3] = trimesh.transformations.rotation_matrix(
        np.arctan2(want[1], want[0]) - np.arctan2(have[1], have[0]), [0, 0, 1])[:3, :3]
    return [m.copy().apply_transform(flange @ turn @ poses[k]) for k, m in meshes.items()]


def _planner_gripper(cell, flange: np.ndarray) -> trimesh.Trimesh:
    (shape,) = tool_shapes(cell, cell.tool("gripper"))
    return bvh_mesh(shape.geometry).copy().apply_transform(flange @ shape.local)


def test_the_planners_2f85_fingers_close_along_the_tcp_y() -> None:
    """The URDF's open pads (92.4 mm apart along its base x), turned onto the grasp
    convention (pad to pad along the TCP's `FINGER_AXIS`), lie inside the planner's gripper
    at the TCP's +-y; at +-x (where the unturned URDF put them) the planner's gripper is
    empty, and fcl agrees with manifold3d on both."""
    cell = load_cell(CELL)
    tcp = cell.tool("gripper").tcp.matrix()
    _model, _data, _meshes, poses = _urdf("robotiq_2f_85")
    pads = {k.split("#")[0]: poses[k][:3, 3] for k in poses if k.split("#")[0] in PADS}
    gap = float(np.linalg.norm(pads[PADS[0]] - pads[PADS[1]]))
    height = float(pads[PADS[0]][2])
    axis = tcp[:3, :3] @ np.asarray(FINGER_AXIS, dtype=float)
    across = tcp[:3, :3] @ np.array([1.0, 0.0, 0.0])
    gripper = _planner_gripper(cell, np.eye(4))
    (shape,) = tool_shapes(cell, cell.tool("gripper"))
    tool = fcl.CollisionObject(shape.geometry, fcl.Transform(shape.local[:3, :3], shape.local[:3, 3]))
    for direction, inside in ((axis, True), (-axis, True), (across, False), (-across, False)):
        centre = direction * gap / 2 + np.array([0.0, 0.0, height])
        probe = trimesh.creation.box(extents=(0.004, 0.004, 0.004))
        probe.apply_translation(centre)
        assert (_common(probe, gripper) > 1e-9) is inside, (direction, inside)
        box = fcl.CollisionObject(fcl.Box(0.004, 0.004, 0.004), fcl.Transform(np.eye(3), centre))
        assert fcl.collide(tool, box, fcl.CollisionRequest(), fcl.CollisionResult()) == inside


def _ur_meshes(cell, robot: str, q: list[float]) -> dict[str, trimesh.Trimesh]:
    """`robot`'s UR5e collision meshes at `q` [rad] in the cell frame (pinocchio FK)."""
    _m, _d, meshes, poses = _urdf("ur5e", np.asarray(q))
    base_link = cell.robot(robot).base.matrix() @ BASE_LINK_IN_BASE
    return {k: m.copy().apply_transform(base_link @ poses[k]) for k, m in meshes.items()}


def _flange(cell, robot: str, q: list[float]) -> np.ndarray:
    model, data, _meshes, _poses = _urdf("ur5e", np.asarray(q))
    return cell.robot(robot).base.matrix() @ BASE_LINK_IN_BASE @ data.oMf[model.getFrameId("tool0")].homogeneous


LEFT_AT_S_AC = [-0.268, -1.432, 1.807, -1.946, -1.571, -1.839]
"""ur_left's elbow-up IK solution 30 mm above the hole of s_ac (0.04, -0.01, 0.84 m): the
one the plate stack's plan took while the planner's gripper was unturned."""
OLD_HOME = [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]


def test_the_parked_grippers_open_fingers_block_the_other_arm() -> None:
    """At the plate stack's old ur_right home (wrist 3 at 0) the parked gripper's open
    fingers, turned as the grasps close them, cut ur_left's forearm at LEFT_AT_S_AC: a real
    overlap (manifold3d, > 1 cm^3) that the planner now reports; at the cell's home (wrist 3
    a quarter turn on, fingers along the cell y) they clear it."""
    cell = load_cell(CELL)
    planner = MotionPlanner(cell, PlannerOptions(timeout=1.0))
    forearm = next(m for k, m in _ur_meshes(cell, "ur_left", LEFT_AT_S_AC).items() if k.startswith("forearm_link"))
    home = list(cell.robot("ur_right").home)
    assert home[5] != OLD_HOME[5]
    for right, blocked in ((OLD_HOME, True), (home, False)):
        gripper = _true_gripper(cell, _flange(cell, "ur_right", right))
        assert (sum(_common(forearm, g) for g in gripper) > 1e-6) is blocked
        state = CellState(robots={"ur_left": LEFT_AT_S_AC, "ur_right": right}, parts=[], allowed_contacts=[])
        world = planner.world(state, "ur_left", cached=False)
        pairs = {frozenset(p) for p in world.colliding_pairs(np.asarray(LEFT_AT_S_AC))}
        assert (frozenset(("ur_left/forearm_link", "gripper")) in pairs) is blocked
