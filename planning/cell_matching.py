"""Cell matching (paper, "Cell matching"): levels for operations, cell resources for slots.

Operations are sorted topologically and each gets a level (its longest dependency chain;
`networkx.topological_generations`): operations on one level may run in parallel. Each
slot of tool matching (one continuous use of one resource) spans the levels from its first
to its last operation (an assembly jig to the end unless its sub-assembly is transferred
away); slots whose spans overlap need distinct instances. An instance fits a slot when its
model is one of the slot's tooling models (jigs also by role; grippers and screwdrivers
only when mounted on a robot; feeders only with the holder type of the screwdriver that
picks there). The search is a depth-first assignment in order of first use; where none
exists, `CellMatchError` names the operation and the resource model it could not assign.
`suggest_additions` answers what the paper leaves open: which resources would make it pass.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import networkx as nx

from fcm.cell import Cell, CellJig, CellScrewFeeder, Robot, Tool
from fcm.pose import Pose
from fcm.tooling import ToolingDatabase
from planning.errors import PlanningError, PlanningInputError
from planning.tool_matching import PlannedOp, ResourceKind, Slot, ToolPlan

SEARCH_LIMIT = 20000
"""Assignment attempts before the search gives up (reported as a failure)."""
SUGGEST_ROUNDS = 12
"""Resources `suggest_additions` adds at most."""


@dataclass(frozen=True)
class Instance:
    """A resource of the cell; `robot` carries it (tools), `role` of jigs."""

    id: str
    kind: ResourceKind
    model: str
    robot: str | None = None
    role: str | None = None


@dataclass
class CellMatch:
    plan: ToolPlan
    cell: Cell
    levels: dict[str, int]
    assignment: dict[str, Instance]  # slot id -> instance

    def resources(self, op: PlannedOp) -> dict[str, str]:
        """role -> cell id of one operation, with the robot of its tool."""
        out = {role: self.assignment[s].id for role, s in op.slots.items()}
        for role in ("gripper", "screwdriver"):
            if role in op.slots and self.assignment[op.slots[role]].robot:
                out["robot"] = str(self.assignment[op.slots[role]].robot)
        return out


class CellMatchError(PlanningError):
    """No cell resource could be assigned: `op` and `slot` name what failed."""

    def __init__(self, reason: str, op: PlannedOp | None, slot: Slot | None) -> None:
        self.reason, self.op, self.slot = reason, op, slot
        super().__init__(reason)


def check_cell(cell: Cell, db: ToolingDatabase, file: str = "cell") -> None:
    """Every model in the cell exists in the tooling database of its kind (bad input)."""
    if not cell.robots:
        raise PlanningInputError(file, "robots: a cell needs at least one robot")
    kinds: dict[str, list[Any]] = {"gripper": db.grippers, "screwdriver": db.screwdrivers}
    for i, t in enumerate(cell.tools):
        known = [x.model for x in kinds[t.kind]]
        if t.model not in known:
            raise PlanningInputError(file, f"tools[{i}].model: unknown {t.kind} model '{t.model}'; tooling {t.kind}s are: {', '.join(known) or 'none'}")
    for i, j in enumerate(cell.jigs):
        known = [x.model for x in db.jigs]
        if j.model not in known:
            raise PlanningInputError(file, f"jigs[{i}].model: unknown jig model '{j.model}'; tooling jigs are: {', '.join(known) or 'none'}")
    for i, f in enumerate(cell.screw_feeders):
        known = [x.model for x in db.screw_feeders]
        if f.model not in known:
            raise PlanningInputError(file, f"screw_feeders[{i}].model: unknown screw feeder model '{f.model}'; tooling screw feeders are: {', '.join(known) or 'none'}")


def instances(cell: Cell) -> list[Instance]:
    out: list[Instance] = []
    for t in cell.tools:
        robot = cell.robot_with_tool(t.id)
        if robot is not None:
            out.append(Instance(t.id, t.kind, t.model, robot=robot.id))
    out += [Instance(j.id, "jig", j.model, role=j.role) for j in cell.jigs]
    out += [Instance(f.id, "screw_feeder", f.model) for f in cell.screw_feeders]
    return out


def assign_levels(ops: list[PlannedOp]) -> dict[str, int]:
    """Level of each operation: the length of its longest chain of dependencies."""
    g: nx.DiGraph = nx.DiGraph()
    g.add_nodes_from(o.id for o in ops)
    g.add_edges_from((d, o.id) for o in ops for d in o.depends_on)
    return {n: lvl for lvl, gen in enumerate(nx.topological_generations(g)) for n in gen}


def _spans(plan: ToolPlan, levels: dict[str, int]) -> dict[str, tuple[int, int, PlannedOp]]:
    """slot id -> (first level, last level, first operation using it)."""
    end = max(levels.values()) + 1
    spans: dict[str, tuple[int, int, PlannedOp]] = {}
    released = {op.slots["from_jig"] for op in plan.operations if "from_jig" in op.slots}
    for op in plan.operations:
        for sid in op.slots.values():
            lv = levels[op.id]
            if sid not in spans:
                spans[sid] = (lv, lv, op)
            else:
                a, b, first = spans[sid]
                spans[sid] = (min(a, lv), max(b, lv), first if a <= lv else op)
    for sid, (a, _b, first) in list(spans.items()):
        slot = plan.slots[sid]
        if slot.kind == "jig" and slot.jig_role == "assembly" and sid not in released:
            spans[sid] = (a, end, first)
    return spans


def _short(op: PlannedOp) -> str:
    return f"{op.id} {op.kind} {op.subject}"


def _jig_summary(cell: Cell, db: ToolingDatabase, role: str | None) -> str:
    holds = {j.model: j.holds for j in db.jigs}
    jigs = [j for j in cell.jigs if j.role == role]
    return "; ".join(f"{j.id} holds {', '.join(holds.get(j.model, []))}" for j in jigs) or "none"


def match_cell(plan: ToolPlan, cell: Cell, db: ToolingDatabase) -> CellMatch:
    """Levels and one cell instance per slot, or `CellMatchError` with the exact reason."""
    levels = assign_levels(plan.operations)
    spans = _spans(plan, levels)
    order = sorted(spans, key=lambda s: (spans[s][0], int(spans[s][2].id[2:])))
    insts = instances(cell)
    holder_of = {s.model: s.holder for s in db.screwdrivers} | {f.model: f.holder for f in db.screw_feeders}
    assignment: dict[str, Instance] = {}
    deepest: list[tuple[int, str]] = [(-1, "")]
    steps = [0]

    def fits(sid: str, inst: Instance) -> bool:
        slot = plan.slots[sid]
        if inst.kind != slot.kind or inst.model not in slot.models:
            return False
        if slot.kind == "jig" and inst.role != slot.jig_role:
            return False
        if slot.holder_of is not None and slot.holder_of in assignment and holder_of.get(inst.model) != holder_of.get(assignment[slot.holder_of].model):
            return False
        return True

    def busy(sid: str, inst: Instance) -> list[str]:
        a, b, _ = spans[sid]
        return [o for o, i in assignment.items() if i.id == inst.id and not (spans[o][1] < a or spans[o][0] > b)]

    def reason(sid: str) -> str:
        slot = plan.slots[sid]
        a, _, op = spans[sid]
        candidates = [i for i in insts if fits(sid, i)]
        if not candidates:
            models = ", ".join(slot.models)
            if slot.kind == "jig":
                return (f"{op.title}: no {slot.jig_role} jig for model '{slot.serves}' in cell '{cell.name}' "
                        f"({slot.jig_role} jigs: {_jig_summary(cell, db, slot.jig_role)}; tooling jigs holding it: {models})")
            if slot.kind == "screw_feeder":
                return f"{op.title}: no screw feeder of model {models} for screw '{slot.serves}' with the screwdriver's holder in cell '{cell.name}'"
            return f"{op.title}: no {slot.kind} of model {models} (for '{slot.serves}') mounted on a robot in cell '{cell.name}'"
        users = []
        for c in candidates:
            users += [f"{c.id}{' on ' + c.robot if c.robot else ''}: {_short(spans[o][2])}" for o in busy(sid, c)[:1]]
        what = f"{slot.jig_role} jig" if slot.kind == "jig" else slot.kind.replace("_", " ")
        return (f"{op.title}: every {what} of model {', '.join(sorted({c.model for c in candidates}))} "
                f"in cell '{cell.name}' ({len(candidates)}) is in use on level {a} ({'; '.join(users)})")

    def search(k: int) -> bool:
        steps[0] += 1
        if k == len(order):
            return True
        if steps[0] > SEARCH_LIMIT:
            return False
        sid = order[k]
        for inst in insts:
            if fits(sid, inst) and not busy(sid, inst):
                assignment[sid] = inst
                if search(k + 1):
                    return True
                del assignment[sid]
        if k > deepest[0][0]:
            deepest[0] = (k, reason(sid))
        return False

    for sid in order:  # a resource missing altogether is the reason before any contention
        if not any(fits(sid, i) for i in insts):
            raise CellMatchError(reason(sid), spans[sid][2], plan.slots[sid])
    if not search(0):
        k = deepest[0][0]
        sid = order[k]
        msg = deepest[0][1] if steps[0] <= SEARCH_LIMIT else f"search gave up after {SEARCH_LIMIT} attempts; {deepest[0][1]}"
        raise CellMatchError(msg, spans[sid][2], plan.slots[sid])
    return CellMatch(plan, cell, levels, dict(assignment))


def _add(cell: Cell, slot: Slot, db: ToolingDatabase, n: int) -> str:
    """Add one virtual instance serving `slot` to `cell`; returns its description."""
    model = slot.models[0]
    if slot.kind == "jig":
        cell.jigs.append(CellJig(id=f"added_jig_{n}", model=model, pose=Pose(), role=slot.jig_role or "input"))
        return f"+1 {slot.jig_role} jig holding {slot.serves} (tooling db: {', '.join(slot.models)})"
    if slot.kind == "screw_feeder":
        cell.screw_feeders.append(CellScrewFeeder(id=f"added_feeder_{n}", model=model, pose=Pose()))
        return f"+1 screw feeder for {slot.serves} (tooling db: {', '.join(slot.models)})"
    cell.tools.append(Tool(id=f"added_{slot.kind}_{n}", model=model, kind=slot.kind, tcp=Pose(),
                           mass=0.0, mesh=None))
    cell.robots.append(Robot(id=f"added_robot_{n}", base=Pose(), tool=f"added_{slot.kind}_{n}"))
    return f"+1 robot with a {slot.kind} of model {model} (serves {slot.serves}; tooling db: {', '.join(slot.models)})"


def suggest_additions(plan: ToolPlan, cell: Cell, db: ToolingDatabase) -> list[str]:
    """Resources (by model) that, added to the cell, make the plan pass cell matching."""
    trial = cell.model_copy(deep=True)
    out: list[str] = []
    for n in range(1, SUGGEST_ROUNDS + 1):
        try:
            match_cell(plan, trial, db)
            return out
        except CellMatchError as exc:
            if exc.slot is None:
                break
            if exc.slot.kind == "screw_feeder":
                drivers = {i.model for i in instances(trial) if i.kind == "screwdriver"}
                holders = {s.holder for s in db.screwdrivers if s.model in drivers}
                fits = [m for m in exc.slot.models if any(f.model == m and f.holder in holders for f in db.screw_feeders)]
                slot = Slot(exc.slot.id, exc.slot.kind, tuple(fits) or exc.slot.models, exc.slot.serves)
            else:
                slot = exc.slot
            out.append(_add(trial, slot, db, n))
    out.append("(no assignment found within the suggestion budget)")
    return out
