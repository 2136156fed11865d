"""Tool matching (paper, "Tooling Matching"): a sequence's joins become operations with the
tooling models and recipes each one needs.

Each join `moving -> base` gives, chained by dependencies:
  base a part:        pick base (from its input jig) -> place base (onto an assembly jig
                      whose model holds the base's model; the assembly is built there)
  base a sub-assembly: nothing: it stays on the jig it was built on
  moving a part:      pick moving (input jig) -> place moving (at its assembled pose)
  moving a sub-assy:  transfer (from the jig it was built on onto the base), with a gripper
                      serving the sub-assembly model ('A+B') or its anchor part's model
  per fastener:       pick_screw (screwdriver at a feeder for the screw model and the
                      screwdriver's holder type) -> fasten (at the hole pose); with an
                      `access` checker, the hole must be open with the join's parts present
and every part is first unloaded into an input jig holding its model.

Resources are not chosen here: each continuous use of one resource instance is a `Slot`
with the tooling models that may fill it; cell matching assigns cell instances to slots.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from fcm.bop import OperationKind
from fcm.design import Design, Joint, Part
from fcm.pose import Pose
from fcm.recipe import GripperIO, RecipeBook
from fcm.sequence import AssemblySequence, Join
from fcm.tooling import ToolingDatabase
from planning.errors import PlanningError, PlanningInputError
from planning.fastener_access import FastenerAccess
from planning.finger_clearance import is_2f85
from planning.tooling_db import (
    axis_grasp,
    feeders_for,
    grippers_for,
    jigs_holding,
    screwdrivers_for,
    subassembly_model,
)

ResourceKind = Literal["gripper", "screwdriver", "jig", "screw_feeder"]
JigRole = Literal["input", "assembly"]
PRESS_FORCE_LIMIT = 50.0
"""The largest press force [N] a UR5e exerts under force control: its force/torque sensor's
range along x, y, z (UR5e technical specifications: 50 N, precision 3.5 N)."""
DEFAULT_APPROACH = 0.06
"""Approach/retreat distance [m] where no recipe gives one (the Recipe default)."""


@dataclass(frozen=True)
class Grasp:
    """How one gripper model holds one part: TCP relative to the part origin [m]."""

    jig_grasp: Pose
    assembly_grasp: Pose
    approach_distance: float
    io: GripperIO
    source: Literal["recipe", "tooling", "joint axis"]


@dataclass(frozen=True)
class Slot:
    """One continuous use of one resource instance, filled by any of `models`."""

    id: str
    kind: ResourceKind
    models: tuple[str, ...]
    serves: str
    jig_role: JigRole | None = None
    holder_of: str | None = None  # feeder slots: the screwdriver slot whose holder type must match

    def describe(self) -> str:
        if self.kind == "jig":
            return f"{self.jig_role} jig for model '{self.serves}'"
        if self.kind == "screw_feeder":
            return f"screw feeder for screw '{self.serves}'"
        return f"{self.kind} for '{self.serves}'"


@dataclass
class PlannedOp:
    """An operation before cell matching: roles map to slot ids."""

    id: str
    kind: OperationKind
    parts: list[str]
    slots: dict[str, str]
    depends_on: list[str]
    join: str | None = None
    join_desc: str = ""
    fastener: str | None = None
    subject: str = ""
    grasps: dict[str, Grasp] = field(default_factory=dict)  # gripper model -> grasp of `parts[0]`
    data: dict[str, Any] = field(default_factory=dict)

    @property
    def title(self) -> str:
        where = f" ({self.join_desc})" if self.join_desc else ""
        return f"{self.id} {self.kind} {self.subject}{where}"


@dataclass(frozen=True)
class Missing:
    """A tooling model the database lacks."""

    kind: ResourceKind
    serves: str
    jig_role: JigRole | None = None

    def describe(self) -> str:
        verb = "holding" if self.kind == "jig" else "serving"
        role = f"{self.jig_role} " if self.kind == "jig" and self.jig_role else ""
        return f"+1 {role}{self.kind.replace('_', ' ')} model {verb} {self.serves} (none in the tooling db)"


class ToolMatchError(PlanningError):
    """No tooling model serves an operation; `missing` lists every model lacking."""

    def __init__(self, reason: str, missing: list[Missing]) -> None:
        self.reason = reason
        self.missing = missing
        super().__init__(reason)


@dataclass
class ToolPlan:
    sequence: AssemblySequence
    operations: list[PlannedOp]
    slots: dict[str, Slot]
    anchors: dict[str, str]  # node (part id or join label) -> its first base part


def check_recipes(recipes: RecipeBook | None, db: ToolingDatabase, file: str = "recipes") -> None:
    """Every recipe names a gripper model of the tooling database (bad input otherwise)."""
    known = [g.model for g in db.grippers]
    for i, r in enumerate(recipes.recipes if recipes else []):
        if r.gripper_model not in known:
            raise PlanningInputError(file, f"recipes[{i}].gripper_model: unknown gripper model '{r.gripper_model}'; "
                                           f"tooling grippers are: {', '.join(known) or 'none'}")


class _Matcher:
    def __init__(self, design: Design, db: ToolingDatabase, recipes: RecipeBook | None) -> None:
        self.design, self.db, self.recipes = design, db, recipes
        self.ops: list[PlannedOp] = []
        self.slots: dict[str, Slot] = {}
        self.missing: list[Missing] = []
        self.first_reason: str | None = None

    def _fail(self, op: PlannedOp, what: str, miss: Missing) -> None:
        if self.first_reason is None:
            self.first_reason = f"{op.title}: {what}"
        if miss not in self.missing:
            self.missing.append(miss)

    def add_op(self, kind: OperationKind, parts: list[str], subject: str, deps: list[str], join: Join | None = None,
               join_desc: str = "", fastener: str | None = None) -> PlannedOp:
        op = PlannedOp(id=f"op{len(self.ops) + 1}", kind=kind, parts=parts, slots={}, depends_on=list(dict.fromkeys(deps)),
                       join=join.label if join else None, join_desc=join_desc, fastener=fastener, subject=subject)
        self.ops.append(op)
        return op

    def slot(self, op: PlannedOp, role: str, slot: Slot, why: str | None = None) -> None:
        self.slots[slot.id] = slot
        op.slots[role] = slot.id
        if not slot.models:
            kind = slot.kind.replace("_", " ")
            self._fail(op, why or f"no {kind} model in the tooling db {'holds' if slot.kind == 'jig' else 'serves'} model '{slot.serves}'",
                       Missing(slot.kind, slot.serves, slot.jig_role))

    def press(self, op: PlannedOp, joint: Joint) -> None:
        """A press fit: the robot presses the part home with the joint's force, which must be
        within what it can press (`PRESS_FORCE_LIMIT`)."""
        force = float(joint.force or 0.0)
        op.data |= {"force": force, "tolerance": joint.tolerance, "press_joint": joint.id}
        if force > PRESS_FORCE_LIMIT and self.first_reason is None:
            self.first_reason = (f"{op.title}: press fit {joint.id} needs {force:g} N; a UR5e presses up to "
                                 f"{PRESS_FORCE_LIMIT:g} N (its force sensing range): use a press, or an interference "
                                 f"needing at most {PRESS_FORCE_LIMIT:g} N")

    def grasp(self, part: Part, gripper_model: str, sub_model: str | None = None) -> Grasp | None:
        """Recipe first, then the tooling db's grasp list, then one from the joint axes (for
        a 2F-85, moved back along its approach until the closed fingers clear the other parts,
        `planning.finger_clearance.lifted`).

        With `sub_model` (a transfer), a grasp the db gives for the sub-assembly model is
        relative to the sub-assembly origin (the assembly frame) and is re-expressed
        relative to `part`, the anchor the transfer is described by.
        """
        g = next(g for g in self.db.grippers if g.model == gripper_model)
        if sub_model is not None and g.grasps.get(sub_model):
            pose = part.pose.inverse() * g.grasps[sub_model][0]
            return Grasp(pose, pose, DEFAULT_APPROACH, g.io, "tooling")
        for r in self.recipes.for_part(part.model_name) if self.recipes else []:
            if r.gripper_model == gripper_model:
                return Grasp(r.jig_grasp, r.assembly_grasp, r.approach_distance, r.io, "recipe")
        if g.grasps.get(part.model_name):
            pose = g.grasps[part.model_name][0]
            return Grasp(pose, pose, DEFAULT_APPROACH, g.io, "tooling")
        pose2 = axis_grasp(self.design, part)
        if pose2 is None:
            return None
        if is_2f85(g.model) and self.design.source is not None:  # closed fingers clear of the other parts
            from planning.finger_clearance import lifted

            pose2 = lifted(self.design, part.id, pose2)
        return Grasp(pose2, pose2, DEFAULT_APPROACH, g.io, "joint axis")

    def gripper_slot(self, op: PlannedOp, part: Part, serves: list[str]) -> None:
        models: list[str] = []
        for m in serves:
            models += [g.model for g in grippers_for(self.db, m)]
        if self.recipes:
            models += [r.gripper_model for r in self.recipes.for_part(part.model_name)]
        sub_model = serves[0] if len(serves) > 1 else None
        for model in dict.fromkeys(models):
            grasp = self.grasp(part, model, sub_model)
            if grasp is not None:
                op.grasps[model] = grasp
        self.slot(op, "gripper", Slot(f"gripper@{op.id}", "gripper", tuple(op.grasps), serves[0]))


def match_tools(design: Design, sequence: AssemblySequence, db: ToolingDatabase,
                recipes: RecipeBook | None = None, access: FastenerAccess | None = None) -> ToolPlan:
    """Operations of one sequence with the tooling models they need.

    Raises `ToolMatchError` naming the first operation, the part or fastener and the model
    that no tooling model serves; `.missing` lists every lacking model. With `access`, a
    fastener whose hole is covered by a part present after its join raises
    `planning.fastener_access.FastenerAccessError` at once (before any lacking tooling:
    no tooling fixes a covered hole).
    """
    m = _Matcher(design, db, recipes)
    last: dict[str, str] = {}  # node -> id of the op that finished it
    holder: dict[str, str] = {}  # node -> assembly jig slot it sits on
    anchor: dict[str, str] = {p.id: p.id for p in design.parts}
    parts_of: dict[str, list[str]] = {p.id: [p.id] for p in design.parts}
    input_slot: dict[str, str] = {}
    labels: set[str] = set()
    for part in design.parts:
        op = m.add_op("unload", [part.id], part.id, [])
        models = tuple(j.model for j in jigs_holding(db, part.model_name))
        m.slot(op, "jig", Slot(f"input@{part.id}", "jig", models, part.model_name, "input"))
        last[part.id] = op.id
        input_slot[part.id] = op.slots["jig"]
    for i, join in enumerate(sequence.joins):
        for role in ("base", "moving"):
            node = getattr(join, role)
            if node not in last or (node in labels and node not in holder):
                raise PlanningInputError(f"sequence {sequence.notation}", f"joins[{i}].{role}: '{node}' is neither a part of "
                                         f"design '{design.name}' nor a sub-assembly formed before")
        desc = f"join {join.label} = {'+'.join(join.parts)}, base {join.base}"
        start = [last[join.base], last[join.moving]]
        if join.base in holder:
            prev = last[join.base]
        else:  # a part placed first, onto an assembly jig
            base = design.part(join.base)
            pick = m.add_op("pick", [base.id], base.id, [last[base.id]], join, desc)
            m.gripper_slot(pick, base, [base.model_name])
            pick.slots["jig"] = input_slot[base.id]
            place = m.add_op("place", [base.id], base.id, [pick.id], join, desc)
            place.slots["gripper"] = pick.slots["gripper"]
            place.grasps = pick.grasps
            models = tuple(j.model for j in jigs_holding(db, base.model_name))
            m.slot(place, "target_jig", Slot(f"assembly@{join.label}", "jig", models, base.model_name, "assembly"))
            place.data["base_of_jig"] = True
            holder[base.id] = place.slots["target_jig"]
            prev = place.id
        target = holder[join.base]
        if join.moving not in labels:
            part = design.part(join.moving)
            pick = m.add_op("pick", [part.id], part.id, [last[part.id], prev], join, desc)
            m.gripper_slot(pick, part, [part.model_name])
            pick.slots["jig"] = input_slot[part.id]
            press = next((design.joint(j) for j in join.joints if design.joint(j).type == "press_fit"), None)
            mover = m.add_op("press" if press else "place", [part.id], part.id, [pick.id], join, desc)
            if press is not None:
                m.press(mover, press)
            mover.slots["gripper"] = pick.slots["gripper"]
            mover.grasps = pick.grasps
            mover.slots["target_jig"] = target
        else:  # a sub-assembly built on another jig
            sub = parts_of[join.moving]
            anchor_part = design.part(anchor[join.moving])
            mover = m.add_op("transfer", [anchor_part.id, *[p for p in sub if p != anchor_part.id]],
                             f"{join.moving} ({'+'.join(sub)})", [last[join.moving], prev], join, desc)
            m.gripper_slot(mover, anchor_part, [subassembly_model(sub), anchor_part.model_name])
            mover.slots["from_jig"] = holder[join.moving]
            mover.slots["target_jig"] = target
        finished = mover.id
        if any(design.fasteners_of(j) for j in join.joints):
            # the gripper robot parks before the screwdriver comes in: left where it released
            # the part, it hovers over the holes (the twin showed it blocking every IK solution)
            park = m.add_op("go_home", [], f"{'+'.join(join.parts)} (clear for fastening)", [mover.id], join, desc)
            park.slots["gripper"] = mover.slots["gripper"]
            finished = park.id
        prev_screw: list[str] = start
        for joint_id in join.joints:
            for f in design.fasteners_of(joint_id):
                ps = m.add_op("pick_screw", [], f.id, prev_screw, join, desc, fastener=f.id)
                drivers = [s for s in screwdrivers_for(db, f.model) if s.max_torque >= f.torque]
                weak = [s.model for s in screwdrivers_for(db, f.model) if s.max_torque < f.torque]
                why = f"no screwdriver model in the tooling db drives '{f.model}' at {f.torque:g} N m " \
                      f"({', '.join(weak)} too weak)" if weak and not drivers else None
                m.slot(ps, "screwdriver", Slot(f"screwdriver@{f.id}", "screwdriver", tuple(s.model for s in drivers), f.model), why)
                holders = {s.holder for s in drivers}
                feeders = [x.model for h in sorted(holders) for x in feeders_for(db, f.model, h)]
                if drivers:
                    m.slot(ps, "feeder", Slot(f"feeder@{f.id}", "screw_feeder", tuple(dict.fromkeys(feeders)), f.model,
                                              holder_of=ps.slots["screwdriver"]))
                fa = m.add_op("fasten", [], f.id, [ps.id, finished], join, desc, fastener=f.id)
                fa.slots["screwdriver"] = ps.slots["screwdriver"]
                fa.data["torque"] = f.torque
                if access is not None:
                    access.require(f, join.parts, fa.title)
                prev_screw = [fa.id]
                finished = fa.id
        label = join.label
        labels.add(label)
        parts_of[label] = sorted(parts_of[join.base] + parts_of[join.moving])
        anchor[label] = anchor[join.base]
        holder[label] = target
        last[label] = finished
    if m.first_reason is not None:
        raise ToolMatchError(m.first_reason, m.missing)
    return ToolPlan(sequence, m.ops, m.slots, anchor)
