"""The public Python API: the whole pipeline from a notebook, with FCM objects in and out.

    from planning import api
    design = api.load_design("examples/paper_profiles/design_v2.json")
    analysis = api.sequences(design)                 # 8 sequences, feasibility checked
    result = api.plan(design, "examples/paper_profiles/cell.json",
                      "examples/paper_profiles/tooling.json", out="out/bop.json")
    program = api.compile_bop(result.bop_file, "out/assembly.pl")
    run = api.run(program, backend="sim")            # run.status == "completed"

`import_cad` turns a STEP or glTF assembly into a design first. Bad input raises
`fcm.errors.FCMError` or `planning.errors.PlanningInputError` (one line, as the CLIs print);
nothing here prints. `aaplan import` and `aaplan plan` call the same functions.
"""

from __future__ import annotations

import dataclasses
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from fcm.bop import BOP
from fcm.cell import Cell
from fcm.design import Design
from fcm.loaders import design_recipes, load_cell, load_recipes
from fcm.loaders import load_design as _load_design
from fcm.recipe import RecipeBook
from fcm.report import RunReport
from fcm.sequence import AssemblySequence
from fcm.tooling import ToolingDatabase
from planning.cad import ImportOptions, ImportReport
from planning.cad import import_cad as _import_cad
from planning.cad.write import atomic_write
from planning.cell_matching import check_cell
from planning.errors import PlanningInputError
from planning.fastener_access import FastenerAccess
from planning.planner import Kpi, Outcome, choose, evaluate, write_all
from planning.tool_matching import check_recipes
from planning.tooling_db import open_tooling

PathLike = str | os.PathLike[str]

__all__ = ["ImportOptions", "ImportReport", "PlanResult", "RunResult", "compile_bop", "import_cad", "load_design",
           "plan", "run", "sequences"]


def load_design(path: PathLike) -> Design:
    """Load and check a design file (meshes, units, ids); its `source` is the file."""
    return _load_design(Path(path))


def import_cad(model: PathLike, out: PathLike, options: ImportOptions | None = None, **kwargs: Any) -> ImportReport:
    """Import a STEP or glTF assembly and write the design `out` with its meshes.
    `kwargs` are `ImportOptions` fields (units='mm', deflection=1e-4 [m], ...)."""
    opts = dataclasses.replace(options or ImportOptions(), **kwargs)
    return _import_cad(Path(model), Path(out), opts)


def sequences(design: Design | PathLike, method: str = "exact", substeps: int | None = None,
              tolerance: float | None = None, limit: int | None = None, feasibility: bool = True) -> Any:
    """The liaison graph, the sequences and their geometric feasibility
    (`planning.analysis.SequenceAnalysis`: `count`, `feasible_count`, `sequences`), as
    `aaplan sequences --method M [--substeps K] [--tolerance D]`."""
    from planning.analysis import SequenceOptions, analyse_sequences

    d = design if isinstance(design, Design) else load_design(design)
    options = SequenceOptions(feasibility=feasibility, check=feasibility_options(method, substeps, tolerance))
    return analyse_sequences(d, options, limit=limit)


def feasibility_options(method: str = "exact", substeps: int | None = None, tolerance: float | None = None) -> Any:
    """`planning.feasibility.FeasibilityOptions`, checked: `substeps` >= 1 and only with the
    paper's method, `tolerance` >= 0 [design units]."""
    from planning.feasibility import FeasibilityOptions

    if method not in ("exact", "paper"):
        raise PlanningInputError("method", f"expected 'exact' or 'paper', got '{method}'")
    if substeps is not None and (substeps < 1 or method != "paper"):
        raise PlanningInputError("substeps", f"expected an integer >= 1 with method 'paper', got {substeps} "
                                             f"with method '{method}'")
    if tolerance is not None and not tolerance >= 0:
        raise PlanningInputError("tolerance", f"expected a length >= 0, got {tolerance:g}")
    return FeasibilityOptions(method=method, substeps=substeps or 1, tolerance=tolerance)  # type: ignore[arg-type]


