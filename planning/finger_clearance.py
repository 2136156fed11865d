"""Closed gripper fingers at a part's assembled pose, against the parts present (plan time).

The twin sweeps a Robotiq 2F-85's finger links, closed to the grasp width, along the held
part's final approach against every part present (`abilities.sim.tool_check`): a link may
touch a part (a mate of the held part included) only within the design's penetration
tolerance. Plan time asks the same question where it matters most, at the end of that
approach: the fingers closed to the width of the part at its grasp (the part's extent along
the TCP y through the TCP, `abilities.sim.grasp_check.closing_width`), posed by the twin's
finger model (`abilities.sim.fingers.finger_objects`, the airo-models URDF's linkage, turned
by `motion_planner.collision.robotiq_2f85_mount`), tested with FCL against each part's mesh
as the feasibility check prepares it, shrunk by the design's tolerance
(`planning.feasibility.DEFAULT_TOLERANCE_RATIO` of the smallest part's diagonal, the twin's);
the depth of a hit is the thickness of the link's and the unshrunk part's common solid
(`planning.sweep.overlap_depth`, manifold3d), as the twin reports it.

Used by the reachability check (`planning.reachability`: a place, press or transfer whose
closed fingers go into a part present fails there, as `FingersCollide`) and by grasp
generation (`planning.grasps`, the fallback grasp in `planning.tool_matching`: a grasp is
chosen whose closed fingers clear the other parts). Only a 2F-85 is modelled; for any other
gripper nothing is checked. Lengths [m], poses 4 x 4 in one frame (cell or assembly).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cached_property, partial
from pathlib import Path

import numpy as np
import trimesh

from fcm.design import Design
from fcm.pose import Pose

TCP_DEPTH_2F85 = 0.15
"""Flange-to-TCP distance [m] along the flange z assumed for a 2F-85 where no cell gives its
TCP (grasp generation at import): the examples' cells' (the open pads' tips sit 0.9 mm short
of it; closed to 8 mm they reach 13.2 mm beyond it)."""


def is_2f85(model: str, kind: str = "gripper", mesh: str | None = None) -> bool:
    """Whether a gripper of `model` is a Robotiq 2F-85 the finger model stands for (the twin's
    test: no mesh of its own, `2f` or `robotiq` in the model name)."""
    m = model.lower().replace("-", "_")
    return kind == "gripper" and not mesh and ("2f" in m or "robotiq" in m)


@dataclass(frozen=True)
class FingerClash:
    """Finger link `finger` closed to `width` [m] penetrates `part` (a part id, or `jig <id>`) by `depth` [m]."""

    finger: str
    part: str
    depth: float
    width: float


class FingersCollide(Exception):
    """The fingers of `tool` on `robot`, closed on `held` at its assembled pose, go into a part
    present: `clash` is the deepest link; `pairs` is ((tool, part),) as the motion planner's
    failures name colliding objects."""

    def __init__(self, robot: str, tool: str, held: str, clash: FingerClash) -> None:
        super().__init__(f"{robot}: the fingers of tool '{tool}' closed on part '{held}' "
                         f"({clash.width * 1000:.1f} mm) at its assembled pose: finger '{clash.finger}' penetrates "
                         f"{_named(clash.part)} by {clash.depth * 1000:.1f} mm (allowed: the design's tolerance); "
                         f"grasp '{held}' where the closed fingers clear the parts present (toward its free end)")
        self.robot, self.tool, self.held, self.clash = robot, tool, held, clash
        self.pairs = ((tool, clash.part.removeprefix("jig ")),)


class FingerClearance:
    """The design's parts ready for closed-finger tests (meshes prepared on first use, once;
    a part's BVH when a finger's box first meets it)."""

    def __init__(self, design: Design, design_file: Path | None) -> None:
        self.design, self.design_file = design, design_file
        self._bvh: dict[str, object] = {}

    @cached_property
    def local(self) -> dict[str, trimesh.Trimesh]:
        """Each part's prepared mesh (`planning.part_shapes`, the feasibility check's) in its own frame [m]."""
        from planning.part_shapes import PartShapes

        meshes = PartShapes(self.design, self.design_file).meshes  # assembly frame
        return {p.id: meshes[p.id].copy().apply_transform(p.pose.inverse().matrix()) for p in self.design.parts}

    @cached_property
    def tolerance(self) -> float:
        """The design's penetration tolerance [m]: `DEFAULT_TOLERANCE_RATIO` of the smallest part's diagonal."""
        from planning.feasibility import DEFAULT_TOLERANCE_RATIO

        return DEFAULT_TOLERANCE_RATIO * min(float(np.linalg.norm(m.extents)) for m in self.local.values())

    def _model(self, part: str) -> object:
        if part not in self._bvh:
            from planning.liaison import fcl_model
            from planning.mesh_prep import shrink

            self._bvh[part] = fcl_model(shrink(self.local[part], self.tolerance))
        return self._bvh[part]

    def _object(self, part: str, pose: np.ndarray) -> object:
        """`part`'s shrunk BVH as an FCL object at `pose` (4x4)."""
        import fcl

        return fcl.CollisionObject(self._model(part), fcl.Transform(pose[:3, :3], pose[:3, 3]))

    def _placed(self, part: str, pose: np.ndarray) -> trimesh.Trimesh:
        """`part`'s prepared (unshrunk) mesh placed at `pose` (4x4), for the depth."""
        return self.local[part].copy().apply_transform(pose)

    def width(self, part: str, part_pose: np.ndarray, tcp: np.ndarray) -> float | None:
        """The closing width [m] on `part` at `part_pose` with the TCP at `tcp` (the twin's
        `closing_width`), or None when the fingers' line misses it."""
        from abilities.sim.grasp_check import closing_width

        return closing_width(self.local[part], Pose.from_matrix(part_pose), Pose.from_matrix(tcp))

    def clashes(self, width: float, tcp: np.ndarray, flange: np.ndarray, parts: Mapping[str, np.ndarray],
                boxes: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None, exact: bool = True) -> list[FingerClash]:
        """The finger links of a 2F-85 with its TCP at `tcp` (flange frame), closed to `width`
        [m], on the flange at `flange`, that penetrate `parts` (id -> pose, the flange's frame)
        beyond the tolerance, or `boxes` (name -> (extents [m], pose of the box's centre), not
        shrunk: the jigs' stand-ins, as the twin's tool check has them); deepest first.
        `exact=False`: the depth is FCL's deepest contact, not manifold3d's (a yes/no search)."""
        import fcl

        from abilities.sim.fingers import (
            finger_meshes,
            finger_objects,
            finger_poses,
            link_mesh,
            max_opening,
        )
        from planning.sweep import overlap_depth

        w = min(float(width), max_opening())
        objects = finger_objects(w, tcp, flange)
        bounds = {k: _box(link_mesh(k), flange @ m) for k, m in finger_poses(w, tcp).items()}
        posed: dict[str, trimesh.Trimesh] = {}
        req = fcl.CollisionRequest(num_max_contacts=16, enable_contact=True)
        out: list[FingerClash] = []

        def test(name: str, lo: np.ndarray, hi: np.ndarray, body: Callable[[], object],
                 solid: Callable[[], trimesh.Trimesh]) -> None:
            """Each link whose box meets (lo, hi) against `body()` (the FCL object, made on first
            need), a hit's depth from `solid()` (the obstacle's unshrunk mesh, placed)."""
            obj = None
            for link, fo in objects.items():
                flo, fhi = bounds[link]
                if np.any(flo > hi) or np.any(lo > fhi):
                    continue
                obj = obj or body()
                res = fcl.CollisionResult()
                if not fcl.collide(fo, obj, req, res):
                    continue
                d = max((c.penetration_depth for c in res.contacts), default=0.0)
                if exact:
                    if not posed:
                        posed.update({k: m.apply_transform(flange) for k, m in finger_meshes(w, tcp).items()})
                    d = overlap_depth(posed[link], solid(), d)
                out.append(FingerClash(link, name, d, float(width)))

        for pid, pose in parts.items():
            test(pid, *_box(self.local[pid], pose), partial(self._object, pid, pose), partial(self._placed, pid, pose))
        for name, (extents, pose) in (boxes or {}).items():
            box = trimesh.creation.box(extents=extents).apply_transform(pose)
            lo, hi = box.bounds
            test(name, lo, hi, partial(fcl.CollisionObject, fcl.Box(*[float(e) for e in extents]),
                                            fcl.Transform(pose[:3, :3], pose[:3, 3])), box.copy)
        return sorted(out, key=lambda c: -c.depth)


