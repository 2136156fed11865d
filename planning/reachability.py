"""Reachability at plan time: every target of every operation of a BOP, checked with the
motion planner (analytic UR IK, the collision world, the planner's own moves) in the cell
state at that point of the sequence.

The check walks the BOP in the order `plc` runs it (by level, then BOP order) and keeps the
cell state the twin would have: every robot where its last move left it (home at the start),
each part in its input jig after `unload`, held by the gripper between its pick and its place,
at its assembled pose after. Each operation makes the moves its PL template makes
(`stdlib_scripts/*.pl`): a free move to the approach pose (`MotionPlanner.plan`: IK, every
solution checked against the collision world, then a collision-free joint path), a straight
move to the target (`plan_linear`, waypoint by waypoint), the action, and the straight move
back; `go_home` plans to the home joints. Allowed contacts are the twin's: the design's joints
between parts present, a held part and the jig it leaves, and, while the gripper holds nothing,
the gripper with the twin's grasp parts (`abilities.sim.grasp_part`, the tool check's rule):
the part it released last, on a move starting where it let it go (the retreat), and the part
whose known grasp (the BOP's picks and transfers, the tooling database's) the goal TCP is at.
Any other part near the TCP is an obstacle.

At the end of every insertion or press (a `place`, `press` or `transfer`), a Robotiq 2F-85's
fingers closed to the grasp width (the part's width along the TCP y at its pick) are tested
against every part present but the held one (`planning.finger_clearance`): the twin's tool
check allows a finger into a part, mates included, only within the design's tolerance.

A failure is the planner's typed error (`Unreachable`, `StartInCollision`, `GoalInCollision`,
`NoPlan`, or `FingersCollide` for the closed fingers) with the operation and the move named,
the words the twin would use:

    op10 fasten s_ab1 (join D = A+B, base A): move to 30 mm before the hole of s_ab1: ur_left:
    target (-0.0920, -0.0120, 0.7300) m unreachable: all 8 IK solutions within limits in
    collision; in collision: ur_left/upper_arm_link-table, ...

Importing this module is cheap; the motion planner (pinocchio, coal, OMPL) is imported when a
check runs.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fcm.bop import BOP, Operation
from fcm.cell import Cell, Tool, jig_box_centre
from fcm.design import Design
from fcm.mesh import mesh_path, part_mesh
from fcm.pose import Pose
from fcm.tooling import ToolingDatabase
from planning.errors import CellSnapshot, PlanningInputError, ReachabilityError
from planning.finger_clearance import FingerClearance, FingersCollide, is_2f85

__all__ = ["CellSnapshot", "ReachOptions", "Reachability", "ReachabilityError", "check_reachability", "moves",
           "run_order", "step_name"]

if TYPE_CHECKING:
    from abilities.motion_planner import CellState, MotionPlanner
    from abilities.sim.grasp_part import Release

GRASP_TOLERANCE = 0.02
"""[m] the twin's `SimOptions.grasp_tolerance`: an end TCP this far from a known grasp (or,
for a part with none, from its bounding box) is at it (`abilities.sim.grasp_part`)."""


PATH_TIMEOUT = 10.0
"""Planning time [s] allowed per free move at plan time."""


@dataclass(frozen=True)
class ReachOptions:
    """`grasp_tolerance` [m]: as the twin's; `paths`: plan the free moves' joint paths
    (OMPL) as the twin does, not only their goals (IK + collision); `timeout` [s] per path
    query (longer than the twin's 2 s: a wall-clock limit that a loaded machine can hit
    would fail a plan for no geometric reason)."""

    grasp_tolerance: float = GRASP_TOLERANCE
    paths: bool = True
    timeout: float = PATH_TIMEOUT


def step_name(op: Operation) -> str:
    """The PL step name of an operation, as `plc` writes it (`op10 fasten s_ab1`)."""
    subject = "+".join(op.parts) if op.parts else (op.fastener or op.resources.get("robot", ""))
    return f"{op.id} {op.kind} {subject}".rstrip()


def run_order(bop: BOP) -> list[Operation]:
    """The operations in the order `plc` runs them: by level, then BOP order."""
    return [op for _, _, op in sorted((op.level, i, op) for i, op in enumerate(bop.operations))]


def _pose(v: Any) -> Pose:
    return Pose.model_validate(v)


def _shifted(target: Pose, direction: list[float], d: float) -> Pose:
    """`target` moved by `d` [m] along `direction` (cell frame): PL's `shifted`."""
    return Pose.translation(*(float(c) * d for c in direction)) * target


