"""The collision world of one planning query, built from the cell and a `CellState`.

Static objects: the table, the jigs and screw feeders (boxes: the cell gives them no mesh),
the parts where they are now, every other robot (links, tool, held parts) at its current
joint vector, and the moving robot's fixed base. Moving objects: the moving robot's links
(airo-models collision meshes), its tool, and the parts attached to it (rigidly to the flange,
at the offset they have in the given state).

Allowed contacts: adjacent links (and the pairs `DEFAULT_ALLOWED_LINKS` that never collide), a robot base and the table, a held part and its gripper, a held part and the
jig it leaves (`held_in` while `attached_to`), and `CellState.allowed_contacts`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from itertools import combinations, pairwise

import fcl
import numpy as np
import pinocchio as pin

from abilities.motion_planner.coal_check import CoalChecker
from abilities.motion_planner.collision import Shape, box_shape, mesh_bvh, to_transform
from abilities.motion_planner.kinematics import RobotKinematics
from abilities.motion_planner.state import CellState, PartState
from fcm.cell import JIG_STAND_IN, Cell

LINKS: tuple[str, ...] = ("base_link_inertia", "shoulder_link", "upper_arm_link", "forearm_link",
                          "wrist_1_link", "wrist_2_link", "wrist_3_link")
"""UR5e links in chain order; link i rides on joint i (0 = the fixed base)."""

DEFAULT_ALLOWED_LINKS: tuple[tuple[str, str], ...] = (("forearm_link", "wrist_2_link"), ("wrist_1_link", "wrist_3_link"))
"""Non-adjacent link pairs never checked: in 20000 uniformly random configurations of a bare
arm (airo-models collision meshes) these two pairs never collided, while every other
non-adjacent pair did (61 to 4207 times): the method of MoveIt's setup assistant ("Never")."""


@dataclass(frozen=True)
class WorldOptions:
    """Sizes [m] of the stand-in boxes for jigs and screw feeders (the cell has no meshes for
    them). A jig box lies under the jig pose (top face at it); a feeder box lies along the
    feeder's +z (which points down into it)."""

    jig_box: tuple[float, float, float] = JIG_STAND_IN
    feeder_box: tuple[float, float, float] = (0.08, 0.08, 0.12)


@dataclass
class _Moving:
    name: str
    obj: fcl.CollisionObject
    joint: int
    local: np.ndarray  # placement in the joint frame
    geometry: fcl.CollisionGeometry


def _pair(a: str, b: str) -> frozenset[str]:
    return frozenset((a, b))


