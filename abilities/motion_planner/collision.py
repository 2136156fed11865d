"""python-fcl geometry: meshes as BVH models, primitives, and the tool shapes.

Meshes are loaded with trimesh (in metres after `scale`) and cached per file and scale.
Tools: the Robotiq 2F-85 from airo-models (every collision geometry at the open finger
position, merged into one mesh in the URDF's base frame, placed on the flange by
`robotiq_2f85_mount`: turned a quarter turn about the flange z and by the TCP's rotation so
the fingers close along the TCP y, the grasps' convention `planning.physical.FINGER_AXIS`,
as the twin's `abilities.sim.fingers` draws them); a screwdriver without a mesh is a
cylinder along the flange +z from the flange to `SCREWDRIVER_CLEARANCE` short of the TCP.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import airo_models
import fcl
import numpy as np
import pinocchio as pin
import trimesh

from fcm.cache import cache_folder, load_arrays, mesh_file_key, save_arrays
from fcm.cell import Cell, Tool

SCREWDRIVER_RADIUS = 0.03
"""Radius [m] of the cylinder standing in for a screwdriver without a mesh."""
SCREWDRIVER_CLEARANCE = 0.015
"""Length [m] short of the TCP where that cylinder ends (the bit and the screw are not modelled)."""


@dataclass(frozen=True)
class Shape:
    """One fcl geometry and its placement (4x4) in the frame of the body that carries it."""

    geometry: fcl.CollisionGeometry
    local: np.ndarray


LOADED_MESHES = "loaded-meshes"
"""The `fcm.cache` folder of the triangles trimesh loads from mesh files (`load_mesh`)."""


def to_transform(m: np.ndarray) -> fcl.Transform:
    return fcl.Transform(m[:3, :3], m[:3, 3])


_BVH_MESHES: dict[int, tuple[fcl.BVHModel, trimesh.Trimesh]] = {}


def bvh(mesh: trimesh.Trimesh) -> fcl.BVHModel:
    """An OBBRSS BVH of a triangle mesh [m] (the mesh is kept: `bvh_mesh`)."""
    model = fcl.BVHModel()
    model.beginModel(len(mesh.faces), len(mesh.vertices))
    model.addSubModel(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int32))
    model.endModel()
    _BVH_MESHES[id(model)] = (model, mesh)
    return model


def bvh_mesh(model: fcl.BVHModel) -> trimesh.Trimesh:
    """The triangle mesh [m] a BVH made by `bvh` was built from."""
    hit = _BVH_MESHES.get(id(model))
    if hit is None or hit[0] is not model:
        raise KeyError("this BVH was not built by abilities.motion_planner.collision.bvh")
    return hit[1]


@cache
def load_mesh(path: str, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> trimesh.Trimesh:
    """A mesh file as one trimesh, scaled to metres; cached in the process, and the triangles
    trimesh loads from the file also between runs (`fcm.cache`, keyed by the file's content)."""
    folder = cache_folder(LOADED_MESHES)
    key = None if folder is None else mesh_file_key(Path(path), "collision.load_mesh")
    hit = None if key is None else load_arrays(folder, key, ("v", "f"))
    if hit is not None:
        m = trimesh.Trimesh(hit[0], hit[1], process=False)  # the vertices and faces trimesh.load gave
    else:
        m = trimesh.load(path, force="mesh")
        if not isinstance(m, trimesh.Trimesh) or len(m.faces) == 0:
            raise ValueError(f"{path}: not a triangle mesh")
        if key is not None:
            save_arrays(folder, key, v=np.asarray(m.vertices), f=np.asarray(m.faces))
    m = m.copy()
    m.apply_scale(scale)
    return m


@cache
def mesh_bvh(path: str, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> fcl.BVHModel:
    return bvh(load_mesh(path, scale))


GRIPPER_TURN = np.array([[0.0, -1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
"""A quarter turn about z: the 2F-85 URDF's closing axis (its base x) onto y."""


def robotiq_2f85_mount(tcp: np.ndarray) -> np.ndarray:
    """The 2F-85 URDF base frame in the flange frame (4x4 [m]): turned so the fingers close
    along the TCP's y (`tcp`, 4x4, the TCP in the flange frame), the flange origin kept. The
    URDF's fingers close along its base x (pad to pad at q = 0: 92.4 mm along x), and every
    grasp (recipes, tooling db, the width checks) closes them along the TCP y."""
    m = np.eye(4)
    m[:3, :3] = np.asarray(tcp)[:3, :3]
    return m @ GRIPPER_TURN


@cache
def robotiq_2f85_model() -> tuple[pin.Model, pin.GeometryModel]:
    """The Robotiq 2F-85 URDF (airo-models) in pinocchio with its collision geometry, loaded
    once per process and shared (the planner's gripper here, the twin's fingers in
    `abilities.sim.fingers`): read it, do not change it."""
    urdf = airo_models.get_urdf_path("robotiq_2f_85")
    model = pin.buildModelFromUrdf(urdf)
    return model, pin.buildGeomFromUrdf(model, urdf, pin.COLLISION, package_dirs=[str(Path(urdf).parent)])


@cache
def robotiq_2f85_mesh() -> trimesh.Trimesh:
    """The Robotiq 2F-85 collision geometry (open) in its URDF base frame [m] (on the flange
    by `robotiq_2f85_mount`)."""
    urdf = airo_models.get_urdf_path("robotiq_2f_85")
    model, geom = robotiq_2f85_model()
    data, gdata = model.createData(), pin.GeometryData(geom)
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    pin.updateGeometryPlacements(model, data, geom, gdata)
    parts = []
    for i, go in enumerate(geom.geometryObjects):
        if type(go.geometry).__name__ == "Box":
            m = trimesh.creation.box(extents=2 * np.asarray(go.geometry.halfSide))
        else:
            m = load_mesh(go.meshPath, tuple(float(s) for s in go.meshScale)).copy()
        m.apply_transform(gdata.oMg[i].homogeneous)
        parts.append(m)
    merged = trimesh.util.concatenate(parts)
    if not isinstance(merged, trimesh.Trimesh):
        raise ValueError(f"{urdf}: the Robotiq 2F-85 collision geometry did not merge into one mesh")
    return merged


def tool_shapes(cell: Cell, tool: Tool) -> list[Shape]:
    """Collision shapes of a mounted tool, in the flange frame."""
    if tool.mesh:
        base = cell.source.parent if cell.source else Path.cwd()
        return [Shape(mesh_bvh(str((base / tool.mesh).resolve())), np.eye(4))]
    name = tool.model.lower().replace("-", "_")
    if tool.kind == "gripper" and ("2f" in name or "robotiq" in name):
        return [Shape(_robotiq_bvh(), robotiq_2f85_mount(tool.tcp.matrix()))]
    tcp = np.asarray(tool.tcp.position)
    length = max(float(np.linalg.norm(tcp)) - SCREWDRIVER_CLEARANCE, 0.02)
    axis = tcp / np.linalg.norm(tcp) if np.linalg.norm(tcp) > 1e-9 else np.array([0.0, 0.0, 1.0])
    local = np.eye(4)
    local[:3, :3] = _rotation_z_to(axis)
    local[:3, 3] = axis * length / 2
    return [Shape(fcl.Cylinder(SCREWDRIVER_RADIUS, length), local)]


@cache
def _robotiq_bvh() -> fcl.BVHModel:
    return bvh(robotiq_2f85_mesh())


def _rotation_z_to(axis: np.ndarray) -> np.ndarray:
    """A rotation taking +z to the unit vector `axis`."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, axis)
    s, c = float(np.linalg.norm(v)), float(np.dot(z, axis))
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]]) / s
    ang = math.atan2(s, c)
    return np.eye(3) + math.sin(ang) * k + (1 - math.cos(ang)) * k @ k


def box_shape(size: tuple[float, float, float], local: np.ndarray) -> Shape:
    return Shape(fcl.Box(*size), local)