def _backed_off(tcp: Pose, d: float) -> Pose:
    """`tcp` moved back by `d` [m] along its own -z: PL's `backed_off`."""
    return tcp * Pose.translation(0.0, 0.0, -d)


class _Walk:
    """The cell state along the BOP, and the moves of each operation on it."""

    def __init__(self, planner: MotionPlanner, cell: Cell, design: Design, design_file: Path, options: ReachOptions,
                 clearance: FingerClearance | None = None, bop: BOP | None = None,
                 tooling: ToolingDatabase | None = None) -> None:
        from abilities.motion_planner import PartState

        self.planner, self.cell, self.design, self.options = planner, cell, design, options
        self.design_file = design_file
        self.joints: dict[str, list[float]] = {r.id: list(r.home) for r in cell.robots}
        self.parts: dict[str, PartState] = {}
        self.jig: dict[str, str | None] = {}
        self.offset: dict[str, tuple[str, Pose]] = {}  # held part -> (robot, part in the flange frame)
        self.screws: dict[str, Pose] = {}  # driven fastener -> hole pose
        self.loaded: set[str] = set()  # robots whose screwdriver holds a screw
        self._part_state = PartState
        self._bounds = {p.id: part_mesh(design, design_file, p).bounds for p in design.parts}
        self.widths: dict[str, float | None] = {}  # held part -> closing width at its pick [m]
        self._clearance = clearance
        self.bop, self.tooling = bop, tooling
        self.released: dict[str, Release] = {}  # robot -> its gripper's last release (the twin's `released`)
        self._grasps: dict[str, dict[str, tuple[np.ndarray, ...]]] = {}  # tool id -> part id -> known grasps

    def state(self) -> CellState:
        from abilities.motion_planner import CellState

        parts = []
        for p in self.parts.values():
            held_in = self.jig.get(p.id) if p.attached_to else None
            parts.append(p.model_copy(update={"held_in": held_in}))
        allowed = [(a, b) for j in self.design.joints for a, b in [j.parts] if a in self.parts and b in self.parts]
        return CellState(robots={k: list(v) for k, v in self.joints.items()}, parts=parts, allowed_contacts=allowed)

    def _grasp_contacts(self, state: CellState, robot: str, target: Pose) -> CellState:
        """`state` plus the twin's grasp-part contacts for a move of `robot` to the TCP `target`
        (`abilities.sim.grasp_part`; `SimServices.grasp_contacts` on the twin's state)."""
        from abilities.sim.grasp_part import grasp_contacts, grasps_of

        tid = self.cell.robot(robot).tool
        tool = self.cell.tool(tid) if tid else None
        if tool is None or tool.kind != "gripper":
            return state
        if tool.id not in self._grasps:
            self._grasps[tool.id] = grasps_of(self.bop, self.tooling, self.design, tool)
        flange = self.planner.kin[robot].flange(np.asarray(state.robots[robot], dtype=float))
        return grasp_contacts(state, robot, tool, flange, target.matrix(), self.released.get(robot),
                              self._grasps[tool.id], self._bounds.__getitem__, self.options.grasp_tolerance)

    def _flange(self, robot: str) -> Pose:
        return Pose.from_matrix(self.planner.kin[robot].flange(np.asarray(self.joints[robot], dtype=float)))

    def _moved(self, robot: str, q: list[float]) -> None:
        """`robot` now at `q` [rad]; the parts it holds move with its flange."""
        self.joints[robot] = [float(v) for v in q]
        for part, (r, off) in self.offset.items():
            if r == robot:
                self.parts[part] = self.parts[part].model_copy(update={"pose": self._flange(robot) * off})

    def free(self, robot: str, target: Pose) -> None:
        state = self._grasp_contacts(self.state(), robot, target)
        if self.options.paths:
            self._moved(robot, list(self.planner.plan(state, robot, target).end))
            return
        from abilities.motion_planner import StartInCollision

        world = self.planner.world(state, robot)
        q0 = np.asarray(state.robots[robot], dtype=float)
        if not world.is_valid(q0):
            raise StartInCollision(robot, tuple(world.colliding_pairs(q0)))
        self._moved(robot, self.planner.goal_solutions(world, robot, target, q0)[0].tolist())

    def linear(self, robot: str, target: Pose) -> None:
        state = self._grasp_contacts(self.state(), robot, target)
        self._moved(robot, list(self.planner.plan_linear(state, robot, target).end))

    def home(self, robot: str, joints: list[float]) -> None:
        if self.options.paths:
            self._moved(robot, list(self.planner.plan_joints(self.state(), robot, joints).end))
            return
        from abilities.motion_planner import GoalInCollision

        world = self.planner.world(self.state(), robot)
        g = np.asarray(joints, dtype=float)
        if not world.is_valid(g):
            raise GoalInCollision(robot, tuple(float(v) for v in g), tuple(world.colliding_pairs(g)))
        self._moved(robot, list(joints))

    def _gripper(self, robot: str) -> Tool | None:
        """`robot`'s tool when it is a 2F-85 (the finger model's), else None."""
        tid = self.cell.robot(robot).tool
        tool = self.cell.tool(tid) if tid else None
        return tool if tool is not None and is_2f85(tool.model, tool.kind, tool.mesh) else None

    def clearance(self) -> FingerClearance:
        """The design's parts for the closed-finger test (built on first use)."""
        if self._clearance is None:
            self._clearance = FingerClearance(self.design, self.design_file)
        return self._clearance

    def fingers(self, robot: str, part: str) -> None:
        """The closed fingers holding `part`, where `robot` is now, against the parts present."""
        tool, width = self._gripper(robot), self.widths.get(part)
        if tool is None or width is None:
            return  # not a 2F-85, or the fingers' line misses the part (the twin's grasp check says so)
        present = {k: p.pose.matrix() for k, p in self.parts.items() if k not in self.offset}
        jb = self.planner.options.world.jig_box  # the planner's and the twin's stand-in box
        jigs = {f"jig {j.id}": (np.asarray(jb, dtype=float), jig_box_centre(j.pose, jb).matrix()) for j in self.cell.jigs}
        clashes = self.clearance().clashes(width, tool.tcp.matrix(), self._flange(robot).matrix(), present, jigs)
        if clashes:
            raise FingersCollide(robot, tool.id, part, clashes[0])

    def attach(self, part: str, robot: str) -> None:
        tool = self.cell.robot(robot).tool
        gripper = self._gripper(robot)
        if gripper is not None:
            tcp = (self._flange(robot) * gripper.tcp).matrix()
            self.widths[part] = self.clearance().width(part, self.parts[part].pose.matrix(), tcp)
        self.offset[part] = (robot, self._flange(robot).inverse() * self.parts[part].pose)
        self.released.pop(robot, None)  # the twin's gripper_close
        self.parts[part] = self.parts[part].model_copy(update={"attached_to": tool or robot})

    def release(self, part: str, pose: Pose, robot: str) -> None:
        """Released by `robot` where it is (the twin's `detach`, and `gripper_open`'s record
        of the release); `pose`, the planned one, is not used."""
        del pose
        tid = self.cell.robot(robot).tool
        if tid is not None and self.cell.tool(tid).kind == "gripper":
            from abilities.sim.grasp_part import Release

            self.released[robot] = Release(tid, part, self._flange(robot).matrix())
        self.offset.pop(part, None)
        self.parts[part] = self.parts[part].model_copy(update={"attached_to": None})
        self.jig[part] = None

    def done(self, op: Operation, robot: str) -> None:
        """`op`'s action on the screws: a screw on the bit after `pick_screw`, in its hole after `fasten`."""
        if op.kind == "pick_screw":
            self.loaded.add(robot)
        elif op.kind == "fasten":
            self.loaded.discard(robot)
            self.screws[str(op.parameters["fastener"])] = _pose(op.parameters["hole_pose"])

    def snapshot(self, kind: str, target: Any) -> CellSnapshot:
        return CellSnapshot(joints={r: tuple(q) for r, q in self.joints.items()},
                            parts={k: p.pose for k, p in self.parts.items()}, screws=dict(self.screws),
                            loaded=frozenset(self.loaded), kind=kind, target=target if isinstance(target, Pose) else None,
                            held={part: robot for part, (robot, _) in self.offset.items()})

    def unload(self, part: str, jig: str, pose: Pose) -> None:
        p = self.design.part(part)
        self.parts[part] = self._part_state(id=part, mesh=str(mesh_path(self.design_file, p)), scale=self.design.unit_scale,
                                            pose=pose)
        self.jig[part] = jig