class CollisionWorld:
    """Static and moving fcl objects for planning `moving` (a robot id) from `state`."""

    def __init__(self, cell: Cell, kin: dict[str, RobotKinematics], state: CellState, moving: str,
                 options: WorldOptions | None = None) -> None:
        opts = options or WorldOptions()
        self.moving_robot = moving
        self.kin = kin[moving]
        self._static_shapes: list[tuple[str, fcl.CollisionGeometry, np.ndarray]] = []
        self._moving_shapes: list[tuple[str, fcl.CollisionGeometry, int, np.ndarray]] = []
        self.allowed: set[frozenset[str]] = {_pair(*p) for p in state.allowed_contacts}
        t = cell.table
        self._add_static("table", box_shape(t.size, _tz(-t.size[2] / 2)), t.pose.matrix())
        for j in cell.jigs:
            self._add_static(j.id, box_shape(opts.jig_box, _tz(-opts.jig_box[2] / 2)), j.pose.matrix())
        for f in cell.screw_feeders:
            self._add_static(f.id, box_shape(opts.feeder_box, _tz(opts.feeder_box[2] / 2)), f.pose.matrix())
        owner = {r.id: r.id for r in cell.robots} | {r.tool: r.id for r in cell.robots if r.tool}
        self.attached: list[str] = []
        for p in state.parts:
            shape = Shape(mesh_bvh(p.mesh, (p.scale,) * 3), np.eye(4))
            if p.attached_to is not None:
                robot = owner.get(p.attached_to)
                if robot is None:
                    raise KeyError(f"part '{p.id}': attached_to '{p.attached_to}' is no robot or tool; available: {', '.join(owner)}")
                tool = cell.robot(robot).tool
                self.allowed.add(_pair(p.id, tool or f"{robot}/wrist_3_link"))
                if p.held_in is not None:
                    self.allowed.add(_pair(p.id, p.held_in))
                if robot == moving:
                    self.attached.append(p.id)
                    continue
            self._add_static(p.id, shape, p.pose.matrix())
        for r in cell.robots:
            self.allowed.add(_pair(f"{r.id}/base_link_inertia", "table"))
            chain = [f"{r.id}/{link}" for link in LINKS] + ([r.tool] if r.tool else [])
            self.allowed.update(_pair(a, b) for a, b in pairwise(chain))
            self.allowed.update(_pair(f"{r.id}/{a}", f"{r.id}/{b}") for a, b in DEFAULT_ALLOWED_LINKS)
        # moving bodies
        self._cell, self._kin_all = cell, kin
        self._robot_static: dict[str, list[int]] = {}
        """Indices into the static objects of each other robot's bodies (`move_robot`)."""
        for rid, k in kin.items():
            q = np.asarray(state.robots[rid], dtype=float)
            placements = k.arm.joint_placements(q)
            attached = [p for p in state.parts if p.id in self.attached] if rid == moving else []
            for name, shape, joint, pre in self._bodies(k, q, placements, attached):
                if rid == moving and joint > 0:
                    self._moving_shapes.append((name, shape.geometry, joint, pre @ shape.local))
                else:
                    if rid != moving:
                        self._robot_static.setdefault(rid, []).append(len(self._static_shapes))
                    self._add_static(name, Shape(shape.geometry, pre @ shape.local), k.base_link @ placements[joint])
        # a pinocchio model whose root is the cell frame, with one frame per moving object
        self._model = pin.Model(self.kin.arm.model)
        self._model.jointPlacements[1] = pin.SE3(self.kin.base_link) * self._model.jointPlacements[1]
        self._frames = [self._model.addFrame(pin.Frame(f"body_{i}", joint, 0, pin.SE3(local), pin.FrameType.OP_FRAME))
                        for i, (_n, _g, joint, local) in enumerate(self._moving_shapes)]
        self._data = self._model.createData()
        names = [m[0] for m in self._moving_shapes]
        self.self_pairs = [(a, b) for a, b in combinations(range(len(names)), 2)
                           if _pair(names[a], names[b]) not in self.allowed]
        world_pairs = [(i, j) for i, m in enumerate(names) for j, (n, _g, _w) in enumerate(self._static_shapes)
                       if _pair(m, n) not in self.allowed]
        self.coal = CoalChecker(self._model, self._static_shapes, self._moving_shapes, world_pairs, self.self_pairs)
        self._fcl_built = False
        self._req = fcl.CollisionRequest()
        self._hit = False
        self.checks = 0

    @property
    def static(self) -> list[tuple[str, fcl.CollisionObject]]:
        """The static python-fcl objects (name, object), built on first use."""
        self._build_fcl()
        return self._static

    @property
    def moving(self) -> list[_Moving]:
        """The moving python-fcl objects, built on first use (placed by `set_q`)."""
        self._build_fcl()
        return self._moving

    def _build_fcl(self) -> None:
        """The python-fcl mirror of the world (objects, broad-phase managers), used only to
        name colliding pairs and by the independent checks `is_valid_fcl`/`is_valid_naive`:
        built on first use, as the validity check itself runs in coal."""
        if self._fcl_built:
            return
        self._fcl_built = True
        self._static = [(n, fcl.CollisionObject(g, to_transform(m))) for n, g, m in self._static_shapes]
        self._moving = [_Moving(n, fcl.CollisionObject(g, fcl.Transform()), j, local, g) for n, g, j, local in self._moving_shapes]
        # broad phase: moving objects grouped by their set of allowed static partners, one
        # manager pair (moving group, static objects they may hit) per group; self-collision:
        # each moving object against a manager of the later objects it may hit
        self._moving_mgrs: list[fcl.DynamicAABBTreeCollisionManager] = []
        self._world_checks: list[tuple[fcl.DynamicAABBTreeCollisionManager, fcl.DynamicAABBTreeCollisionManager]] = []
        groups: dict[frozenset[str], list[int]] = {}
        for i, m in enumerate(self._moving):
            excluded = frozenset(n for n, _o in self._static if _pair(m.name, n) in self.allowed)
            groups.setdefault(excluded, []).append(i)
        for excluded, members in groups.items():
            objs = [o for n, o in self._static if n not in excluded]
            if objs:
                self._world_checks.append((self._manager([self._moving[i].obj for i in members]), self._manager(objs)))
        self._self_checks: list[tuple[fcl.CollisionObject, fcl.DynamicAABBTreeCollisionManager]] = []
        pairs = set(self.self_pairs)
        for i, m in enumerate(self._moving):
            later = [self._moving[j].obj for j in range(i + 1, len(self._moving)) if (i, j) in pairs]
            if later:
                self._self_checks.append((m.obj, self._manager(later)))

    def _manager(self, objs: list[fcl.CollisionObject]) -> fcl.DynamicAABBTreeCollisionManager:
        mgr = fcl.DynamicAABBTreeCollisionManager()
        mgr.registerObjects(objs)
        mgr.setup()
        if any(o is m.obj for o in objs for m in self._moving):
            self._moving_mgrs.append(mgr)
        return mgr

    def _narrow(self, o1: fcl.CollisionObject, o2: fcl.CollisionObject, _d: object) -> bool:
        if fcl.collide(o1, o2, self._req, fcl.CollisionResult()):
            self._hit = True
            return True
        return False

    def _bodies(self, k: RobotKinematics, q: np.ndarray, placements: list[np.ndarray],
                attached: list[PartState]) -> list[tuple[str, Shape, int, np.ndarray]]:
        """A robot's bodies at joints `q` [rad] (`placements`: its joint frames): (name, shape,
        joint, placement in that joint's frame before the shape's own): links, tool, and the
        `attached` parts (rigidly on the flange, at the offset their poses give)."""
        f6 = np.linalg.inv(placements[6]) @ np.linalg.inv(k.base_link) @ k.flange(q)  # flange in joint-6 frame
        bodies: list[tuple[str, Shape, int, np.ndarray]] = []
        for lg in k.arm.links:
            geom = _sphere(lg.radius) if lg.radius is not None else mesh_bvh(lg.mesh or "", lg.scale)
            bodies.append((f"{k.id}/{lg.link}", Shape(geom, lg.placement), lg.joint, np.eye(4)))
        if k.tool is not None:
            for s in k.tool_shapes():
                bodies.append((k.tool.id, s, 6, f6))
        if attached:
            flange_inv = np.linalg.inv(k.flange(q))
            for p in attached:
                bodies.append((p.id, Shape(mesh_bvh(p.mesh, (p.scale,) * 3), flange_inv @ p.pose.matrix()), 6, f6))
        return bodies

    def _add_static(self, name: str, shape: Shape, world: np.ndarray) -> None:
        self._static_shapes.append((name, shape.geometry, world @ shape.local))

    def move_robot(self, robot_id: str, q: np.ndarray | list[float], parts: dict[str, np.ndarray]) -> None:
        """Place another robot (not the moving one) at joints `q` [rad] and the parts it
        carries at `parts` (id -> 4x4 cell pose): the world then equals one built from the
        state with those joints and poses (the same objects, pairs and allowed contacts,
        only placements change), without rebuilding it."""
        if robot_id == self.moving_robot or robot_id not in self._robot_static:
            raise KeyError(f"'{robot_id}' is not another robot of this world; others: {', '.join(self._robot_static)}")
        k = self._kin_all[robot_id]
        qa = np.asarray(q, dtype=float)
        placements = k.arm.joint_placements(qa)
        for i, (_name, shape, joint, pre) in zip(self._robot_static[robot_id], self._bodies(k, qa, placements, []), strict=True):
            self._place_static(i, (k.base_link @ placements[joint]) @ (pre @ shape.local))
        index = {n: i for i, (n, _g, _m) in enumerate(self._static_shapes)}
        for pid, m in parts.items():
            if pid not in index or pid in self.attached:
                raise KeyError(f"part '{pid}' is not a static object of this world")
            self._place_static(index[pid], np.asarray(m, dtype=float) @ np.eye(4))

    def _place_static(self, i: int, pose: np.ndarray) -> None:
        name, geom, _old = self._static_shapes[i]
        self._static_shapes[i] = (name, geom, pose)
        self.coal.place_static(i, pose)
        self._fcl_built = False

    # -- queries -------------------------------------------------------------------------
    def set_q(self, q: np.ndarray) -> None:
        """Place the moving robot at `q` [rad]."""
        pin.framesForwardKinematics(self._model, self._data, q)
        omf = self._data.oMf
        for m, f in zip(self.moving, self._frames, strict=True):
            placement = omf[f]
            m.obj.setRotation(placement.rotation)
            m.obj.setTranslation(placement.translation)

    def is_valid(self, q: np.ndarray) -> bool:
        """True when the moving robot at `q` [rad] touches nothing it may not: one C++ call
        (coal through pinocchio: FK, placements, every pair not allowed, the first hit stops)."""
        self.checks += 1
        return self.coal.valid(q)

    def states_valid(self, states: np.ndarray) -> bool:
        """True when every row of `states` (N x 6) [rad] is valid (`is_valid`), checked in
        row order in one C++ call that stops at the first invalid row."""
        bad = self.coal.first_invalid(states)
        self.checks += len(states) if bad is None else bad + 1
        return bad is None

    def is_valid_fcl(self, q: np.ndarray) -> bool:
        """The same answer as `is_valid` with python-fcl (broad phase, narrow phase on
        overlapping bounding boxes, the first hit stops): an independent implementation, used
        for the dense re-check of bench/planning.py."""
        self.checks += 1
        self.set_q(q)
        for mgr in self._moving_mgrs:
            mgr.update()
        self._hit = False
        narrow = self._narrow
        for mov, stat in self._world_checks:
            mov.collide(stat, None, narrow)
            if self._hit:
                return False
        for obj, mgr in self._self_checks:
            mgr.collide(obj, None, narrow)
            if self._hit:
                return False
        return True

    def is_valid_naive(self, q: np.ndarray) -> bool:
        """The same answer as `is_valid`, by testing every moving object against every static
        object and every moving pair with no broad phase (the baseline of bench/planning.py)."""
        self.checks += 1
        self.set_q(q)
        return not self.colliding_pairs(q, first=True, place=False)

    def colliding_pairs(self, q: np.ndarray, first: bool = False, place: bool = True) -> list[tuple[str, str]]:
        """Every colliding (moving, other) pair not allowed, by name, at `q` [rad]."""
        if place:
            self.set_q(q)
        req, out = self._req, []
        for a, b in self.self_pairs:
            if fcl.collide(self.moving[a].obj, self.moving[b].obj, req, fcl.CollisionResult()):
                out.append((self.moving[a].name, self.moving[b].name))
                if first:
                    return out
        for m in self.moving:
            for name, o in self.static:
                if _pair(m.name, name) in self.allowed:
                    continue
                if fcl.collide(m.obj, o, req, fcl.CollisionResult()):
                    out.append((m.name, name))
                    if first:
                        return out
        return out


@cache
def _sphere(radius: float) -> fcl.Sphere:
    return fcl.Sphere(radius)


def _tz(z: float) -> np.ndarray:
    m = np.eye(4)
    m[2, 3] = z
    return m

