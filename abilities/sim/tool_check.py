"""The tool and its fingers checked along every motion against every part present and the jigs.

Before a trajectory runs, the robot's tool is swept along it, with the held-part check's
exact test (`part_check.py`: straight translations within `PartCheckOptions.deviation` of
the real motion, each tested by its start pose, its swept volume and segment queries, so
nothing is jumped). The tool is, in the flange frame [m]:

* a Robotiq 2F-85 without a mesh of its own: its body (the URDF's `base_link_inertia`) and
  its ten finger links posed by `fingers.py` (turned so they close along the TCP y, the grasp
  convention) at their real opening: fully open (`fingers.max_opening`, 86 mm) while the
  gripper holds nothing, closed to the grasp width (`TwinState.finger_width`) while it holds a
  part;
* any other tool: the motion planner's shapes of it (`collision.tool_shapes`: its mesh, or the
  screwdriver's cylinder that stops `SCREWDRIVER_CLEARANCE` short of the TCP).

Obstacles: every part no robot holds (the design's meshes shrunk by its penetration
tolerance, as in the held-part check, so a link touching a part within that tolerance is
free), every part another robot carries at the same simulated time (`carried.py`, checked
on the relative motion), and the jigs' stand-in boxes (`SimOptions.jig_box` under each jig
pose, the planner's). The tool is not shrunk. The part the robot holds is not an obstacle
(it moves with the fingers; their contact was checked at the grasp, `fingers.py`). The held
part's mates get no allowance: on its final approach the closed fingers and the body may
touch them only within the tolerance, as any other part. Allowed, on the finger links only,
while the gripper holds nothing: the **grasp part** (`grasp_part.py`), one part per end of
the motion: at its start the part this gripper released last, if the motion starts where it
released it (the retreat after a release); at its end the part whose known grasp (BOP,
tooling) the end TCP is at (the approach to a grasp); only on segments at that end's
orientation (`at_angle`) that run along the TCP z there (`direction_angle`) on the TCP's line
through that end (both flange positions within `2 * deviation` of it), i.e. the straight
approach and retreat. Every other part, and the grasp part off that line, is an obstacle.

Anything else is a `ToolHit` naming the link (a finger link, or `body`), the
other object (a part id or `jig <id>`), the depth [m] and the time into the trajectory.
Samples whose bounding sphere (the tool's reach from the flange) stays clear of an
obstacle's box by more than the motion's largest step plus `deviation` are not cut into
segments against it; segments are tested per link only where their boxes meet.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING

import fcl
import numpy as np
import trimesh

from abilities.motion_planner.collision import bvh_mesh, tool_shapes
from abilities.sim.carried import carried_poses, near_box, relative, step_bound
from abilities.sim.fingers import base_mesh, finger_meshes, max_opening, mount
from abilities.sim.grasp_part import grasped_at, released_at
from abilities.sim.part_check import (
    PartCheckOptions,
    _meets,
    _Solid,
    dh_fk_many,
    rotation_angle,
    segments,
    world_box,
)
from fcm.cell import Cell, Tool, jig_box_centre
from planning import finger_clearance
from planning.sweep import overlap_depth

if TYPE_CHECKING:
    from abilities.sim.services import SimServices

BODY = "body"
"""The link name of a tool's body (not a finger)."""


@dataclass(frozen=True)
class ToolHit:
    """`link` of `tool` penetrates `other` (a part id or `jig <id>`) by about `depth` [m] at
    `after` [s] into the trajectory; `last_free` [s] is the last instant found free."""

    tool: str
    link: str
    other: str
    depth: float
    after: float
    last_free: float


@dataclass(frozen=True)
class _Obstacle:
    solid: _Solid
    mesh: trimesh.Trimesh  # unshrunk, in the obstacle's frame, for the depth
    pose: np.ndarray  # 4x4 in the frame the motion is given in (identity for a moving part)
    grasp_ends: tuple[int, ...] = ()  # the motion's ends (0 start, 1 end) it is the grasp part of


