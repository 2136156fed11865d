"""The picture of a failing moment: what the twin looked like when an ability failed.

`describe(error, ability, t)` turns the typed error of a failed call (the motion planner's
`Unreachable`, `StartInCollision`, `GoalInCollision`, `NoPlan`, the twin's `MotionCollision`,
`SimError`) into a `Failure` (robot, target pose, colliding pairs, message). `picture(...)`
renders it from a camera framing the robot and the target: every part in its own colour,
colliding robot links and tools in red, colliding table, jigs and feeders in translucent
red (a robot inside the table shows through it), colliding parts keep their colour, the target pose as an axis triad (x red,
y green, z blue; 100 mm) on a white ball, shown through whatever hides it (x-ray, `XRAY`
opacity: v1's screw targets are under the table top). When every IK solution of the target collides
(`Unreachable` with colliding pairs), the robot is drawn at the solution closest to its
joints, the one it would have tried, so the collision shows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from abilities.motion_planner import MotionPlanner
from abilities.motion_planner.errors import GoalInCollision, NoPlan, StartInCollision, Unreachable
from abilities.motion_planner.ik import ik_solutions, ur_ik
from abilities.sim.errors import (
    FingerCollision,
    InsertionFailed,
    MotionCollision,
    PartCollision,
    ToolCollision,
)
from abilities.sim.render import CameraView, framing_view, free_camera, renderer
from abilities.sim.scene import CellScene
from fcm.pose import Pose

PART_COLOURS = [(0.90, 0.40, 0.10), (0.20, 0.60, 0.95), (0.30, 0.75, 0.30), (0.85, 0.25, 0.75),
                (0.95, 0.80, 0.15), (0.20, 0.80, 0.80), (0.60, 0.40, 0.20), (0.55, 0.55, 0.95)]
"""Distinct RGB colours for parts, in design order (repeating)."""
HIT_RGBA = (0.95, 0.05, 0.05, 1.0)
"""Colliding robot links and tools."""
HIT_FIXTURE_RGBA = (0.95, 0.25, 0.25, 0.35)
"""Colliding table, jigs and feeders: translucent, so what is inside them shows."""
AXIS = 0.10
"""Length of the target's axes [m]."""
XRAY = 0.7
"""Opacity of the target drawn over what hides it."""


@dataclass(frozen=True)
class Failure:
    """A failed ability call at simulated `time` [s]: `robot` (if one), `target` (TCP pose
    in the cell frame [m], if one), the colliding object `pairs`, `joints` [rad] the
    picture shows the robot at (None: where it is), and the parts it `held` (they move with
    its flange to those joints)."""

    time: float
    ability: str
    message: str
    kind: str
    robot: str | None = None
    target: Pose | None = None
    pairs: tuple[tuple[str, str], ...] = ()
    joints: tuple[float, ...] | None = None
    held: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        t = self.target
        return {"time": self.time, "ability": self.ability, "kind": self.kind, "message": self.message,
                "robot": self.robot, "pairs": [list(p) for p in self.pairs],
                "target": None if t is None else {"position": list(t.position), "quaternion": list(t.quaternion)},
                "joints": None if self.joints is None else list(self.joints), "held": list(self.held)}


def describe(error: BaseException, ability: str, t: float, planner: MotionPlanner,
             current: dict[str, np.ndarray]) -> Failure:
    """The `Failure` of `error` raised by `ability` at `t` [s]; `current` are the robots' joints."""
    robot = getattr(error, "robot", None)
    target: Pose | None = None
    pairs: tuple[tuple[str, str], ...] = ()
    joints: tuple[float, ...] | None = None
    if isinstance(error, Unreachable):
        target, pairs = error.target, error.colliding
        if pairs and robot in planner.kin:
            joints = _attempted(planner, robot, target, current[robot])
    elif isinstance(error, NoPlan) and isinstance(error.target, Pose):
        target = error.target
    elif isinstance(error, GoalInCollision):
        pairs, joints = error.pairs, tuple(error.q_goal)
    elif isinstance(error, StartInCollision | MotionCollision | PartCollision | FingerCollision | ToolCollision
                    | InsertionFailed):
        pairs = tuple(error.pairs)
    else:  # a plan-time check's error naming its objects (planning.finger_clearance.FingersCollide)
        pairs = tuple(getattr(error, "pairs", ()) or ())
    return Failure(time=t, ability=ability, message=str(error), kind=type(error).__name__,
                   robot=robot if isinstance(robot, str) else None, target=target, pairs=pairs, joints=joints)


def _attempted(planner: MotionPlanner, robot: str, target: Pose, q: np.ndarray) -> tuple[float, ...] | None:
    k = planner.kin[robot]
    flange = k.flange_target(target.matrix())
    sols = ik_solutions(flange, k.limits, q, raw=ur_ik(flange, q6_ref=float(q[5])))
    return None if not sols else tuple(float(v) for v in sols[0])


def geoms_of(scene: CellScene, name: str) -> list[int]:
    """The geoms a collision-world object name stands for: a robot link (`ur_left/forearm_link`),
    a tool, the table, a jig, a feeder, a part or a screw id."""
    m = scene.model
    out: list[int] = []
    for g in range(m.ngeom):
        gname, body = m.geom(g).name, m.body(int(m.geom_bodyid[g])).name
        if body == name or gname in (name, f"part/{name}", f"jig/{name}", f"feeder/{name}") \
                or gname.startswith((f"{name}/", f"screw/{name}/")) or gname.endswith((f"/tool/{name}", f"/tool/{name}/bit")):
            out.append(g)
    return out