def _named(other: str) -> str:
    return other if other.startswith("jig ") else f"part '{other}'"


def _box(mesh: trimesh.Trimesh, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned box (lo, hi [m]) of `mesh`'s box moved by `pose` (4x4)."""
    from abilities.sim.part_check import world_box

    return world_box(trimesh.bounds.corners(mesh.bounds), pose)


_SHARED: dict[int, tuple[Design, FingerClearance]] = {}


def for_design(design: Design) -> FingerClearance:
    """One `FingerClearance` per design object (its meshes are prepared once), for callers
    that run once per sequence (tool matching's fallback grasp)."""
    hit = _SHARED.get(id(design))
    if hit is None or hit[0] is not design:
        if len(_SHARED) >= 8:
            _SHARED.clear()
        hit = _SHARED[id(design)] = (design, FingerClearance(design, design.source))
    return hit[1]


def lifted(design: Design, part: str, grasp: Pose, step: float = 0.001, steps: int = 100) -> Pose:
    """`grasp` (a 2F-85's TCP in `part`'s frame) moved back along its own -z (against the
    approach: toward the part's free end), `step` [m] at a time, to the first pose whose
    closed fingers (closed to the part's width along the TCP y there; TCP `TCP_DEPTH_2F85`
    from the flange) clear every other part of the assembled design; `grasp` itself when no
    such pose is on the part (the reachability check then names the clash)."""
    check = for_design(design)
    p = design.part(part)
    tcp = np.eye(4)
    tcp[2, 3] = TCP_DEPTH_2F85
    others = {o.id: o.pose.matrix() for o in design.parts if o.id != part}
    for k in range(steps + 1):
        g = grasp * Pose.translation(0.0, 0.0, -k * step)
        at = p.pose.matrix() @ g.matrix()
        width = check.width(part, p.pose.matrix(), at)
        if width is None:
            break  # the fingers' line has left the part
        if not check.clashes(width, tcp, at @ np.linalg.inv(tcp), others, exact=False):
            return g if k else grasp
    return grasp