def moves(op: Operation) -> list[tuple[str, str, Any]]:
    """The moves of one operation's template: (kind, what, argument); kinds `free`,
    `linear`, `home`, `attach`, `release`, `unload`, and `fingers` (the closed fingers'
    test at the end of an insertion, no move)."""
    prm = op.parameters
    d = float(prm.get("approach_distance", 0.0))
    mm = f"{d * 1000:.0f} mm"
    if op.kind == "unload":
        return [("unload", "", (prm["part"], prm["jig"], _pose(prm["part_pose"])))]
    if op.kind == "pick":
        tcp = _pose(prm["tcp_pose"])
        above = _backed_off(tcp, d)
        return [("free", f"move to {mm} above the grasp of {prm['part']} in {prm['jig']}", above),
                ("linear", f"straight move onto the grasp of {prm['part']}", tcp), ("attach", "", prm["part"]),
                ("linear", f"straight move lifting {prm['part']} out of {prm['jig']}", above)]
    if op.kind in ("place", "press", "transfer"):
        tcp, direction = _pose(prm["tcp_pose"]), list(prm["insertion_direction"])
        before = _shifted(tcp, direction, -d)
        out: list[tuple[str, str, Any]] = []
        if op.kind == "transfer":
            src = _pose(prm["from_tcp_pose"])
            lift = _backed_off(src, d)
            out += [("free", f"move to {mm} above the grasp of {prm['part']} on {prm['from_jig']}", lift),
                    ("linear", f"straight move onto the grasp of {prm['part']}", src), ("attach", "", prm["part"]),
                    ("linear", f"straight move lifting {prm['part']}", lift)]
        verb = "press" if op.kind == "press" else "insertion"
        return [*out, ("free", f"move to {mm} before the assembled pose of {prm['part']}", before),
                ("linear", f"{verb} of {prm['part']} along {_vec(direction)}", tcp),
                ("fingers", f"closed fingers at the assembled pose of {prm['part']}", prm["part"]),
                ("release", "", (prm["part"], _pose(prm["part_pose"]))), ("linear", f"retreat from {prm['part']}", before)]
    if op.kind == "pick_screw":
        at = _pose(prm["feeder_pose"])
        above = _backed_off(at, d)
        return [("free", f"move to {mm} above the screw feeder {prm['feeder']}", above),
                ("linear", f"straight move onto the screw at {prm['feeder']}", at),
                ("linear", f"retreat from {prm['feeder']}", above)]
    if op.kind == "fasten":
        hole = _pose(prm["hole_pose"])
        above = _backed_off(hole, d)
        f = prm["fastener"]
        return [("free", f"move to {mm} before the hole of {f}", above), ("linear", f"straight move into the hole of {f}", hole),
                ("linear", f"retreat from the hole of {f}", above)]
    if op.kind == "go_home":
        return [("home", "move to its " + ("safe pose" if prm.get("clears") else "home joints"), list(prm["joints"]))]
    return []