@dataclass
class PlanResult:
    """Every sequence's `outcomes` (feasible, cell_match, reason), the `best` one by the
    KPI, its `bop` and the file it was written to (None when none passes or no `out`);
    `warnings` from the physical checks and the fixture re-check (the best outcome's own are
    in `best.warnings`); `all_bops` the files `all_bops=DIR` wrote."""

    outcomes: list[Outcome]
    best: Outcome | None
    bop_file: Path | None
    warnings: list[str] = dataclasses.field(default_factory=list)
    all_bops: list[Path] = dataclasses.field(default_factory=list)
    cell: Cell | None = None
    reachability: Any = None  # planning.reachability.Reachability, for the plan-time failure picture

    @property
    def bop(self) -> BOP | None:
        return self.best.bop if self.best is not None else None

    def outcome(self, notation: str) -> Outcome:
        for o in self.outcomes:
            if o.sequence.notation == notation:
                return o
        raise KeyError(f"sequence '{notation}' does not exist; sequences: {', '.join(o.sequence.notation for o in self.outcomes)}")


class PlanProgress(Protocol):
    """What `plan` reports while it works (`aaplan plan` shows it on stderr)."""

    def found(self, sequences: list[AssemblySequence], took: float) -> None:
        """The sequences to match, found in `took` [s]."""

    def matched(self, outcome: Outcome) -> None:
        """One sequence matched."""


def plan(design: Design | PathLike, cell: Cell | PathLike, tooling: ToolingDatabase | PathLike,
         out: PathLike | None = None, recipes: RecipeBook | PathLike | None = None, kpi: Kpi = "time",
         method: str = "exact", substeps: int | None = None, fastener_access: bool = False,
         sequence: str | None = None, fixtures: bool = True, reachability: bool = True, *,
         tolerance: float | None = None, feasibility: Any = None, limit: int | None = None, seed: int | None = None,
         physical: bool = True, all_bops: PathLike | None = None, progress: PlanProgress | None = None,
         names: dict[str, str] | None = None) -> PlanResult:
    """Tool and cell matching of every sequence (or only `sequence`; at most `limit`), as
    `aaplan plan`, which calls it: with `physical` the design checked against the tooling
    first (planning.physical), with `fixtures` every join re-checked on its jig and the table
    (off: `--no-fixtures`), with `reachability` every target of the BOP reached at plan time
    (off: `--no-reachability`, the paper's flow); the best BOP by `kpi` (with `seed` as its
    motion planner seed) written to `out` when given (its references relative to it), and
    with `all_bops` every passing one into that folder. `feasibility` (FeasibilityOptions)
    replaces `method`, `substeps`, `tolerance`. `names` maps 'design', 'cell', 'tooling',
    'recipes' to the file names used in messages."""
    from planning.fixtures import FixtureCheck
    from planning.physical import check_physical
    from planning.reachability import Reachability

    d = design if isinstance(design, Design) else load_design(design)
    book = recipes if isinstance(recipes, RecipeBook) else (
        load_recipes(Path(recipes), d) if recipes is not None else design_recipes(d))
    given = dict(names or {})
    name = {"design": str(design if not isinstance(design, Design) else (d.source or d.name)),
            "cell": str(cell if not isinstance(cell, Cell) else (cell.source or "cell")),
            "tooling": str(tooling if not isinstance(tooling, ToolingDatabase) else "tooling"),
            "recipes": str(recipes if recipes is not None and not isinstance(recipes, RecipeBook)
                           else (book.source if book else "recipes"))} | given
    db = tooling if isinstance(tooling, ToolingDatabase) else open_tooling(Path(tooling))
    check_recipes(book, db, name["recipes"])
    c = cell if isinstance(cell, Cell) else load_cell(Path(cell))
    check_cell(c, db, name["cell"])
    warnings = check_physical(d, db, book, {k: name[k] for k in ("design", "tooling", "recipes")}) if physical else []
    check = feasibility if feasibility is not None else feasibility_options(method, substeps, tolerance)
    t0 = time.monotonic()
    from planning.analysis import SequenceOptions, analyse_sequences

    seqs = list(analyse_sequences(d, SequenceOptions(check=check), limit=limit).sequences)
    took = time.monotonic() - t0
    if sequence is not None:
        chosen = [s for s in seqs if s.notation == sequence]
        if not chosen:
            raise PlanningInputError(name["design"], f"--sequence: no sequence '{sequence}'; sequences are: "
                                                     f"{', '.join(s.notation for s in seqs)}")
        seqs = chosen
    if progress is not None:
        progress.found(seqs, took)
    out_path = Path(out) if out is not None else (Path.cwd() / "bop.json")
    access = FastenerAccess(d) if fastener_access else None
    fixture_check = FixtureCheck(d, c, check) if fixtures else None
    reach = Reachability(c, d, tooling=db) if reachability else None
    outcomes = []
    for s in seqs:
        outcomes.append(evaluate(d, s, c, db, book, out_path, access, fixture_check, reach))
        if progress is not None:
            progress.matched(outcomes[-1])
    if seed is not None:
        for o in outcomes:
            if o.bop is not None:
                o.bop.seed = seed
    best = choose(outcomes, kpi)
    written = None
    if best is not None and best.bop is not None and out is not None:
        atomic_write(out_path, (best.bop.model_dump_json(indent=2) + "\n").encode())
        written = out_path
    extra = write_all(outcomes, Path(all_bops), out_path) if all_bops is not None else []
    if fixture_check is not None:  # a direction the exact test found free but the step-wise re-check did not
        warnings += [f"the step-wise re-check met a part where the exact test found the way free (a bug; the "
                     f"next free direction is used): {w}" for w in fixture_check.disagreements]
    return PlanResult(outcomes, best, written, warnings, extra, c, reach)


