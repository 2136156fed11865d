"""The gripper and screwdriver abilities of the twin (a mixin of `SimServices`): grasping
(with the grasp-width check, `grasp_check.py`), releasing (with the support settle,
`settle.py`), the press check, picking and driving screws (with the screw-axis check)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import trimesh

from abilities.registry import did_you_mean
from abilities.sim.context import SimContext, UnknownName
from abilities.sim.errors import FingerCollision, SimError, ToolCollision, Unsupported
from abilities.sim.finger_motion import finger_sweep
from abilities.sim.fingers import finger_hits, finger_meshes, finger_objects, max_opening
from abilities.sim.grasp_check import closing_width, stroke
from abilities.sim.grasp_part import Release
from abilities.sim.scene import screw_size
from abilities.sim.settle import release_check
from abilities.sim.tool_check import is_2f85
from abilities.sim.twin import PartInstance, TwinState
from fcm.cell import Tool, jig_box_centre
from fcm.pose import Pose

if TYPE_CHECKING:
    from abilities.sim.services import SimOptions, SimServices

Result = tuple[Any, float]


class ToolServices:
    """Handlers `do_<ability>(args, t) -> (value, duration)`; `SimServices` provides the
    attributes and helpers declared here."""

    ctx: SimContext
    twin: TwinState
    options: SimOptions

    def _nominal(self, name: str) -> float:
        raise NotImplementedError

    def _tool(self, tool_id: str, kind: str, ability: str) -> tuple[Tool, str]:
        raise NotImplementedError

    def _present(self, part: str) -> PartInstance:
        raise NotImplementedError

    def _gap(self, part: str, pose: Pose, point: np.ndarray) -> float:
        raise NotImplementedError

    def part_mesh(self, part: str) -> trimesh.Trimesh:
        raise NotImplementedError

    def do_gripper_close(self, a: Mapping[str, Any], t: float) -> Result:
        tool, robot = self._tool(a["gripper"], "gripper", "gripper_close")
        p = self._present(a["part"])
        if p.tool is not None:
            raise SimError("gripper_close", f"part '{p.id}' is already held by '{p.tool}'")
        held = self.twin.held_by(tool.id)
        if held:
            raise SimError("gripper_close", f"gripper '{tool.id}' already holds part '{held[0]}'")
        gap = self._gap(p.id, self.twin.part_pose(p.id, t), np.asarray(self.twin.tcp(robot, t).position))
        if gap > self.options.grasp_tolerance:
            raise SimError("gripper_close", f"gripper '{tool.id}' closed {gap * 1000:.0f} mm away from part '{p.id}' "
                           f"(tolerance {self.options.grasp_tolerance * 1000:.0f} mm); move its TCP to the grasp first")
        if self.options.check_width:
            pose = self.twin.part_pose(p.id, t)
            width = closing_width(self.part_mesh(p.id), pose, self.twin.tcp(robot, t))
            if width is None:
                raise SimError("gripper_close", f"gripper '{tool.id}' closed on nothing: the line between its fingers "
                               f"(TCP y) misses part '{p.id}'")
            limit = stroke(tool.model, self.ctx.tooling)
            if limit is not None and width > limit:
                raise SimError("gripper_close", f"part '{p.id}' is {width * 1000:.1f} mm wide between the fingers of "
                               f"'{tool.id}' (TCP y), more than its {limit * 1000:g} mm stroke")
            if self.options.check_fingers and is_2f85(tool):
                self._check_fingers(tool, robot, p.id, width, t)
                self._sweep_fingers("gripper_close", tool, robot, p.id, max_opening(), width, t)
            self.twin.finger_width[tool.id] = width
        self.twin.attach(p.id, robot, tool.id, t)
        self.twin.released.pop(robot, None)
        return None, self._nominal("gripper_close")

    def _check_fingers(self, tool: Tool, robot: str, part: str, width: float, t: float) -> None:
        """The 2F-85's finger links closed to `width` [m] at the grasp must not penetrate the
        other parts or the jigs, nor `part` outside the pads (`fingers.py`)."""
        flange = self.twin.flange(robot, t).matrix()
        opened = min(width, max_opening())
        fingers = {k: m.apply_transform(flange) for k, m in finger_meshes(opened, tool.tcp.matrix()).items()}
        geo = cast("SimServices", self).part_geometry()
        poses = {pid: self.twin.part_pose(pid, t).matrix() for pid, q in self.twin.parts.items() if q.robot is None}
        parts = {pid: geo.solid(pid).mesh.copy().apply_transform(m) for pid, m in poses.items()}
        objects = {**finger_objects(opened, tool.tcp.matrix(), flange), **{pid: geo.solid(pid).at(m) for pid, m in poses.items()}}
        jb = self.options.jig_box
        jigs = {j.id: trimesh.creation.box(extents=jb).apply_transform(jig_box_centre(j.pose, jb).matrix())
                for j in self.ctx.cell.jigs}
        hits = finger_hits(fingers, parts, part, jigs, objects)
        if hits:
            raise FingerCollision(tool.id, part, max(hits, key=lambda h: h.depth))

    def _sweep_fingers(self, ability: str, tool: Tool, robot: str, part: str, w0: float, w1: float, t: float) -> None:
        """The 2F-85's finger links moving from opening `w0` to `w1` [m] over the ability's
        nominal duration must not penetrate anything but `part`'s contact with the pads
        (`finger_motion.py`); a hit is a `ToolCollision` naming the link, the other object,
        the depth and the opening."""
        found = finger_sweep(cast("SimServices", self), robot, tool, part, w0, w1, t, self._nominal(ability))
        if found is not None:
            raise ToolCollision(robot, found.hit, t + found.hit.after, ability, part, found.opening)

    def do_gripper_open(self, a: Mapping[str, Any], t: float) -> Result:
        tool, robot = self._tool(a["gripper"], "gripper", "gripper_open")
        p = self._present(a["part"])
        if p.tool != tool.id:
            raise SimError("gripper_open", f"gripper '{tool.id}' does not hold part '{p.id}' "
                           f"(it holds: {', '.join(self.twin.held_by(tool.id)) or 'nothing'})")
        width = self.twin.finger_width.get(tool.id)
        if self.options.check_fingers and is_2f85(tool) and width is not None:
            self._sweep_fingers("gripper_open", tool, robot, p.id, width, max_opening(), t)
        self.twin.detach(p.id, t)
        self.twin.released[robot] = Release(tool.id, p.id, self.twin.flange(robot, t).matrix())
        self.twin.finger_width.pop(tool.id, None)
        p.jig = None
        if self.options.check_support:
            loose = release_check(cast("SimServices", self), t)
            if loose is not None:
                raise Unsupported(p.id, loose, self.options.settle.duration)
        return None, self._nominal("gripper_open")

    def do_press_check(self, a: Mapping[str, Any], t: float) -> Result:
        """The part held by `robot`'s gripper must sit at its assembled pose within
        `tolerance` [m] (position; orientation within `tolerance` / 0.01 m [rad]) when it is
        pressed; the twin has no contact forces, so the force reached is the one asked [N]."""
        robot = self.twin.robot_id(a["robot"])
        p = self._present(a["part"])
        if p.robot != robot:
            raise SimError("press_check", f"robot '{robot}' does not hold part '{p.id}' (held by: {p.robot or 'nothing'})")
        force, tol = float(a["force"]), float(a["tolerance"])
        if force <= 0 or tol <= 0:
            raise SimError("press_check", f"force [N] and tolerance [m] must be > 0, got {force}, {tol}")
        dist, angle = self.twin.part_pose(p.id, t).distance(self.ctx.part_assembly_pose(p.id))
        if dist > tol or angle > tol / 0.01:
            raise SimError("press_check", f"part '{p.id}' is {dist * 1000:.2f} mm and {angle * 57.29578:.2f} deg from its "
                           f"assembled pose (tolerance {tol * 1000:g} mm): not aligned for the press fit")
        return force, self._nominal("press_check")

    def _reach(self, ability: str, robot: str, what: str, pose: Pose, t: float) -> None:
        d = float(np.linalg.norm(np.asarray(self.twin.tcp(robot, t).position) - np.asarray(pose.position)))
        if d > self.options.reach_tolerance:
            raise SimError(ability, f"the screwdriver of robot '{robot}' is {d * 1000:.0f} mm from {what} "
                           f"(tolerance {self.options.reach_tolerance * 1000:.0f} mm); move its TCP there first")

    def do_screwdriver_pick(self, a: Mapping[str, Any], t: float) -> Result:
        tool, robot = self._tool(a["screwdriver"], "screwdriver", "screwdriver_pick")
        feeders = {f.id: f for f in self.ctx.cell.screw_feeders}
        if a["feeder"] not in feeders:
            raise UnknownName(f"screw feeder '{a['feeder']}' does not exist{did_you_mean(a['feeder'], feeders)}; "
                              f"available: {', '.join(feeders) or 'none'}")
        if tool.id in self.twin.screw_on_bit:
            raise SimError("screwdriver_pick", f"screwdriver '{tool.id}' already holds a {self.twin.screw_on_bit[tool.id]} screw")
        self._reach("screwdriver_pick", robot, f"feeder '{a['feeder']}'", feeders[a["feeder"]].pose, t)
        self.twin.screw_on_bit[tool.id] = str(a["screw"])
        return None, self._nominal("screwdriver_pick")

    def do_screwdriver_drive(self, a: Mapping[str, Any], t: float) -> Result:
        tool, robot = self._tool(a["screwdriver"], "screwdriver", "screwdriver_drive")
        f = self.ctx.design.fasteners[self.ctx.fastener(a["fastener"])]
        screw = self.twin.screw_on_bit.get(tool.id)
        if screw is None:
            raise SimError("screwdriver_drive", f"screwdriver '{tool.id}' holds no screw (screwdriver_pick one first)")
        if screw != f.model and screw_size(screw) != screw_size(f.model):
            raise SimError("screwdriver_drive", f"the bit holds a {screw} screw but fastener '{f.id}' is a {f.model}")
        if f.id in self.twin.screws:
            raise SimError("screwdriver_drive", f"fastener '{f.id}' is already driven")
        if float(a["torque"]) <= 0:
            raise SimError("screwdriver_drive", f"torque must be > 0 N*m, got {a['torque']}")
        hole = self.ctx.fastener_pose(f.id)
        self._reach("screwdriver_drive", robot, f"the hole of fastener '{f.id}'", hole, t)
        bit = self.twin.tcp(robot, t).rotation()[:, 2]
        tilt = float(np.arccos(np.clip(np.dot(bit, hole.rotation()[:, 2]), -1.0, 1.0)))
        if tilt > self.options.screw_angle:
            raise SimError("screwdriver_drive", f"the bit of '{tool.id}' is {np.degrees(tilt):.1f} deg off the axis of "
                           f"the hole of fastener '{f.id}' (tolerance {np.degrees(self.options.screw_angle):g} deg): "
                           "the screw would cross-thread")
        del self.twin.screw_on_bit[tool.id]
        self.twin.screws[f.id] = hole
        return None, self._nominal("screwdriver_drive")
