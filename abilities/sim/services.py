"""The abilities as the twin answers them, at a given simulated time.

Each handler takes the call's arguments and the time `t` [s] the call starts, changes the
twin, and returns `(value, duration)`: the call completes `duration` [s] later. Planning
failures are the motion planner's typed errors (`Unreachable`, `StartInCollision`, `NoPlan`,
...), with the nearest named object appended to the message; misuse of the cell (closing a
gripper far from its part, driving a screw the bit does not hold) raises `SimError`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import trimesh

from abilities.motion_planner import (
    CellState,
    MotionPlanner,
    PartState,
    PlanningFailure,
    Trajectory,
)
from abilities.motion_planner.kinematics import JOINT_NAMES
from abilities.motion_planner.trajectory import time_parametrize
from abilities.registry import REGISTRY, AbilityRegistry, did_you_mean
from abilities.sim.approach import ApproachOptions, final_approach_check
from abilities.sim.context import SimContext, SimSetupError, UnknownName
from abilities.sim.errors import (
    InsertionFailed,
    MotionCollision,
    PartCollision,
    SimError,
    ToolCollision,
)
from abilities.sim.frames import FrameServices
from abilities.sim.grasp_part import grasp_contacts, known_grasps
from abilities.sim.insertion import InsertionOptions
from abilities.sim.motion_check import first_contact
from abilities.sim.part_check import PartCheckOptions, PartGeometry, held_part_hit
from abilities.sim.settle import SettleOptions
from abilities.sim.tool_check import tool_hit
from abilities.sim.tools import ToolServices
from abilities.sim.twin import PartInstance, TwinState
from fcm.cell import JIG_STAND_IN, Tool
from fcm.mesh import mesh_path, part_mesh
from fcm.pose import Pose


@dataclass(frozen=True)
class SimOptions:
    """Tolerances [m, rad] of the twin's checks.

    `grasp_tolerance`: the gripper TCP may be this far outside the part's bounding box when
    it closes; `reach_tolerance`: the screwdriver TCP this far from the feeder or the hole;
    `start_tolerance` [rad]: a trajectory must start this close to the robot's joints;
    `near_distance`: a failed target is named after the nearest object within it.
    `check_motion`: check every trajectory, sampled every `check_step` [s], against the other
    robots' motions as they run (`motion_check.py`). `check_parts`: check a held part along
    every trajectory against every part standing still (`part_check.py`, options `parts`).
    `check_support`: after every release, settle the parts under gravity (`settle.py`,
    options `settle`). `check_width`: the part's width between the fingers at a grasp must
    fit the stroke (`grasp_check.py`). `check_fingers`: the 2F-85's finger links closed to
    that width must not penetrate other parts or the jigs (`jig_box` [m], the planner's
    stand-in box under each jig pose), nor the grasped part outside the pads (`fingers.py`).
    `check_tool`: the tool and its fingers (open, or closed on the held part) swept along every
    trajectory against every part present and the jigs (`tool_check.py`). `screw_angle` [rad]: a screw is driven only with the
    bit's axis (TCP +z) this close to the hole's (+z into the hole). `check_insertion`: the
    final approach of a held part into its assembled pose is simulated with contacts and a
    compliant tool (`approach.py`, `insertion.py`; options `approach`, `insertion`)."""

    grasp_tolerance: float = 0.02
    reach_tolerance: float = 0.05
    start_tolerance: float = 1e-3
    near_distance: float = 0.1
    check_motion: bool = True
    check_step: float = 0.05
    check_parts: bool = True
    parts: PartCheckOptions = field(default_factory=PartCheckOptions)
    check_support: bool = True
    check_width: bool = True
    check_fingers: bool = True
    check_tool: bool = True
    jig_box: tuple[float, float, float] = JIG_STAND_IN
    screw_angle: float = 0.035
    settle: SettleOptions = field(default_factory=SettleOptions)
    check_insertion: bool = True
    approach: ApproachOptions = field(default_factory=ApproachOptions)
    insertion: InsertionOptions = field(default_factory=InsertionOptions)


Result = tuple[Any, float]


class SimServices(ToolServices, FrameServices):
    """Ability handlers over a `TwinState` (see the module docstring)."""

    def __init__(self, ctx: SimContext, planner: MotionPlanner, options: SimOptions | None = None,
                 registry: AbilityRegistry = REGISTRY) -> None:
        self.ctx, self.planner, self.options, self.registry = ctx, planner, options or SimOptions(), registry
        if ctx.design.source is None:
            raise SimSetupError(f"design '{ctx.design.name}' was not loaded from a file: its meshes cannot be found")
        self.design_file: Path = ctx.design.source
        self.twin = TwinState(ctx.cell, planner.kin)
        self.db: dict[str, Any] = {}
        self._trajs: dict[int, tuple[list[list[float]], Trajectory]] = {}
        self._geometry: PartGeometry | None = None
        self._meshes: dict[str, trimesh.Trimesh] = {}
        self._mesh_files: dict[str, str] = {}  # part id -> its mesh file, resolved once (cell_state)
        self.handlers: dict[str, Callable[[Mapping[str, Any], float], Result]] = {
            n[3:]: getattr(self, n) for n in dir(self) if n.startswith("do_")}

    # -- helpers -------------------------------------------------------------------------
    def part_mesh(self, part: str) -> trimesh.Trimesh:
        """`part`'s mesh in its local frame [m] (loaded once)."""
        if part not in self._meshes:
            self._meshes[part] = part_mesh(self.ctx.design, self.design_file, self.ctx.design.part(part))
        return self._meshes[part]

    def part_geometry(self) -> PartGeometry:
        """The design's meshes for the held-part check (built on first use)."""
        if self._geometry is None:
            self._geometry = PartGeometry(self.ctx.design, self.design_file)
        return self._geometry

    def _nominal(self, name: str) -> float:
        return self.registry[name].duration if name in self.registry else 0.0

    def _tool(self, tool_id: str, kind: str, ability: str) -> tuple[Tool, str]:
        ids = [t.id for t in self.ctx.cell.tools if t.kind == kind]
        tool = next((t for t in self.ctx.cell.tools if t.id == tool_id), None)
        if tool is None or tool.kind != kind:
            raise UnknownName(f"{kind} '{tool_id}' does not exist{did_you_mean(tool_id, ids)}; available: {', '.join(ids) or 'none'}")
        robot = self.ctx.cell.robot_with_tool(tool_id)
        if robot is None:
            raise SimError(ability, f"{kind} '{tool_id}' is mounted on no robot")
        return tool, robot.id

    def _present(self, part: str) -> PartInstance:
        self.ctx.part(part)
        if part not in self.twin.parts:
            raise SimError("", f"part '{part}' is not in the cell (spawn_part it first); in the cell: "
                               f"{', '.join(self.twin.parts) or 'none'}")
        return self.twin.parts[part]

    def cell_state(self, t: float) -> CellState:
        """The planner's view of the twin at `t`: joints, parts (attached to their tool,
        `held_in` the jig they came from while held), and the design's joints as allowed
        contacts between parts that are both in the cell."""
        d, parts = self.ctx.design, []
        for p in self.twin.parts.values():
            if p.id not in self._mesh_files:
                self._mesh_files[p.id] = str(mesh_path(self.design_file, d.part(p.id)))
            parts.append(PartState(id=p.id, mesh=self._mesh_files[p.id], scale=d.unit_scale,
                                   pose=self.twin.part_pose(p.id, t), attached_to=p.tool,
                                   held_in=p.jig if p.tool else None))
        allowed = [(a, b) for j in d.joints for a, b in [j.parts] if a in self.twin.parts and b in self.twin.parts]
        return CellState(robots={r: self.twin.joints(r, t).tolist() for r in self.twin.rest}, parts=parts,
                         allowed_contacts=allowed)

    def _name_target(self, e: PlanningFailure, target: Pose, t: float) -> PlanningFailure:
        p = np.asarray(target.position)
        named = {k: v for k, v in self.named_poses(t).items() if "/" not in k and k not in ("world", "cell", "table")}
        if named:
            name, pose = min(named.items(), key=lambda kv: float(np.linalg.norm(np.asarray(kv[1].position) - p)))
            dist = float(np.linalg.norm(np.asarray(pose.position) - p))
            if dist <= self.options.near_distance and e.args:
                e.args = (f"{e.args[0]} (target {dist * 1000:.0f} mm from '{name}')", *e.args[1:])
        return e

    def _as_trajectory(self, robot: str, value: list[Any]) -> Trajectory:
        hit = self._trajs.get(id(value))
        if hit is not None and hit[0] is value:
            return hit[1]
        try:
            q = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            q = np.zeros((0,))
        if q.ndim != 2 or q.shape[0] == 0 or q.shape[1] != 6:
            raise SimError("execute_trajectory", f"trajectory must be a non-empty list of 6 joint values [rad], got shape {list(q.shape)}")
        return time_parametrize(robot, JOINT_NAMES, q, self.planner.options.limits, stop_at_waypoints=False)

    def _gap(self, part: str, pose: Pose, point: np.ndarray) -> float:
        """Distance [m] of `point` (cell frame) from the bounding box of `part` placed at `pose`."""
        local = pose.inverse().apply(np.asarray([point]))[0]
        lo, hi = self.part_mesh(part).bounds
        return float(np.linalg.norm(np.maximum(0.0, np.maximum(lo - local, local - hi))))

    def grasp_contacts(self, state: CellState, robot: str, target: Pose) -> CellState:
        """`state` plus the (gripper, part) allowed contacts of the twin's tool check
        (`grasp_part.py`) for a motion of `robot` from its joints in `state` to the TCP
        `target`, while its gripper holds nothing: the part it released last, if the motion
        starts where it let it go, and the part whose known grasp `target` is at. Free parts
        and their poses are `state`'s; no other part near the TCP may touch the gripper."""
        tid = self.ctx.cell.robot(robot).tool
        tool = self.ctx.cell.tool(tid) if tid else None
        if tool is None or tool.kind != "gripper":
            return state
        flange = self.planner.kin[robot].flange(np.asarray(state.robots[robot], dtype=float))
        return grasp_contacts(state, robot, tool, flange, target.matrix(), self.twin.released.get(robot),
                              known_grasps(self, tool), lambda pid: self.part_mesh(pid).bounds,
                              self.options.grasp_tolerance, self.twin.parts)

    def _plan(self, kind: str, args: Mapping[str, Any], t: float) -> Result:
        robot = self.twin.robot_id(args["robot"])
        state = CellState.model_validate(args["state"]) if isinstance(args["state"], dict) and args["state"] \
            else self.cell_state(t)
        if kind == "joints":
            goal = args["joints"]
            if not (isinstance(goal, list) and len(goal) == 6 and all(isinstance(v, int | float) for v in goal)):
                raise SimError("plan_joints", f"joints must be a list of 6 numbers [rad], got {goal!r}")
            target = self.planner.fk(robot, [float(v) for v in goal])
        else:
            target = args["target"]
        state = self.grasp_contacts(state, robot, target)
        try:
            if kind == "joints":
                traj = self.planner.plan_joints(state, robot, [float(v) for v in goal])
            else:
                traj = (self.planner.plan if kind == "pose" else self.planner.plan_linear)(state, robot, target)
        except PlanningFailure as e:
            raise self._name_target(e, target, t) from None
        out = [list(q) for q in traj.positions]
        self._trajs[id(out)] = (out, traj)
        return out, 0.0

    # -- motion planner ------------------------------------------------------------------
    def do_get_cell_state(self, a: Mapping[str, Any], t: float) -> Result:
        return self.cell_state(t).model_dump(mode="json"), 0.0

    def do_plan_trajectory(self, a: Mapping[str, Any], t: float) -> Result:
        return self._plan("pose", a, t)

    def do_plan_linear(self, a: Mapping[str, Any], t: float) -> Result:
        return self._plan("linear", a, t)

    def do_plan_joints(self, a: Mapping[str, Any], t: float) -> Result:
        return self._plan("joints", a, t)

    # -- robot controller ----------------------------------------------------------------
    def do_execute_trajectory(self, a: Mapping[str, Any], t: float) -> Result:
        robot = self.twin.robot_id(a["robot"])
        traj = self._as_trajectory(robot, a["trajectory"])
        if traj.robot != robot:
            raise SimError("execute_trajectory", f"trajectory was planned for robot '{traj.robot}', not '{robot}'")
        busy = self.twin.busy_until(robot, t)
        if busy is not None:
            raise SimError("execute_trajectory", f"robot '{robot}' is still moving (until t = {busy:.3f} s)")
        q = self.twin.joints(robot, t)
        gap = float(np.max(np.abs(np.asarray(traj.start) - q)))
        if gap > self.options.start_tolerance:
            raise SimError("execute_trajectory", f"trajectory starts {gap:.4f} rad from robot '{robot}''s joints "
                           f"{np.round(q, 4).tolist()}; plan from the current cell state")
        times, positions = np.asarray(traj.times, dtype=float), traj.array()
        if self.options.check_motion:
            hit = first_contact(self, robot, traj, t, self.options.check_step)
            if hit is not None:
                self._stop_after(robot, t, times, positions, hit.last_free)
                raise MotionCollision(robot, hit)
        if self.options.check_insertion:
            ins = final_approach_check(self, robot, times, positions, t)
            if ins is not None and (not ins.reached or ins.limited):
                self._stop_after(robot, t, times, positions, ins.stop)
                raise InsertionFailed(robot, ins, t + ins.stop, self.options.insertion.max_force)
        if self.options.check_parts:
            part_hit = held_part_hit(self, robot, times, positions, t)
            if part_hit is not None:
                self._stop_after(robot, t, times, positions, part_hit.last_free)
                raise PartCollision(robot, part_hit, t + part_hit.after)
        if self.options.check_tool:
            thit = tool_hit(self, robot, times, positions, t)
            if thit is not None:
                self._stop_after(robot, t, times, positions, thit.last_free)
                raise ToolCollision(robot, thit, t + thit.after)
        end = self.twin.start_motion(robot, t, times, positions)
        return None, end - t

    def _stop_after(self, robot: str, t: float, times: np.ndarray, positions: np.ndarray, free: float) -> None:
        """A refused trajectory (started at `t` [s]) runs only up to its last sample at most
        `free` [s] in, where the check found it free: the robot stops there."""
        keep = max(1, int(np.searchsorted(times, free, side="right")))
        self.twin.start_motion(robot, t, times[:keep], positions[:keep])

    def do_get_robot_pose(self, a: Mapping[str, Any], t: float) -> Result:
        return self.twin.tcp(self.twin.robot_id(a["robot"]), t), 0.0
