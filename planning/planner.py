"""Tool and cell matching of one sequence, and the choice of the best passing one by a KPI
(what `aaplan plan` and `planning.api.plan` run for every sequence)."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from fcm import files
from fcm.bop import BOP, KPIs
from fcm.cell import Cell
from fcm.design import Design
from fcm.recipe import RecipeBook
from fcm.sequence import AssemblySequence
from fcm.tooling import ToolingDatabase
from planning.bop import build_bop
from planning.cell_matching import CellMatchError, match_cell, suggest_additions
from planning.fastener_access import FastenerAccess, FastenerAccessError
from planning.fixtures import FixtureCheck
from planning.kpi import estimate
from planning.reachability import Reachability, ReachabilityError
from planning.tool_matching import ToolMatchError, match_tools
from planning.workspace import schedule_workspace

Kpi = Literal["time", "tooling-cost", "energy"]
KPI_FIELD: dict[str, str] = {"time": "cycle_time", "tooling-cost": "tooling_cost", "energy": "energy"}


@dataclass
class Outcome:
    """What planning one sequence gave: `reason` is None when it passed cell matching."""

    sequence: AssemblySequence
    cell_match: bool = False
    reason: str | None = None
    would_pass_with: list[str] = field(default_factory=list)
    bop: BOP | None = None
    reachable: bool | None = None  # None: not checked (no cell match, or --no-reachability)
    unreachable: ReachabilityError | None = None  # the plan-time failure when `reachable` is False
    warnings: list[str] = field(default_factory=list)
    failed_step: str | None = None
    """The PL step name of the operation that failed matching or reachability (`op10 fasten
    s_ab1`), when one operation is to blame."""

    @property
    def kpis(self) -> KPIs | None:
        return self.bop.kpis if self.bop else None

    def as_json(self) -> dict[str, Any]:
        return {"notation": self.sequence.notation, "feasible": self.sequence.feasible, "cell_match": self.cell_match,
                "reachable": self.reachable, "reason": self.reason, "would_pass_with": self.would_pass_with,
                "warnings": self.warnings,
                "kpis": self.kpis.model_dump() if self.kpis else None}


def infeasible_reason(seq: AssemblySequence) -> str:
    for j in seq.joins:
        if not j.feasible:
            why = "; ".join(j.blocked) if j.blocked else "no free insertion direction"
            return f"infeasible: join {j.label} ({j.moving} onto {j.base}): {why}"
    return "infeasible"


def evaluate(design: Design, seq: AssemblySequence, cell: Cell, db: ToolingDatabase, recipes: RecipeBook | None,
             bop_path: Path | None = None, access: FastenerAccess | None = None,
             fixtures: FixtureCheck | None = None, reach: Reachability | None = None) -> Outcome:
    """Tool matching (with `access`: every screw hole open when driven), cell matching, with
    `fixtures` every join re-checked on its jig and table (the insertion directions the BOP
    uses are then those), the BOP scheduled for the robots' workspaces, and KPIs of one
    sequence; with `reach`, every target of the BOP reached at plan time."""
    out = Outcome(seq)
    if not seq.feasible or not all(j.feasible for j in seq.joins):
        out.reason = infeasible_reason(seq)
        return out
    try:
        plan = match_tools(design, seq, db, recipes, access)
    except FastenerAccessError as exc:
        out.reason, out.would_pass_with = exc.reason, exc.would_pass_with
        return out
    except ToolMatchError as exc:
        out.reason, out.would_pass_with = exc.reason, [m.describe() for m in exc.missing]
        return out
    try:
        match = match_cell(plan, cell, db)
    except CellMatchError as exc:
        out.reason, out.would_pass_with = exc.reason, suggest_additions(plan, cell, db)
        if exc.op is not None:
            subject = "+".join(exc.op.parts) if exc.op.parts else (exc.op.fastener or "")
            out.failed_step = f"{exc.op.id} {exc.op.kind} {subject}".rstrip()
        return out
    if fixtures is not None:
        blocked = fixtures.apply(match, db)
        if blocked is not None:
            out.reason = blocked.reason()
            return out
    bop = schedule_workspace(build_bop(match, design, db, bop_path), cell)
    bop.kpis = estimate(bop, cell, db)
    out.cell_match, out.warnings = True, fallback_grasps(bop, design)
    if reach is not None:
        try:
            reach.check(bop)
        except ReachabilityError as exc:
            out.reachable, out.reason, out.unreachable, out.failed_step = False, exc.reason, exc, exc.operation
            return out
        out.reachable = True
    out.bop = bop
    return out


def fallback_grasps(bop: BOP, design: Design) -> list[str]:
    """Warnings for the grasps computed from a joint axis (no recipe, no tooling-db grasp):
    each is also recorded in its operations' parameters as `grasp_warning`."""
    out: dict[str, str] = {}
    for op in bop.operations:
        prm = op.parameters
        if prm.get("grasp_source") != "joint axis":
            continue
        part = design.part(prm["part"])
        gripper = op.models.get("gripper", "?")
        msg = out.setdefault(part.id, f"{op.id} {op.kind} {part.id}: no recipe and no tooling-db grasp for part model "
                             f"'{part.model_name}' with gripper model '{gripper}': a grasp computed from its joint axis "
                             f"is used (TCP on the part origin's axis line, +z along the axis); add a recipe for it")
        prm["grasp_warning"] = msg
    return list(out.values())


def choose(outcomes: list[Outcome], kpi: Kpi) -> Outcome | None:
    """The passing outcome with the smallest KPI (first in sequence order on ties)."""
    passing = [o for o in outcomes if o.bop is not None]
    key = KPI_FIELD[kpi]
    return min(passing, key=lambda o: getattr(o.kpis, key) or 0.0, default=None)


def bop_file_name(notation: str) -> str:
    """`bop_ABDC.json`; a notation with spaces (multi-letter part ids) gets underscores."""
    return "bop_" + "".join(c if c.isalnum() or c in "-+" else "_" for c in notation) + ".json"


def write_all(outcomes: list[Outcome], folder: Path, made_for: Path) -> list[Path]:
    """Write each passing outcome's BOP into `folder`; their design and cell references,
    made relative to the folder of `made_for` (the `-o` file), are re-based onto `folder`."""
    written = []
    for o in outcomes:
        if o.bop is None:
            continue
        update = {key: os.path.relpath((made_for.resolve().parent / getattr(o.bop, key)).resolve(), folder.resolve())
                  for key in ("design", "cell")}
        path = folder / bop_file_name(o.sequence.notation)
        files.write_atomic(path, o.bop.model_copy(update=update).model_dump_json(indent=2) + "\n", make_parents=True)
        written.append(path)
    return written
