"""The grasp part of a motion: the one part an open gripper's fingers may enter on it.

The tool check (`tool_check.py`) lets the finger links of a gripper that holds nothing
penetrate one part on the straight approach to a grasp and on the straight retreat after a
release, and no other part. Which part, from the twin's own state [m, rad, cell frame]:

* at the motion's **start**, the part this robot's gripper **released last** (`TwinState.
  released`, recorded by `gripper_open` with the flange pose then), if the motion starts
  where it was released (`RELEASE_DISTANCE`, `RELEASE_ANGLE`) and the part stands free;
* at the motion's **end**, the part the gripper is **about to grasp**: a PL program names it
  only at the `gripper_close` that follows, so it is the free part one of whose known grasps
  the end TCP is at (position within `grasp_tolerance`, TCP z within `GRASP_ANGLE`; the
  nearest): the grasps of the BOP's pick and transfer operations by this gripper (`grasp`,
  relative to the part) and the tooling database's grasps of the gripper's model for the
  part's model, each carried by the part's pose now. If none is there: among the free parts
  with no known grasp (no BOP, no tooling entry for them), the one whose bounding box is
  nearest the end TCP, within `grasp_tolerance` (ties: the box centre nearest) - one part,
  never all parts near it; a part with known grasps is grasped only at them.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from abilities.sim.part_check import rotation_angle
from fcm.cell import Tool
from fcm.pose import Pose

if TYPE_CHECKING:
    from abilities.sim.services import SimServices

GRASP_ANGLE = 0.087
"""[rad] (5 deg) the end TCP's z may turn from a known grasp's (a settled part tilts up to 2 deg)."""
RELEASE_DISTANCE = 1e-3
"""[m] a motion starts at the release if its start flange is this close to the flange then."""
RELEASE_ANGLE = 0.0175
"""[rad] (1 deg) and turned at most this much from it."""


@dataclass(frozen=True)
class Release:
    """`gripper` (on the robot it is recorded for) let go of `part` with the flange at `flange` (4x4)."""

    gripper: str
    part: str
    flange: np.ndarray


_GRASPS: weakref.WeakKeyDictionary[SimServices, dict[str, dict[str, tuple[np.ndarray, ...]]]] = weakref.WeakKeyDictionary()
"""Per services object (one run), per tool id: the known grasps (built on first use)."""


def known_grasps(services: SimServices, tool: Tool) -> dict[str, tuple[np.ndarray, ...]]:
    """Part id -> the grasps (4x4, TCP relative to the part) known for `tool`: the BOP's pick
    and transfer operations by it, and the tooling database's for its model (built once)."""
    cache = _GRASPS.setdefault(services, {})
    if tool.id in cache:
        return cache[tool.id]
    ctx = services.ctx
    found: dict[str, list[np.ndarray]] = {}
    if ctx.bop is not None:
        for op in ctx.bop.operations:
            prm = op.parameters
            gripper = op.resources.get("gripper") or prm.get("gripper")
            if op.kind in ("pick", "transfer") and gripper == tool.id and prm.get("part") and "grasp" in prm:
                try:
                    found.setdefault(str(prm["part"]), []).append(Pose.model_validate(prm["grasp"]).matrix())
                except ValueError:
                    continue  # a malformed grasp is the planner's business; it names no grasp here
    if ctx.tooling is not None:
        model = tool.model.lower()
        for g in ctx.tooling.grippers:
            if g.model.lower() != model:
                continue
            for p in ctx.design.parts:
                for pose in g.grasps.get(p.model_name, ()):
                    found.setdefault(p.id, []).append(pose.matrix())
    cache[tool.id] = {k: tuple(v) for k, v in found.items()}
    return cache[tool.id]


def grasped_at(services: SimServices, tool: Tool, tcp: np.ndarray, t: float) -> str | None:
    """The free part the gripper `tool` would grasp with its TCP at `tcp` (4x4, cell frame)
    at time `t` [s] (see the module docstring), or None."""
    twin, tol = services.twin, services.options.grasp_tolerance
    free = [pid for pid, p in twin.parts.items() if p.robot is None]
    grasps = known_grasps(services, tool)
    best: tuple[float, str] | None = None
    for pid in free:
        pose = twin.part_pose(pid, t).matrix()
        for g in grasps.get(pid, ()):
            m = pose @ g
            d = float(np.linalg.norm(m[:3, 3] - tcp[:3, 3]))
            turn = float(np.arccos(np.clip(np.dot(m[:3, 2], tcp[:3, 2]), -1.0, 1.0)))
            if d <= tol and turn <= GRASP_ANGLE and (best is None or d < best[0]):
                best = (d, pid)
    if best is not None:
        return best[1]
    near: list[tuple[float, float, str]] = []
    for pid in (q for q in free if q not in grasps):  # a part with known grasps is grasped at them only
        lo, hi = services.part_mesh(pid).bounds
        local = np.linalg.inv(twin.part_pose(pid, t).matrix()) @ tcp[:, 3]
        gap = float(np.linalg.norm(np.maximum(0.0, np.maximum(lo - local[:3], local[:3] - hi))))
        if gap <= tol:
            near.append((gap, float(np.linalg.norm(local[:3] - (lo + hi) / 2)), pid))
    return min(near)[2] if near else None


def released_at(services: SimServices, robot: str, tool: Tool, flange: np.ndarray) -> str | None:
    """The part `robot`'s gripper `tool` released last, if `flange` (4x4, cell frame) is where
    it released it and the part stands free now; else None."""
    rel = services.twin.released.get(robot)
    if rel is None or rel.gripper != tool.id:
        return None
    p = services.twin.parts.get(rel.part)
    if p is None or p.robot is not None:
        return None
    moved = float(np.linalg.norm(flange[:3, 3] - rel.flange[:3, 3]))
    turned = rotation_angle(rel.flange[:3, :3].T @ flange[:3, :3])
    return rel.part if moved <= RELEASE_DISTANCE and float(turned) <= RELEASE_ANGLE else None