class _Link:
    """One tool link's mesh in the flange frame [m], its box corners and reach from the flange
    origin; its solid (BVH, pieces) is built only when a segment's box meets an obstacle's."""

    def __init__(self, mesh: trimesh.Trimesh) -> None:
        self.mesh = mesh
        self.corners = trimesh.bounds.corners(mesh.bounds)
        self.radius = float(np.max(np.linalg.norm(np.asarray(mesh.vertices), axis=1)))

    @cached_property
    def solid(self) -> _Solid:
        return _Solid(self.mesh)


def is_2f85(tool: Tool) -> bool:
    """Whether `tool` is drawn and checked as a Robotiq 2F-85 (`planning.finger_clearance.is_2f85`:
    no own mesh, model 2F/Robotiq; the plan-time finger test's rule)."""
    return finger_clearance.is_2f85(tool.model, tool.kind, tool.mesh)


@lru_cache(maxsize=16)
def _gripper_solids(tcp: tuple[float, ...], width: float) -> tuple[tuple[str, _Link], ...]:
    m = np.asarray(tcp).reshape(4, 4)
    links = [(BODY, base_mesh().copy().apply_transform(mount(m)))]
    links += sorted(finger_meshes(width, m).items())
    return tuple((k, _Link(v)) for k, v in links)


_SHAPES: dict[tuple[int, str], tuple[tuple[str, _Link], ...]] = {}


def _shape_solids(cell: Cell, tool: Tool) -> tuple[tuple[str, _Link], ...]:
    key = (id(cell), tool.id)
    if key not in _SHAPES:
        meshes = []
        for s in tool_shapes(cell, tool):
            g = s.geometry
            if isinstance(g, fcl.Cylinder):
                m = trimesh.creation.cylinder(radius=g.radius, height=g.lz, sections=32)
            elif isinstance(g, fcl.Box):
                m = trimesh.creation.box(extents=np.asarray(g.side))
            else:
                m = bvh_mesh(g).copy()
            meshes.append(m.apply_transform(s.local))
        merged = trimesh.util.concatenate(meshes)
        _SHAPES[key] = ((BODY, _Link(merged)),)
    return _SHAPES[key]


def tool_links(services: SimServices, tool: Tool, holding: bool) -> tuple[tuple[str, _Link], ...]:
    """The tool's links as solids in the flange frame at its opening (see the module docstring)."""
    if is_2f85(tool):
        width = services.twin.finger_width.get(tool.id, max_opening()) if holding else max_opening()
        tcp = tuple(float(v) for v in tool.tcp.matrix().ravel())
        return _gripper_solids(tcp, round(min(width, max_opening()), 6))
    return _shape_solids(services.ctx.cell, tool)


def tool_hit(services: SimServices, robot: str, times: np.ndarray, positions: np.ndarray, t: float) -> ToolHit | None:
    """The first penetration of `robot`'s tool moved by the trajectory (`times` [s] from `t`,
    `positions` N x 6 [rad]) into a part present or a jig, or None."""
    twin, cell = services.twin, services.ctx.cell
    tool_id = cell.robot(robot).tool
    if tool_id is None:
        return None
    tool = cell.tool(tool_id)
    held = [p for p in twin.parts.values() if p.robot == robot]
    links = tool_links(services, tool, bool(held))
    flanges = twin.kin[robot].base @ dh_fk_many(positions)
    options = services.options.parts
    radius = max(s.radius for _, s in links)

    grasp = {} if held or tool.kind != "gripper" else _grasp_parts(services, robot, tool, flanges, t)
    obstacles = static_obstacles(services, t, grasp)
    margin = options.deviation + step_bound(flanges, radius)
    static = {k: o for k, o in obstacles.items() if near_box(flanges, radius, *world_box(o.solid.corners, o.pose), margin).any()}
    hit = _sweep(tool.id, links, flanges, times, static, _ends(tool, flanges), options)
    if hit is not None:
        return hit
    return carried_hit(services, robot, tool.id, links, flanges, times, t)


