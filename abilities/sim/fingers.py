"""The Robotiq 2F-85's fingers at a commanded opening, and their collisions at a grasp.

Finger kinematics come from the airo-models URDF of the 2F-85 (the planner's gripper
geometry), whose linkage joints are the real gripper's: `finger_joint` q in [0, 0.8] rad
drives the outer knuckles and inner knuckles by +q and the inner fingers by -q (the URDF's
mimic rule), which keeps the pads parallel. The opening is the gap [m] between the inner
faces of the two pads (85.9 mm at q = 0, about 1 mm at q = 0.8); `joint_for_width` inverts it
on a table of 161 samples (linear interpolation, monotonic). The URDF closes along its base
x; the twin's fingers close along the TCP's y (`planning.physical.FINGER_AXIS`, the
examples' convention, the grasp-width check's line), so the linkage is turned a quarter
turn about the flange z and then by the TCP's rotation, the flange origin kept.

At `gripper_close` every finger link at the closed opening is tested against every part in
the cell that no robot holds (meshes shrunk by the design's penetration tolerance, as in
`part_check.py`) and against the jigs' stand-in boxes (`WorldOptions.jig_box`, under each
jig pose, as the planner sees them). The part being grasped may touch the inner pads only.
A hit is a `FingerHit` naming the link, the other object and the depth [m].
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache

import fcl
import numpy as np
import pinocchio as pin
import trimesh

from abilities.motion_planner.collision import (
    GRIPPER_TURN,
    load_mesh,
    robotiq_2f85_model,
    robotiq_2f85_mount,
)
from planning.liaison import fcl_model
from planning.sweep import overlap_depth

PADS = ("left_inner_finger_pad", "right_inner_finger_pad")
"""The links that may touch the grasped part."""
PAD_HALF_THICKNESS = 0.003175
"""Half the pad box's thickness across the closing direction [m] (URDF)."""
Q_MAX = 0.8
"""`finger_joint` upper limit [rad] (URDF): fully closed."""
TURN = GRIPPER_TURN
"""A quarter turn about z: the URDF's closing axis x onto y."""


@dataclass(frozen=True)
class FingerHit:
    """Finger link `finger` penetrates `other` (a part id or `jig <id>`) by `depth` [m]."""

    finger: str
    other: str
    depth: float


def _joints(q: float) -> np.ndarray:
    # URDF joint order: finger_joint, left_inner_finger, left_inner_knuckle, right_inner_knuckle,
    # right_outer_knuckle, right_inner_finger
    return np.array([q, -q, q, q, q, -q])


@cache
def _model() -> tuple[pin.Model, pin.GeometryModel, dict[str, trimesh.Trimesh]]:
    model, geom = robotiq_2f85_model()
    local = {}
    for go in geom.geometryObjects:
        link = model.frames[go.parentFrame].name
        if type(go.geometry).__name__ == "Box":
            local[link] = trimesh.creation.box(extents=2 * np.asarray(go.geometry.halfSide))
        else:
            local[link] = load_mesh(go.meshPath, tuple(float(s) for s in go.meshScale)).copy()
    return model, geom, local


def link_poses(q: float) -> dict[str, np.ndarray]:
    """Pose (4x4, URDF base frame [m]) of each finger link's geometry at `finger_joint` q [rad]."""
    model, geom, local = _model()
    data, gdata = model.createData(), pin.GeometryData(geom)
    pin.framesForwardKinematics(model, data, _joints(q))
    pin.updateGeometryPlacements(model, data, geom, gdata)
    out = {}
    for i, go in enumerate(geom.geometryObjects):
        link = model.frames[go.parentFrame].name
        if link in local and link.startswith(("left_", "right_")):
            out[link] = gdata.oMg[i].homogeneous.copy()
    return out


@cache
def base_mesh() -> trimesh.Trimesh:
    """The gripper's body without the fingers, in the URDF base frame [m] (its geometry
    placed by the URDF's fixed `base_link_to_base_link_inertia`, a quarter turn about z;
    `mount` puts that frame on the flange). Shared: copy before changing it."""
    model, geom, local = _model()
    data, gdata = model.createData(), pin.GeometryData(geom)
    pin.framesForwardKinematics(model, data, _joints(0.0))
    pin.updateGeometryPlacements(model, data, geom, gdata)
    i = next(i for i, go in enumerate(geom.geometryObjects) if model.frames[go.parentFrame].name == "base_link_inertia")
    return local["base_link_inertia"].copy().apply_transform(gdata.oMg[i].homogeneous)


def link_mesh(link: str) -> trimesh.Trimesh:
    """Finger link `link`'s mesh in its own frame [m] (shared: copy before changing it)."""
    return _model()[2][link]


