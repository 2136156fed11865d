"""Planning of every design and cell combination, as `aaplan plan` does for one: the
sequences of each design (once), then tool and cell matching, the jig and table check and
plan-time reachability of every sequence in every cell. Each passing sequence becomes a
twin-run `Job`; the others are rows of the results with their reason.

Inputs are all loaded and checked first (`load_inputs`: bad input raises before anything is
written); a combination's outcomes are cached in the store under a key of its inputs.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fcm.cell import Cell
from fcm.design import Design
from fcm.loaders import design_recipes, load_cell, load_design
from fcm.recipe import RecipeBook
from fcm.sequence import AssemblySequence
from fcm.tooling import ToolingDatabase
from planning.cell_matching import check_cell
from planning.errors import PlanningInputError
from planning.explore.bundle import Bundle, Job, bop_path, make_bundle
from planning.explore.store import Store
from planning.tool_matching import check_recipes
from planning.tooling_db import open_tooling

PLAN_STATUSES = ("infeasible", "no_match", "unreachable")
"""Row statuses decided at plan time (no twin run): geometrically infeasible; tool matching,
cell matching or the join on its jig in the cell failed; a target unreachable at plan time."""


@dataclass(frozen=True)
class SweepOptions:
    """How every combination is planned and run: `sequences` (None: all) filters by notation;
    `fixtures`, `reachability`, `fastener_access` as `aaplan plan`; the motion planner's
    `seed` (None: its default) and per-query budget `planning_timeout` [s]; the wall-clock
    limit of one twin run `timeout` [s]."""

    sequences: tuple[str, ...] | None = None
    fixtures: bool = True
    reachability: bool = True
    fastener_access: bool = False
    seed: int | None = None
    planning_timeout: float = 10.0
    timeout: float = 900.0

    def plan_key(self) -> dict[str, Any]:
        return {"sequences": self.sequences, "fixtures": self.fixtures, "reachability": self.reachability,
                "fastener_access": self.fastener_access, "seed": self.seed}


@dataclass
class DesignInput:
    label: str
    design: Design
    recipes: RecipeBook | None
    sequences: list[AssemblySequence]


@dataclass
class Inputs:
    designs: list[DesignInput]
    cells: list[tuple[str, Cell]]
    tooling: ToolingDatabase
    tooling_digest: str


def load_inputs(designs: list[Path], cells: list[Path], tooling: Path, opts: SweepOptions) -> Inputs:
    """Load and check every input; the sequences of every design (with feasibility). Raises
    `FCMError` / `PlanningInputError` (one line) for bad input."""
    from planning.commands.plan import load_sequences

    db = open_tooling(tooling)
    digest = hashlib.sha256(tooling.read_bytes()).hexdigest()
    loaded_cells = []
    for c in cells:
        cell = load_cell(c)
        check_cell(cell, db, str(c))
        loaded_cells.append((str(c), cell))
    out = []
    for d in designs:
        design = load_design(d)
        recipes = design_recipes(design)
        check_recipes(recipes, db, str(recipes.source if recipes else "recipes"))
        seqs = load_sequences(design, None)
        if opts.sequences is not None:
            known = {s.notation for s in seqs}
            missing = [n for n in opts.sequences if n not in known]
            if missing and not any(n in known for n in opts.sequences):
                raise PlanningInputError(str(d), f"--sequence: no sequence {', '.join(map(repr, missing))}; "
                                                 f"sequences are: {', '.join(sorted(known))}")
            seqs = [s for s in seqs if s.notation in opts.sequences]
        out.append(DesignInput(str(d), design, recipes, seqs))
    return Inputs(out, loaded_cells, db, digest)


@dataclass
class Row:
    """One row of the results: a plan-time outcome, or a `job` for the twin."""

    design: str
    cell: str
    sequence: str
    status: str  # infeasible | no_match | unreachable | planned (then `job` is set)
    failed_step: str | None
    reason: str | None
    estimates: dict[str, float]
    job: Job | None = None
    would_pass_with: tuple[str, ...] = ()


def _outcome_rows(d: DesignInput, cell: Cell, inputs: Inputs, bundle: Bundle, opts: SweepOptions) -> list[dict[str, Any]]:
    from planning.fastener_access import FastenerAccess
    from planning.feasibility import FeasibilityOptions
    from planning.fixtures import FixtureCheck
    from planning.planner import evaluate
    from planning.reachability import Reachability

    access = FastenerAccess(d.design) if opts.fastener_access else None
    fixtures = FixtureCheck(d.design, cell, FeasibilityOptions()) if opts.fixtures else None
    reach = Reachability(cell, d.design, tooling=inputs.tooling) if opts.reachability else None
    rows = []
    for s in d.sequences:
        o = evaluate(d.design, s, cell, inputs.tooling, d.recipes, bop_path(bundle), access, fixtures, reach)
        if o.bop is not None and opts.seed is not None:
            o.bop.seed = opts.seed
        status = ("infeasible" if not s.feasible else "unreachable" if o.reachable is False
                  else "no_match" if o.bop is None else "planned")
        est = o.kpis.model_dump(exclude_none=True) if o.kpis is not None else {}
        rows.append({"sequence": s.notation, "status": status, "failed_step": o.failed_step, "reason": o.reason,
                     "would_pass_with": o.would_pass_with, "estimates": est, "bop": o.bop.model_dump_json(indent=2) + "\n" if o.bop is not None else None})
    return rows


def plan_all(inputs: Inputs, opts: SweepOptions, store: Store, log: Any) -> list[Row]:
    """Every combination's rows, in the order designs x cells x sequences; cached plans are
    read from `store`, new ones written to it. `log(message)` gets one line per combination."""
    rows: list[Row] = []
    for d in inputs.designs:
        for label, cell in inputs.cells:
            bundle = make_bundle(d.design, cell)
            key = hashlib.sha256(json.dumps({"bundle": bundle.digest(), "tooling": inputs.tooling_digest,
                                             "options": opts.plan_key()}, sort_keys=True).encode()).hexdigest()
            outcomes = store.plan(key)
            cached = outcomes is not None
            if outcomes is None:
                outcomes = _outcome_rows(d, cell, inputs, bundle, opts)
                store.put_plan(key, d.label, label, outcomes)
            passing = [o["sequence"] for o in outcomes if o["status"] == "planned"]
            log(f"planned {d.label} in {label}{' (stored)' if cached else ''}: {len(outcomes)} sequences, "
                f"{len(passing)} to run in the twin{': ' + ', '.join(passing) if passing else ''}")
            for o in outcomes:
                job = None if o["bop"] is None else Job(d.label, label, o["sequence"], bundle, o["bop"],
                                                          opts.planning_timeout, opts.timeout)
                rows.append(Row(d.label, label, o["sequence"], o["status"], o["failed_step"], o["reason"],
                                o["estimates"], job, tuple(o.get("would_pass_with") or ())))
    return rows