def compile_bop(bop_file: PathLike, out: PathLike | None = None) -> Path:
    """Link the BOP file with the operation templates into one PL program (`plc`), written
    to `out` (default: assembly.pl beside the BOP). Returns the program file."""
    from compiler.linker import link_file

    bop = Path(bop_file)
    target = Path(out) if out is not None else bop.with_name("assembly.pl")
    ref = Path(os.path.relpath(bop.resolve(), target.resolve().parent)).as_posix()
    linked = link_file(str(bop), (), output_name=target.name, bop_ref=ref)
    atomic_write(target, linked.text.encode())
    return target


@dataclass
class RunResult:
    """A program run: the FCM `report` (status, steps, final part poses, KPIs)."""

    report: RunReport
    raw: dict[str, Any]

    @property
    def status(self) -> str:
        return self.report.status


def run(program: PathLike, backend: str = "null", **options: str) -> RunResult:
    """Run a PL program on `backend` ('null', 'sim', 'ur'); `options` as `plvm
    --backend-option KEY=VALUE`. PL errors raise `pl_lang.errors.PLError`."""
    from pl_lang.loader import load_file
    from vm.backend import Closes
    from vm.backends import get_factory
    from vm.cli import report
    from vm.machine import Machine
    from vm.run import build

    unit = load_file(str(program))
    exe = build(unit)
    be = get_factory(backend)({"program": str(Path(program)), **options})
    try:
        result = Machine(exe, be).run()
    finally:
        if isinstance(be, Closes):
            be.close()
    raw = report(result, be, unit)
    return RunResult(run_report(raw, str(program), backend), raw)


def run_report(raw: dict[str, Any], program: str, backend: str) -> RunReport:
    """The FCM `RunReport` of `plvm --report`'s JSON (`raw`)."""
    from fcm.bop import KPIs

    steps = [{"name": s["name"], "status": s["status"], "error": s["error"], "started": s["start"], "ended": s["end"]}
             for s in raw["steps"]]
    err = raw.get("error")
    kpis = {k: v for k, v in (raw.get("kpis") or {}).items() if k in KPIs.model_fields}
    return RunReport.model_validate({
        "program": program, "backend": backend, "status": "completed" if raw["status"] == "completed" else "failed",
        "steps": steps, "parts": raw["parts"], "kpis": kpis, "error": err["message"] if err else None})
