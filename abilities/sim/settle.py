"""Gravity and support: a short MuJoCo physics settle of the partial assembly after a release.

After a gripper lets a part go, the twin builds a physics model of the cell as it stands and
lets it fall under gravity for `duration` [s] (`mj_step`, contacts on):

* static: the floor, the table (its top face at `Table.pose`), the jigs as the motion
  planner's boxes (under the jig pose), every part held by a robot or by a jig (unloaded
  into an input jig, or sitting where a jig's model holds it: the assembly jig clamps the
  base part), and everything fastened to one of those;
* free: every other part. Parts whose joint holds them are welded into one rigid body (one
  free joint, the parts' geoms together): a `fastened` joint once a screw of it is driven,
  a `rigid` or `press_fit` joint once its parts are mated (the fit holds them); kinematic
  joints and `contact` never. Masses are the design's, else the mesh volume times
  `density` [kg/m^3].

Each part collides as the convex hull of its mesh (MuJoCo's mesh geoms). A hull is larger
than a part with holes, so nested features (a spigot in its bore, a pin in its hole) make
hulls overlap where the parts do not: every geom pair is an explicit contact pair whose
margin is the pair's signed distance at the start when that is negative
(`mujoco.mj_geomDistance`), so an overlap present at the release is kept as it is and only a
deeper one is resisted. A part resting on something stays where it is (to within the contact
softness, about 0.1 mm); a part released on nothing falls, one resting on an edge tips.

A free part that moves more than `tolerance` [m] or turns more than `angle` [rad] is
unsupported (`settle` returns the worst one, with its pose after the settle).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import networkx as nx
import numpy as np
import trimesh

from fcm.cell import Cell, jig_box_centre
from fcm.design import Joint
from fcm.pose import Pose

if TYPE_CHECKING:
    from abilities.sim.services import SimServices


@dataclass(frozen=True)
class SettleOptions:
    """`duration` [s] of the settle at `timestep` [s]; `tolerance` [m] and `angle` [rad] a
    free part may move; `density` [kg/m^3] for parts without a mass (aluminium);
    `jig_box` [m]: the jigs' stand-in box (the motion planner's `WorldOptions.jig_box`)."""

    duration: float = 0.25
    timestep: float = 0.002
    tolerance: float = 2e-3
    angle: float = 0.035
    density: float = 2700.0
    jig_box: tuple[float, float, float] = (0.12, 0.12, 0.06)


@dataclass(frozen=True)
class Unsettled:
    """`part` moved `distance` [m] and turned `angle` [rad] during the settle, to `pose`."""

    part: str
    distance: float
    angle: float
    pose: Pose


@dataclass(frozen=True)
class Body:
    """A part as the settle sees it: `mesh` (local frame [m]), `pose` (cell), `mass` [kg] or None."""

    mesh: trimesh.Trimesh
    pose: Pose
    mass: float | None


def groups(parts: Mapping[str, Body], welds: list[tuple[str, str]], fixed: set[str]) -> tuple[list[list[str]], set[str]]:
    """The rigid groups of `parts` (connected by `welds`) and the set of parts that are
    static (in a group holding a part of `fixed`)."""
    g = nx.Graph()
    g.add_nodes_from(parts)
    g.add_edges_from((a, b) for a, b in welds if a in parts and b in parts)
    comps = [sorted(c) for c in nx.connected_components(g)]
    static = {p for c in comps if fixed & set(c) for p in c}
    return comps, static


def _box_geom(body: mujoco.MjsBody, name: str, size: tuple[float, float, float], pose: Pose) -> None:
    body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in size],
                  pos=list(pose.position), quat=list(pose.quaternion), contype=0, conaffinity=0)


def settle(cell: Cell, parts: Mapping[str, Body], welds: list[tuple[str, str]], fixed: set[str],
           options: SettleOptions) -> tuple[Unsettled | None, dict[str, Pose]]:
    """Settle the free parts (see the module docstring); the worst unsupported part or None,
    and every free part's pose after the settle."""
    comps, static = groups(parts, welds, fixed)
    free = [c for c in comps if not static & set(c)]
    if not free:
        return None, {}
    spec = mujoco.MjSpec()
    spec.option.timestep = options.timestep
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_NATIVECCD  # libccd's MPR: steadier deep overlaps
    wb = spec.worldbody
    statics = ["floor", "table"]
    wb.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4.0, 4.0, 0.1], contype=0, conaffinity=0)
    t = cell.table
    _box_geom(wb, "table", (float(t.size[0]), float(t.size[1]), float(t.size[2])), t.pose * Pose.translation(0, 0, -t.size[2] / 2))
    for j in cell.jigs:
        _box_geom(wb, f"jig/{j.id}", options.jig_box, jig_box_centre(j.pose, options.jig_box))
        statics.append(f"jig/{j.id}")
    for pid in sorted(static):
        _part_geom(spec, wb, pid, parts[pid], parts[pid].pose, options)
        statics.append(f"part/{pid}")
    movers: list[list[str]] = []
    for comp in free:
        frame = parts[comp[0]].pose
        body = wb.add_body(name="group/" + "+".join(comp), pos=list(frame.position), quat=list(frame.quaternion))
        body.add_freejoint()
        for pid in comp:
            _part_geom(spec, body, pid, parts[pid], frame.inverse() * parts[pid].pose, options)
        movers.append([f"part/{pid}" for pid in comp])
    pairs: list[tuple[str, str]] = []
    for i, comp in enumerate(movers):
        others = statics + [g for k, c in enumerate(movers) if k > i for g in c]
        pairs += [(a, b) for a in comp for b in others]
    for a, b in pairs:
        spec.add_pair(geomname1=a, geomname2=b)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    _keep_overlaps(model, data, pairs)
    start = {pid: _geom_pose(data, model, f"part/{pid}") for comp in free for pid in comp}
    for _ in range(max(1, round(options.duration / options.timestep))):
        mujoco.mj_step(model, data)
    after = {pid: _geom_pose(data, model, f"part/{pid}") for pid in start}
    worst: Unsettled | None = None
    for pid, p0 in start.items():
        dist, angle = after[pid].distance(p0)
        if (dist > options.tolerance or angle > options.angle) and (worst is None or dist > worst.distance):
            worst = Unsettled(pid, dist, angle, after[pid] * p0.inverse() * parts[pid].pose)
    moved = {pid: after[pid] * start[pid].inverse() * parts[pid].pose for pid in start}
    return worst, moved