def _vec(v: list[float]) -> str:
    return "(" + ", ".join(f"{c:.3g}" for c in v) + ")"


def check_reachability(bop: BOP, cell: Cell, design: Design, design_file: Path | None = None,
                       options: ReachOptions | None = None, planner: MotionPlanner | None = None,
                       titles: dict[str, str] | None = None, clearance: FingerClearance | None = None,
                       tooling: ToolingDatabase | None = None) -> int:
    """Make every move of every operation of `bop` on the cell state of that point of the
    sequence; raises `ReachabilityError` at the first that fails. Returns the number of moves
    checked. `titles` maps operation ids to the names used in the message (default: step
    names); `clearance`, the design's parts for the closed-finger test (built if None);
    `tooling`, the database whose grasps the twin also knows (the grasp parts, above)."""
    from abilities.motion_planner import MotionPlanner, PlannerOptions, PlanningFailure

    dfile = design_file or design.source
    if dfile is None:
        raise ValueError(f"design '{design.name}' was not loaded from a file: its meshes cannot be found")
    opts = options or ReachOptions()
    planner = planner or MotionPlanner(cell, PlannerOptions(timeout=opts.timeout))
    walk = _Walk(planner, cell, design, Path(dfile), opts, clearance, bop, tooling)
    checked = 0
    for op in run_order(bop):
        robot = op.resources.get("robot") or ""
        for kind, what, arg in moves(op):
            try:
                if kind == "unload":
                    walk.unload(*arg)
                elif kind == "attach":
                    walk.attach(arg, robot)
                elif kind == "release":
                    walk.release(*arg, robot)
                elif kind == "fingers":
                    walk.fingers(robot, arg)
                else:
                    checked += 1
                    getattr(walk, kind)(robot, arg)
            except (PlanningFailure, FingersCollide) as e:
                name = step_name(op)
                raise ReachabilityError((titles or {}).get(op.id, name), name, robot, what, e,
                                        walk.snapshot(kind, arg)) from None
        walk.done(op, robot)
    return checked


