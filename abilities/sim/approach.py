"""The final approach of a held part, found in the twin and run through the insertion physics.

`execute_trajectory` calls `final_approach_check` before it runs a trajectory (the hook of
`insertion.py`). A trajectory is a final approach when the robot holds a part and the
motion carries it

* in a straight line (within `straight` [m]) at a fixed orientation (within `turn` [rad]),
* along one of the part's insertion directions (`SimContext.insertion_directions`, within
  the held-part check's `direction_angle`),
* to within `capture` [m] and `capture_angle` [rad] of its assembled pose (a target off by
  more than the clearance is still an approach, and jams).

That is the last linear move of `place`, `press` and `transfer`. Its outcome is the
`Insertion` of `insertion.simulate`, against every part that stands still (not held by a
robot), the jigs (the planner's stand-in boxes) and the table, with the part's tolerance the
smallest `Joint.tolerance` of its joints to those parts. A press fit's interference
(`FeasibilityChecker.assembled_overlaps` of a `press_fit` joint) is relieved from the
static part, so the press, not the shell, makes it; any other joint whose parts overlap in
the design (an oversized peg) is resisted.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from abilities.sim.insertion import Insertion, Solid, simulate
from abilities.sim.part_check import dh_fk_many, rotation_angle
from abilities.sim.shells import box_solid
from fcm.cell import jig_box_centre
from fcm.pose import Pose

if TYPE_CHECKING:
    from abilities.sim.services import SimServices


@dataclass(frozen=True)
class ApproachOptions:
    """What counts as a final approach: `straight` [m], `turn` [rad], `capture` [m],
    `capture_angle` [rad] (see the module docstring)."""

    straight: float = 5e-4
    turn: float = 0.0175
    capture: float = 0.01
    capture_angle: float = 0.0875


def approach_axis(poses: np.ndarray, target: np.ndarray, directions: list[np.ndarray], direction_angle: float,
                  o: ApproachOptions) -> np.ndarray | None:
    """The insertion direction (unit, cell frame) along which `poses` (N x 4 x 4) are a final
    approach to `target` (4x4), or None."""
    start, end = poses[0, :3, 3], poses[-1, :3, 3]
    d = end - start
    length = float(np.linalg.norm(d))
    if length <= 0 or float(np.linalg.norm(end - target[:3, 3])) > o.capture:
        return None
    if rotation_angle(poses[-1, :3, :3].T @ target[:3, :3]) > o.capture_angle:
        return None
    u = d / length
    axis = next((np.asarray(a, dtype=float) for a in directions if float(np.dot(u, a)) >= np.cos(direction_angle)), None)
    if axis is None:
        return None
    rel = np.einsum("ji,njk->nik", poses[0, :3, :3], poses[:, :3, :3])
    if np.any(rotation_angle(rel) > o.turn):
        return None
    off = poses[:, :3, 3] - start
    off = off - np.outer(off @ u, u)
    if float(np.max(np.linalg.norm(off, axis=1))) > o.straight:
        return None
    return axis


def final_approach_check(services: SimServices, robot: str, times: np.ndarray, positions: np.ndarray,
                         t: float) -> Insertion | None:
    """The simulated insertion of the part `robot` holds, if the trajectory (`times` [s] from
    `t`, `positions` N x 6 [rad]) is its final approach; else None."""
    twin, ctx = services.twin, services.ctx
    held = [p for p in twin.parts.values() if p.robot == robot]
    if len(held) != 1 or len(times) < 2:
        return None
    p = held[0]
    poses = twin.kin[robot].base @ dh_fk_many(positions) @ p.offset.matrix()
    target = ctx.part_assembly_pose(p.id).matrix()
    dirs = [np.asarray(d, dtype=float) for d in ctx.insertion_directions(p.id)]
    axis = approach_axis(poses, target, dirs, services.options.parts.direction_angle, services.options.approach)
    if axis is None:
        return None
    geo = services.part_geometry()
    statics: dict[str, Solid] = {}
    tolerances = []
    for pid, q in twin.parts.items():
        if q.robot is not None:
            continue
        joints = [j for j in ctx.design.joints if set(j.parts) == {p.id, pid}]
        relief = geo.overlaps.get(frozenset((p.id, pid)), 0.0) if any(j.type == "press_fit" for j in joints) else 0.0
        statics[pid] = Solid(geo.solid(pid, relief).mesh, twin.part_pose(pid, t).matrix())
        tolerances += [j.tolerance for j in joints]
    tol = geo.tolerance
    jb = services.options.jig_box
    boxes = {f"jig {j.id}": box_solid(jig_box_centre(j.pose, jb).matrix(),
                                      (jb[0] - 2 * tol, jb[1] - 2 * tol, jb[2] - 2 * tol)) for j in ctx.cell.jigs}
    table = ctx.cell.table
    boxes["table"] = box_solid((table.pose * Pose.translation(0, 0, -table.size[2] / 2 - tol)).matrix(),
                               (float(table.size[0]), float(table.size[1]), float(table.size[2])))
    tolerance = min(tolerances) if tolerances else 5e-4
    return simulate(p.id, Solid(geo.solid(p.id).mesh, target), poses, times, target, axis, statics, boxes, tolerance,
                    services.options.insertion)