def picture(scene: CellScene, failure: Failure, width: int = 960, height: int = 720) -> np.ndarray:
    """The scene as it is now (the twin at the failing moment) with the failure drawn, as an
    (H, W, 3) uint8 image. The scene's colours and joints are put back afterwards."""
    m = scene.model
    saved_rgba = m.geom_rgba.copy()
    d = scene.data
    saved_q, saved_mocap = d.qpos.copy(), (d.mocap_pos.copy(), d.mocap_quat.copy())
    try:
        if scene.design is not None:
            for i, p in enumerate(scene.design.parts):
                for g in scene.mocap_geoms.get(f"part/{p.id}", []):
                    if m.geom_rgba[g][3] > 0:
                        m.geom_rgba[g] = (*PART_COLOURS[i % len(PART_COLOURS)], 1.0)
        if failure.joints is not None and failure.robot is not None:
            _move_robot(scene, failure.robot, failure.joints, failure.held)
        parts = set() if scene.design is None else {p.id for p in scene.design.parts}
        for name in {n for pair in failure.pairs for n in pair} - parts:
            for g in geoms_of(scene, name):
                if m.geom_rgba[g][3] > 0:
                    fixed = m.body_weldid[m.geom_bodyid[g]] == 0
                    m.geom_rgba[g] = HIT_FIXTURE_RGBA if fixed else HIT_RGBA
        scene.forward()
        r = renderer(scene, width, height)
        try:
            r.update_scene(scene.data, camera=free_camera(scene, failure_view(scene, failure)))
            if failure.target is None:
                return r.render().copy()
            _draw_target(r.scene, failure.target)
            return _xray(r, failure.target, r.render().copy())
        finally:
            r.close()
    finally:
        m.geom_rgba[:] = saved_rgba
        d.qpos[:] = saved_q
        d.mocap_pos[:], d.mocap_quat[:] = saved_mocap
        scene.forward()


def _move_robot(scene: CellScene, robot: str, joints: tuple[float, ...], held: tuple[str, ...]) -> None:
    """`robot` to `joints` [rad]; the parts it holds and a screw on its bit move with its flange."""
    scene.forward()
    before = scene.flange_pose(robot)
    tool = scene.cell.robot(robot).tool
    names = [f"part/{p}" for p in held] + ([f"bit/{tool}"] if tool else [])
    carried = {n: scene.body_pose(n) for n in names if n in scene.mocap
               and any(scene.model.geom_rgba[g][3] > 0 for g in scene.mocap_geoms[n])}
    scene.set_joints(robot, list(joints))
    scene.forward()
    move = scene.flange_pose(robot) * before.inverse()
    for name, pose in carried.items():  # mocap poses only: the picture's colours stay
        k = scene.mocap[name]
        moved = move * pose
        scene.data.mocap_pos[k], scene.data.mocap_quat[k] = moved.position, moved.quaternion
    scene.forward()


def failure_view(scene: CellScene, failure: Failure) -> CameraView:
    """The camera of the picture: framing the target, the robot's TCP (after `scene` is put
    at the failure's joints) and a point 0.3 m above its base, with a margin of 1.6."""
    points: list[tuple[float, float, float]] = []
    if failure.target is not None:
        points.append(failure.target.position)
    if failure.robot is not None:
        points.append(scene.tcp_pose(failure.robot).position)
        base = scene.cell.robot(failure.robot).base.position
        points.append((base[0], base[1], base[2] + 0.3))
    return framing_view(scene, points or None, margin=1.6)


def _xray(r: mujoco.Renderer, target: Pose, image: np.ndarray) -> np.ndarray:
    """`image` with the target drawn over it at `XRAY` opacity where the scene hides it (a
    target inside the table, a part or a robot): the target alone is rendered on an empty
    scene, and its pixels are those that differ from the empty scene's."""
    scn = r.scene
    scn.ngeom = 0
    empty = r.render().astype(np.float32)
    _draw_target(scn, target)
    alone = r.render().astype(np.float32)
    mask = np.any(alone != empty, axis=2)
    out = image.astype(np.float32)
    out[mask] = XRAY * alone[mask] + (1 - XRAY) * out[mask]
    return out.round().astype(np.uint8)


def _draw_target(scn: mujoco.MjvScene, target: Pose) -> None:
    mat = target.matrix()
    origin = mat[:3, 3]
    for axis, rgba in ((0, (1, 0, 0, 1)), (1, (0, 0.8, 0, 1)), (2, (0, 0.3, 1, 1))):
        if scn.ngeom >= scn.maxgeom:
            return
        g = scn.geoms[scn.ngeom]
        mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(),
                            np.asarray(rgba, dtype=np.float32))
        mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, 0.006, origin, origin + AXIS * mat[:3, axis])
        scn.ngeom += 1
    if scn.ngeom < scn.maxgeom:
        mujoco.mjv_initGeom(scn.geoms[scn.ngeom], mujoco.mjtGeom.mjGEOM_SPHERE, np.array([0.008, 0, 0]), origin,
                            np.eye(3).ravel(), np.array([1, 1, 1, 1], dtype=np.float32))
        scn.ngeom += 1