def static_obstacles(services: SimServices, t: float, grasp: Mapping[int, str] | None = None,
                     also: str | None = None) -> dict[str, _Obstacle]:
    """The obstacles standing still at `t` [s]: every part no robot holds (and `also`, a part
    id, held or not), keyed by part id, and the jigs' stand-in boxes, keyed `jig <id>`;
    `grasp`: the motion's end (0 start, 1 end) -> its grasp part (`grasp_part.py`)."""
    twin, geo, grasp = services.twin, services.part_geometry(), grasp or {}
    obstacles: dict[str, _Obstacle] = {}
    for pid, p in twin.parts.items():
        if p.robot is None or pid == also:
            obstacles[pid] = _Obstacle(geo.solid(pid), geo._local[pid], twin.part_pose(pid, t).matrix(),
                                       tuple(e for e, g in grasp.items() if g == pid))
    jb = services.options.jig_box
    jig = _jig_solid(tuple(jb))
    for j in services.ctx.cell.jigs:
        obstacles[f"jig {j.id}"] = _Obstacle(jig, jig.mesh, jig_box_centre(j.pose, jb).matrix())
    return obstacles


def carried_hit(services: SimServices, robot: str, tool: str, links: Sequence[tuple[str, _Link]], poses: np.ndarray,
                times: np.ndarray, t: float, exclude: Collection[str] = ()) -> ToolHit | None:
    """The first hit of `links` moved through `poses` (N x 4 x 4, cell frame) at `times` [s]
    from `t` on the parts the other robots carry then (`carried.py`, the relative motion)."""
    geo, options = services.part_geometry(), services.options.parts
    radius = max(s.radius for _, s in links)
    for pid, mk in carried_poses(services.twin, robot, t + np.asarray(times, dtype=float), exclude).items():
        rel = relative(poses, mk)
        lo, hi = geo.solid(pid).mesh.bounds
        if not near_box(rel, radius, lo, hi, options.deviation + step_bound(rel, radius)).any():
            continue
        moving = {pid: _Obstacle(geo.solid(pid), geo._local[pid], np.eye(4))}
        hit = _sweep(tool, links, rel, times, moving, [], options)
        if hit is not None:
            return hit
    return None


@lru_cache(maxsize=4)
def _jig_solid(size: tuple[float, float, float]) -> _Solid:
    """The jigs' stand-in box [m], centred on its frame (built once per size)."""
    return _Solid(trimesh.creation.box(extents=size))


def _grasp_parts(services: SimServices, robot: str, tool: Tool, flanges: np.ndarray, t: float) -> dict[int, str]:
    """The grasp part at each end of the motion (0: start, 1: end; `grasp_part.py`): the part
    released last from the start flange, the part grasped at the end TCP."""
    out: dict[int, str] = {}
    start = released_at(services, robot, tool, flanges[0])
    if start is not None:
        out[0] = start
    end = grasped_at(services, tool, flanges[-1] @ tool.tcp.matrix(), t)
    if end is not None:
        out[1] = end
    return out


