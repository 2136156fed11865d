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

The decisions themselves (`grasp_part_at`, `released_part`, `grasps_of`) take plain data, so
the motion planner's allowed contacts (`grasp_contacts`: from `SimServices.grasp_contacts` on
the planning state, and from the plan-time reachability walk, `planning/reachability.py`, on
its own cell state) follow the same rule as the tool check.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Container, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from abilities.sim.part_check import rotation_angle
from fcm.bop import BOP
from fcm.cell import Tool
from fcm.design import Design
from fcm.pose import Pose
from fcm.tooling import ToolingDatabase

if TYPE_CHECKING:
    from abilities.motion_planner import CellState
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

Bounds = Callable[[str], tuple[np.ndarray, np.ndarray]]
"""Part id -> its mesh's bounding box (lower, upper corner) [m] in the part's frame."""


def grasps_of(bop: BOP | None, tooling: ToolingDatabase | None, design: Design, tool: Tool) -> dict[str, tuple[np.ndarray, ...]]:
    """Part id -> the grasps (4x4, TCP relative to the part) known for `tool`: the BOP's pick
    and transfer operations by it, and the tooling database's for its model."""
    found: dict[str, list[np.ndarray]] = {}
    if bop is not None:
        for op in bop.operations:
            prm = op.parameters
            gripper = op.resources.get("gripper") or prm.get("gripper")
            if op.kind in ("pick", "transfer") and gripper == tool.id and prm.get("part") and "grasp" in prm:
                try:
                    found.setdefault(str(prm["part"]), []).append(Pose.model_validate(prm["grasp"]).matrix())
                except ValueError:
                    continue  # a malformed grasp is the planner's business; it names no grasp here
    if tooling is not None:
        model = tool.model.lower()
        for g in tooling.grippers:
            if g.model.lower() != model:
                continue
            for p in design.parts:
                for pose in g.grasps.get(p.model_name, ()):
                    found.setdefault(p.id, []).append(pose.matrix())
    return {k: tuple(v) for k, v in found.items()}


def known_grasps(services: SimServices, tool: Tool) -> dict[str, tuple[np.ndarray, ...]]:
    """`grasps_of` the run's BOP and tooling database for `tool` (built once per run)."""
    cache = _GRASPS.setdefault(services, {})
    if tool.id not in cache:
        ctx = services.ctx
        cache[tool.id] = grasps_of(ctx.bop, ctx.tooling, ctx.design, tool)
    return cache[tool.id]


def grasp_part_at(free: Mapping[str, np.ndarray], grasps: Mapping[str, Sequence[np.ndarray]], bounds: Bounds,
                  tcp: np.ndarray, tolerance: float) -> str | None:
    """The part a gripper would grasp with its TCP at `tcp` (4x4, cell frame), among the
    `free` parts (id -> pose, 4x4) with their known `grasps` (`grasps_of`): the one whose
    known grasp is within `tolerance` [m] and `GRASP_ANGLE`, the nearest; else, among the
    parts with no known grasp, the one whose box is nearest within `tolerance`; else None."""
    best: tuple[float, str] | None = None
    for pid, pose in free.items():
        for g in grasps.get(pid, ()):
            m = pose @ g
            d = float(np.linalg.norm(m[:3, 3] - tcp[:3, 3]))
            turn = float(np.arccos(np.clip(np.dot(m[:3, 2], tcp[:3, 2]), -1.0, 1.0)))
            if d <= tolerance and turn <= GRASP_ANGLE and (best is None or d < best[0]):
                best = (d, pid)
    if best is not None:
        return best[1]
    near: list[tuple[float, float, str]] = []
    for pid, pose in free.items():
        if pid in grasps:
            continue  # a part with known grasps is grasped at them only
        lo, hi = bounds(pid)
        local = np.linalg.inv(pose) @ tcp[:, 3]
        gap = float(np.linalg.norm(np.maximum(0.0, np.maximum(lo - local[:3], local[:3] - hi))))
        if gap <= tolerance:
            near.append((gap, float(np.linalg.norm(local[:3] - (lo + hi) / 2)), pid))
    return min(near)[2] if near else None


def released_part(release: Release | None, tool: str, free: Container[str], flange: np.ndarray) -> str | None:
    """The part of `release` (a robot's last) if the gripper `tool` let it go, it is among the
    `free` parts and `flange` (4x4, cell frame) is where it was let go; else None."""
    if release is None or release.gripper != tool or release.part not in free:
        return None
    moved = float(np.linalg.norm(flange[:3, 3] - release.flange[:3, 3]))
    turned = rotation_angle(release.flange[:3, :3].T @ flange[:3, :3])
    return release.part if moved <= RELEASE_DISTANCE and float(turned) <= RELEASE_ANGLE else None


def grasp_contacts(state: CellState, robot: str, tool: Tool | None, flange: np.ndarray, target: np.ndarray,
                   release: Release | None, grasps: Mapping[str, Sequence[np.ndarray]], bounds: Bounds,
                   tolerance: float, present: Container[str] | None = None) -> CellState:
    """The motion planner's `state` plus (gripper, part) allowed contacts for a motion of
    `robot` from the start `flange` (4x4, cell frame: its joints in `state`) to the TCP
    `target` (4x4), by the tool check's rule, while `tool` (a gripper) holds nothing: the
    part of `release` (the robot's last) if the motion starts where it was let go
    (`released_part`), and the part whose known `grasps` `target` is at (`grasp_part_at`,
    `tolerance` [m]). The free parts are `state`'s (those in `present`, if given), at its poses."""
    if tool is None or tool.kind != "gripper" or any(p.attached_to in (tool.id, robot) for p in state.parts):
        return state
    free = {p.id: p.pose.matrix() for p in state.parts
            if p.attached_to is None and (present is None or p.id in present)}
    ends = {released_part(release, tool.id, free, flange), grasp_part_at(free, grasps, bounds, target, tolerance)}
    extra = [(tool.id, pid) for pid in sorted(p for p in ends if p is not None)]
    return state.model_copy(update={"allowed_contacts": [*state.allowed_contacts, *extra]}) if extra else state


def grasped_at(services: SimServices, tool: Tool, tcp: np.ndarray, t: float) -> str | None:
    """The free part the gripper `tool` would grasp with its TCP at `tcp` (4x4, cell frame)
    at time `t` [s] (see the module docstring), or None."""
    twin = services.twin
    free = {pid: twin.part_pose(pid, t).matrix() for pid, p in twin.parts.items() if p.robot is None}
    return grasp_part_at(free, known_grasps(services, tool), lambda pid: services.part_mesh(pid).bounds, tcp,
                         services.options.grasp_tolerance)


def released_at(services: SimServices, robot: str, tool: Tool, flange: np.ndarray) -> str | None:
    """The part `robot`'s gripper `tool` released last, if `flange` (4x4, cell frame) is where
    it released it and the part stands free now; else None."""
    free = {pid for pid, p in services.twin.parts.items() if p.robot is None}
    return released_part(services.twin.released.get(robot), tool.id, free, flange)