def _keep_overlaps(model: mujoco.MjModel, data: mujoco.MjData, pairs: list[tuple[str, str]]) -> None:
    """Give each pair that overlaps now a negative margin equal to its deepest contact, so
    that the overlap at the release is where it rests and only a deeper one is resisted
    (measured from the contacts themselves, twice: a margin moves the reported depth)."""
    index = {frozenset((model.geom(a).id, model.geom(b).id)): k for k, (a, b) in enumerate(pairs)}
    model.pair_margin[:] = 0.0
    for _ in range(3):
        mujoco.mj_forward(model, data)
        worst = np.zeros(len(pairs))
        for c in data.contact[:data.ncon]:
            k = index.get(frozenset((int(c.geom1), int(c.geom2))))
            if k is not None:
                worst[k] = min(worst[k], float(c.dist) - float(c.includemargin))
        if np.all(worst > -1e-6):
            break
        model.pair_margin[:] += worst
    mujoco.mj_forward(model, data)


def _part_geom(spec: mujoco.MjSpec, body: mujoco.MjsBody, pid: str, part: Body, rel: Pose, o: SettleOptions) -> None:
    mesh = spec.add_mesh()
    mesh.name = f"mesh/{pid}"
    mesh.uservert = np.asarray(part.mesh.vertices, dtype=np.float32).ravel().tolist()
    mesh.userface = np.asarray(part.mesh.faces, dtype=np.int32).ravel().tolist()
    volume = float(abs(part.mesh.volume)) if part.mesh.is_watertight else float(part.mesh.convex_hull.volume)
    density = o.density if part.mass is None or volume <= 0 else part.mass / volume
    body.add_geom(name=f"part/{pid}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"mesh/{pid}", pos=list(rel.position),
                  quat=list(rel.quaternion), density=density, contype=0, conaffinity=0)


def _geom_pose(data: mujoco.MjData, model: mujoco.MjModel, name: str) -> Pose:
    """The pose of geom `name`'s mesh frame in the world [m]."""
    g = model.geom(name).id
    m = np.eye(4)
    m[:3, :3] = data.geom_xmat[g].reshape(3, 3)
    m[:3, 3] = data.geom_xpos[g]
    return Pose.from_matrix(m)


def release_check(services: SimServices, t: float) -> Unsettled | None:
    """Settle the twin at `t` after a release (see the module docstring): the worst
    unsupported part, moved in the twin to where it came to rest, or None."""
    twin, ctx = services.twin, services.ctx
    clamps = ctx.clamps()
    bodies: dict[str, Body] = {}
    fixed: set[str] = set()
    for pid, p in twin.parts.items():
        pose = twin.part_pose(pid, t)
        bodies[pid] = Body(services.part_mesh(pid), pose, ctx.design.part(pid).mass)
        at = clamps.get(pid)
        near = at is not None and (lambda d: d[0] <= 1e-3 and d[1] <= 0.0175)(pose.distance(at))
        if p.robot is not None or p.jig is not None or near:
            fixed.add(pid)
    welds = [j.parts for j in ctx.design.joints if _holds(services, j, t)]
    worst, moved = settle(ctx.cell, bodies, welds, fixed, services.options.settle)
    if worst is not None:
        for pid, pose in moved.items():
            twin.parts[pid].pose = pose
    return worst


def _holds(services: SimServices, joint: Joint, t: float) -> bool:
    """Whether `joint` holds its two parts together in the settle: a `fastened` joint once one
    of its screws is driven (made without a fastener in the design: as `rigid`), a `rigid` or
    `press_fit` joint once both parts are in the cell and mated (at their assembled poses
    relative to each other, within 1 mm and 1 deg). Kinematic joints and `contact` never."""
    twin, ctx = services.twin, services.ctx
    a, b = joint.parts
    if a not in twin.parts or b not in twin.parts:
        return False
    screws = [f.id for f in ctx.design.fasteners if f.joint == joint.id]
    if joint.type == "fastened" and screws:
        return any(f in twin.screws for f in screws)
    if joint.type not in ("rigid", "press_fit", "fastened"):
        return False
    now = twin.part_pose(a, t).inverse() * twin.part_pose(b, t)
    want = ctx.part_assembly_pose(a).inverse() * ctx.part_assembly_pose(b)
    dist, angle = now.distance(want)
    return dist <= 1e-3 and angle <= 0.0175