def mount(tcp: np.ndarray) -> np.ndarray:
    """The URDF base frame in the flange frame: turned so the fingers close along the TCP's
    y (`tcp`, 4x4, the TCP in the flange frame), the flange origin kept; the motion
    planner's collision model is placed the same way (`collision.robotiq_2f85_mount`)."""
    return robotiq_2f85_mount(tcp)


def finger_poses(width: float, tcp: np.ndarray) -> dict[str, np.ndarray]:
    """Each finger link's pose (4x4, flange frame [m]) opened to `width` [m]."""
    m = mount(tcp)
    return {k: m @ p for k, p in link_poses(joint_for_width(width)).items()}


def opening(q: float) -> float:
    """The gap [m] between the inner pad faces at `finger_joint` q [rad]."""
    p = link_poses(q)
    return float(np.linalg.norm(p[PADS[0]][:3, 3] - p[PADS[1]][:3, 3])) - 2 * PAD_HALF_THICKNESS


@cache
def _table() -> tuple[np.ndarray, np.ndarray]:
    qs = np.linspace(0.0, Q_MAX, 161)
    return qs, np.array([opening(float(q)) for q in qs])


def max_opening() -> float:
    """The opening [m] at q = 0 (fully open)."""
    return float(_table()[1][0])


def joint_for_width(width: float) -> float:
    """`finger_joint` [rad] whose opening is `width` [m] (clamped to the joint's range)."""
    qs, w = _table()
    return float(np.interp(width, w[::-1], qs[::-1]))


def finger_meshes(width: float, tcp: np.ndarray) -> dict[str, trimesh.Trimesh]:
    """Each finger link's mesh, opened to `width` [m], in the flange frame [m]; `tcp` (4x4)
    is the tool's TCP in the flange frame (its rotation orients the closing axis)."""
    return {k: link_mesh(k).copy().apply_transform(p) for k, p in finger_poses(width, tcp).items()}


def _bvh(mesh: trimesh.Trimesh) -> fcl.CollisionObject:
    return fcl.CollisionObject(fcl_model(mesh), fcl.Transform())


@cache
def _link_bvh(link: str) -> fcl.BVHModel:
    """Finger link `link`'s BVH in its own frame (built once)."""
    return fcl_model(link_mesh(link))


def finger_objects(width: float, tcp: np.ndarray, flange: np.ndarray) -> dict[str, fcl.CollisionObject]:
    """Each finger link opened to `width` [m] as an fcl object in the cell frame: the link's
    BVH (built once) placed at `flange` (4x4, cell frame) @ its `finger_poses` pose; the same
    geometry as `finger_meshes` moved by `flange`, without rebuilding a BVH per grasp."""
    return {k: fcl.CollisionObject(_link_bvh(k), fcl.Transform((flange @ p)[:3, :3], (flange @ p)[:3, 3]))
            for k, p in finger_poses(width, tcp).items()}


def finger_hits(fingers: Mapping[str, trimesh.Trimesh], parts: Mapping[str, trimesh.Trimesh],
                grasped: str, jigs: Mapping[str, trimesh.Trimesh],
                objects: Mapping[str, fcl.CollisionObject] | None = None) -> list[FingerHit]:
    """Penetrations of the `fingers` (link -> mesh, cell frame) into `parts` (id -> mesh
    shrunk by the tolerance, cell frame) and `jigs` (id -> box mesh, cell frame); the part
    `grasped` may touch the pads. The depth is `planning.sweep.overlap_depth` of the meshes
    (FCL's deepest contact where a mesh is not a manifold). `objects`: fcl objects already
    built for some of these (keyed by finger link, part id or `jig <id>`, the same geometry
    in the cell frame), used instead of building a BVH of the mesh."""
    hits = []
    objects = objects or {}
    others = {**parts, **{f"jig {k}": m for k, m in jigs.items()}}
    objs = {k: objects.get(k) or _bvh(m) for k, m in others.items()}
    for link, fm in fingers.items():
        fo = objects.get(link) or _bvh(fm)
        lo, hi = fm.bounds
        for k, m in others.items():
            if k == grasped and link in PADS:
                continue
            blo, bhi = m.bounds
            if np.any(lo > bhi) or np.any(blo > hi):
                continue
            res = fcl.CollisionResult()
            if fcl.collide(fo, objs[k], fcl.CollisionRequest(num_max_contacts=64, enable_contact=True), res):
                fallback = max((c.penetration_depth for c in res.contacts), default=0.0)
                hits.append(FingerHit(link, k, overlap_depth(fm, m, fallback)))
    return hits