def _ends(tool: Tool, flanges: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The motion's start and end flange rotations and positions with the TCP z there (cell frame)."""
    z = tool.tcp.matrix()[:3, 2]
    return [(flanges[i][:3, :3], flanges[i][:3, :3] @ z, flanges[i][:3, 3]) for i in (0, -1)]


def _straight_ends(m0: np.ndarray, m1: np.ndarray, ends: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]],
                   o: PartCheckOptions) -> set[int]:
    """The ends (0 start, 1 end) whose straight line the segment m0 -> m1 (flange poses) runs
    on: it keeps that end's orientation, runs along the TCP z there (either sense) and both
    its flange positions lie within `2 * deviation` of the line through that end along it."""
    d = m1[:3, 3] - m0[:3, 3]
    ln = float(np.linalg.norm(d))
    out = set()
    for k, (rot, z, at) in enumerate(ends):
        turned = float(max(rotation_angle(rot.T @ m0[:3, :3]), rotation_angle(rot.T @ m1[:3, :3])))
        along = ln == 0 or abs(float(np.dot(d / ln, z))) >= np.cos(o.direction_angle)
        off = [p - at - np.dot(p - at, z) * z for p in (m0[:3, 3], m1[:3, 3])]
        if turned <= o.at_angle and along and max(float(np.linalg.norm(v)) for v in off) <= 2 * o.deviation:
            out.add(k)
    return out


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Index ranges [i, j] of the runs of `mask`, each grown by one sample on both sides."""
    n, out = len(mask), []
    idx = np.flatnonzero(mask)
    if not len(idx):
        return out
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts, ends = np.concatenate([[idx[0]], idx[breaks + 1]]), np.concatenate([idx[breaks], [idx[-1]]])
    for a, b in zip(starts, ends, strict=True):
        out.append((max(0, int(a) - 1), min(n - 1, int(b) + 1)))
    return out


def _sweep(tool: str, links: Sequence[tuple[str, _Link]], poses: np.ndarray, times: np.ndarray,
           obstacles: Mapping[str, _Obstacle], ends: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]],
           options: PartCheckOptions) -> ToolHit | None:
    """The first hit of the tool (`links`, flange frame) moved through `poses` (N x 4 x 4, in
    the obstacles' frame) on `obstacles` (poses in that frame; identity for a moving one)."""
    if not obstacles:
        return None
    radius = max(s.radius for _, s in links)
    margin = options.deviation + step_bound(poses, radius)
    boxes = {k: world_box(o.solid.corners, o.pose) for k, o in obstacles.items()}
    mask = np.zeros(len(poses), dtype=bool)
    for lo, hi in boxes.values():
        mask |= near_box(poses, radius, lo, hi, margin)
    for i0, i1 in _runs(mask):
        keep = [i0 + k for k in segments(poses[i0:i1 + 1], radius, options.deviation)]
        for a, b in zip(keep, [*keep[1:], keep[-1]], strict=True):
            m0, m1 = poses[a], poses[b]
            step = m0[:3, :3].T @ (m1[:3, 3] - m0[:3, 3])
            length = float(np.linalg.norm(step))
            w = step / length if length > 0 else np.array([0.0, 0.0, 1.0])
            inv0 = np.linalg.inv(m0)
            straight = _straight_ends(m0, m1, ends, options) if ends else set()
            hits = []
            for name, link in links:
                lo0, hi0 = world_box(link.corners, m0)
                lo1, hi1 = world_box(link.corners, m1)
                lo, hi = np.minimum(lo0, lo1) - options.deviation, np.maximum(hi0, hi1) + options.deviation
                for k, o in obstacles.items():
                    blo, bhi = boxes[k]
                    if np.any(lo > bhi) or np.any(blo > hi):
                        continue
                    if name != BODY and straight.intersection(o.grasp_ends):
                        continue
                    if _meets(link.solid, o.solid, inv0 @ o.pose, w, length):
                        hits.append(_locate(tool, name, link, k, o, poses, times, a, b))
            if hits:  # the earliest contact of the segment, the deepest at that instant
                return min(hits, key=lambda h: (h.after, -h.depth))
    return None


def _locate(tool: str, name: str, link: _Link, other: str, o: _Obstacle, poses: np.ndarray, times: np.ndarray,
            a: int, b: int) -> ToolHit:
    """Time and depth of a hit in the segment a..b, as `part_check._locate` finds them."""
    req = fcl.CollisionRequest(num_max_contacts=16, enable_contact=True)
    first, fallback = a, 0.0
    for i in range(a, b + 1):
        res = fcl.CollisionResult()
        if fcl.collide(link.solid.at(poses[i]), o.solid.at(o.pose), req, res):
            first, fallback = i, max((c.penetration_depth for c in res.contacts), default=0.0)
            break
    idx = sorted({first, *np.linspace(a, b, min(24, b - a + 1)).round().astype(int).tolist()})
    placed = o.mesh.copy().apply_transform(o.pose)
    # samples of the segment where the meshes share no solid give 0, not FCL's depth (which is
    # only the answer where no sample's intersection can be computed, e.g. a non-manifold mesh)
    depth = max(overlap_depth(link.mesh.copy().apply_transform(poses[i]), placed, 0.0) for i in idx) or fallback
    return ToolHit(tool, name, other, depth, float(times[first]), float(times[max(a, first - 1)]))