class Reachability:
    """The plan-time check of one cell and design, its motion planner built on first use
    (so that `aaplan plan --no-reachability` never imports pinocchio)."""

    def __init__(self, cell: Cell, design: Design, design_file: Path | None = None,
                 options: ReachOptions | None = None, tooling: ToolingDatabase | None = None) -> None:
        self.cell, self.design, self.design_file, self.options = cell, design, design_file, options or ReachOptions()
        self.tooling = tooling
        self._planner: MotionPlanner | None = None
        self._clearance: FingerClearance | None = None
        self.moves = 0

    @property
    def planner(self) -> MotionPlanner | None:
        """The motion planner of the checks so far (None before the first)."""
        return self._planner

    def check(self, bop: BOP) -> None:
        """`check_reachability` on `bop`; raises `ReachabilityError`, or `PlanningInputError`
        for a cell the motion planner cannot model (a robot model other than the UR5e)."""
        if self._planner is None:
            from abilities.motion_planner import MotionPlanner, PlannerOptions

            try:
                self._planner = MotionPlanner(self.cell, PlannerOptions(timeout=self.options.timeout))
            except ValueError as e:
                where = str(self.cell.source) if self.cell.source else f"cell '{self.cell.name}'"
                raise PlanningInputError(where, f"robots: {e} (the reachability check needs the motion planner's "
                                                f"models; --no-reachability skips it)") from None
        if self._clearance is None:
            self._clearance = FingerClearance(self.design, self.design_file or self.design.source)
        self.moves += check_reachability(bop, self.cell, self.design, self.design_file, self.options, self._planner,
                                         clearance=self._clearance, tooling=self.tooling)
