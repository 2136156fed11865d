"""Feasibility benchmark on the corpus (tests/planning/feas_corpus) against its cached ground
truth (ground_truth.json, computed by the independent oracle), in one run:

- default: the checker with `FeasibilityOptions()` (whatever the default method is);
- paper: the paper's stepwise test, step 0.75 x the smallest part's diagonal, K = 1
  (`method="paper"` where the options have a `method`);
- fine: the stepwise test with `substeps` chosen so the step is at most 0.2 mm.

Per case and method: wall time [s] and CPU time [s] of this process (checker set-up and all
joins; mesh files parsed before), collision queries, joins whose
verdict is right, joins whose free insertion directions among the axis candidates are right
(`directions_ok`, compared exactly as before the free cone) and joins whose free-cone part is
right (`cone_ok`: the proposals and the oracle's verdicts on them, within 1e-4 rad; the paper
and fine methods propose none, so they miss it wherever the cone has a direction). Then the 4x4
grid of 0.1 m cubes: wall and CPU time [s] and peak memory [MB] of `aaplan sequences` in
a subprocess (skip with --no-grid; it takes minutes today). The grid goal compares CPU time,
as the machine's cores are shared.

    python bench/feasibility.py [--json] [--cases a,b] [--no-grid] [--grid N] [--grid-timeout S]

Goals: 100 % of joins and directions right (default); default time <= 3x paper; default
>= 10x faster than fine; the 4x4 grid >= 3x faster than 279 s with peak memory <= 500 MB.
The time goals are given on wall time and, as `*_cpu_*`, on CPU time (what a loaded, shared
machine does not distort).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests" / "planning")]

from feas_corpus.make_corpus import CASES, build  # noqa: E402
from feas_corpus.truth import TRUTH, cone_right, free_directions, vec  # noqa: E402

from fcm.loaders import load_design  # noqa: E402
from planning.feasibility import FeasibilityChecker, FeasibilityOptions  # noqa: E402
from planning.liaison import placed_meshes  # noqa: E402

GRID_ANCHOR_S, GRID_ANCHOR_MB = 279.0, 1100.0
"""The 4x4 grid as measured when the issue was filed (paper step, K = 1)."""
FINE_STEP = 0.0002


def _options(**kw: Any) -> FeasibilityOptions:
    """FeasibilityOptions with the fields it has (method= only once it exists)."""
    names = {f.name for f in dataclasses.fields(FeasibilityOptions)}
    return FeasibilityOptions(**{k: v for k, v in kw.items() if k in names})


def run_method(path: Path, name: str, options: FeasibilityOptions) -> dict[str, Any]:
    """One method on one case; mesh files are already parsed (see `warm`), the checker's own
    set-up is timed."""
    t, cpu = time.perf_counter(), time.process_time()
    try:
        checker = FeasibilityChecker(load_design(path), path, options)
    except Exception as exc:  # the current fcm rejects the nut's `thread`
        return {"error": f"{type(exc).__name__}: {str(exc)[:160]}", "verdicts_ok": 0, "directions_ok": 0, "cone_ok": 0,
                "joins": len(TRUTH[name]["joins"]), "seconds": round(time.perf_counter() - t, 3),
                "cpu_s": round(time.process_time() - cpu, 3), "queries": 0}
    verdicts = directions = cone = 0
    for j in TRUTH[name]["joins"]:
        feasible, free = free_directions(checker, frozenset(j["base"]), frozenset(j["moving"]), j)
        verdicts += feasible == j["feasible"]
        directions += feasible == j["feasible"] and free == [vec(d) for d in j["free_directions"]]
        cone += cone_right(checker, j)
    return {"seconds": round(time.perf_counter() - t, 3), "cpu_s": round(time.process_time() - cpu, 3),
            "queries": checker.queries,
            "joins": len(TRUTH[name]["joins"]), "verdicts_ok": verdicts, "directions_ok": directions, "cone_ok": cone}


def warm(path: Path) -> None:
    """Parse the case's mesh files once (fcm.mesh caches them), so no method pays for it."""
    try:
        placed_meshes(load_design(path), path)
    except Exception:
        pass  # run_method reports it


def fine_options(path: Path) -> FeasibilityOptions:
    paper = FeasibilityChecker(load_design(path), path, _options(step_ratio=0.75, substeps=1, method="paper"))
    step = paper.step(frozenset(p.id for p in paper.design.parts))
    return _options(step_ratio=0.75, substeps=max(1, math.ceil(step / FINE_STEP)), method="paper")


def grid(folder: Path, timeout: float, n: int = 4) -> dict[str, Any]:
    """`aaplan sequences` on the 4x4 grid of cubes in a subprocess: time, CPU time, peak RSS."""
    sys.path.insert(0, str(ROOT / "bench"))
    from sequences import grid_design  # bench/sequences.py

    path = grid_design(folder / f"grid{n}x{n}", n, n)
    code = ("import resource, sys, time; from planning.cli import main; t = time.perf_counter(); "
            f"rc = main(['sequences', {str(path)!r}, '--json', '--limit', '1']); "
            "u = resource.getrusage(resource.RUSAGE_SELF); "
            "hwm = [int(ln.split()[1]) for ln in open('/proc/self/status') if ln.startswith('VmHWM:')]; "
            "print('BENCH', rc, time.perf_counter() - t, (hwm or [u.ru_maxrss])[0], u.ru_utime + u.ru_stime, file=sys.stderr)")
    t = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=timeout,
                              env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    except subprocess.TimeoutExpired:
        return {"timeout_s": timeout, "seconds": None, "peak_mb": None}
    wall = time.perf_counter() - t
    line = [ln for ln in proc.stderr.splitlines() if ln.startswith("BENCH")]
    if not line:
        return {"error": proc.stderr.strip()[-300:], "seconds": round(wall, 2), "peak_mb": None}
    _, rc, secs, rss, cpu = line[-1].split()
    out = json.loads(proc.stdout) if proc.stdout.strip() else {}
    # The child's own high-water mark (VmHWM, its address space since exec). Not ru_maxrss of
    # RUSAGE_CHILDREN: Linux counts there the bench's own memory copied at the fork (measured:
    # 476 MB after the corpus against 222 MB for the grid's process itself).
    return {"rc": int(rc), "seconds": round(float(secs), 2), "cpu_s": round(float(cpu), 2), "wall_s": round(wall, 2),
            "peak_mb": round(int(rss) / 1024, 1), "count": out.get("count"),
            "feasible_count": out.get("feasible_count")}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--cases", help="comma-separated case names (default: all with a ground truth)")
    ap.add_argument("--no-grid", action="store_true")
    ap.add_argument("--grid-timeout", type=float, default=1800.0)
    ap.add_argument("--grid", type=int, default=4, metavar="N", help="N x N grid (goals hold for 4)")
    args = ap.parse_args()
    from fcm.paths import allow_outside_paths

    allow_outside_paths()  # the third-party cases name meshes in ../shared/testdata
    names = args.cases.split(",") if args.cases else [n for n in CASES if n in TRUTH]
    log = sys.stderr if args.json else sys.stdout
    cases: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            try:
                path = build(Path(tmp), [name])[name]
            except BaseException as exc:  # pytest.skip: ../shared/testdata absent
                cases[name] = {"skipped": str(exc)[:120]}
                continue
            warm(path)
            row: dict[str, Any] = {"default": run_method(path, name, FeasibilityOptions()),
                                   "paper": run_method(path, name, _options(step_ratio=0.75, substeps=1, method="paper"))}
            try:
                fine = fine_options(path)
                row["fine"] = {"substeps": fine.substeps, **run_method(path, name, fine)}
            except Exception as exc:
                row["fine"] = {"error": f"{type(exc).__name__}: {str(exc)[:160]}", "seconds": 0.0, "cpu_s": 0.0, "queries": 0,
                               "joins": len(TRUTH[name]["joins"]), "verdicts_ok": 0, "directions_ok": 0, "cone_ok": 0}
            cases[name] = row
            print(name, json.dumps(row), file=log, flush=True)
        grid_row: dict[str, Any] = {"skipped": "--no-grid"} if args.no_grid else grid(Path(tmp), args.grid_timeout, args.grid)
        grid_row["n"] = args.grid
        print("grid", json.dumps(grid_row), file=log, flush=True)
    done = [r for r in cases.values() if "default" in r]

    def total(method: str, key: str) -> float:
        return sum(r[method][key] for r in done)

    joins = total("default", "joins")
    metrics: dict[str, Any] = {"cases": cases, "grid": grid_row, "joins": joins,
               **{f"{m}_{k}": round(total(m, k), 3) for m in ("default", "paper", "fine")
                  for k in ("seconds", "cpu_s", "queries", "verdicts_ok", "directions_ok", "cone_ok")}}
    pct = {m: round(100.0 * total(m, "directions_ok") / joins, 1) if joins else None for m in ("default", "paper", "fine")}
    metrics["directions_correct_pct"] = pct
    anchors = {"paper_seconds": metrics["paper_seconds"], "paper_directions_correct_pct": pct["paper"],
               "fine_seconds": metrics["fine_seconds"], "fine_directions_correct_pct": pct["fine"],
               "grid_4x4_at_filing": {"seconds": GRID_ANCHOR_S, "peak_mb": GRID_ANCHOR_MB}}
    gs: float | None = grid_row.get("cpu_s")  # CPU: the 2 cores are shared, wall time varies
    gm: float | None = grid_row.get("peak_mb")
    goals = {
        "default_100pct_correct": bool(joins) and total("default", "directions_ok") == joins
        and total("default", "verdicts_ok") == joins and total("default", "cone_ok") == joins,
        "default_time_le_3x_paper": metrics["default_seconds"] <= 3.0 * metrics["paper_seconds"],
        "default_10x_faster_than_fine": metrics["default_seconds"] * 10.0 <= metrics["fine_seconds"],
        "default_cpu_le_3x_paper": metrics["default_cpu_s"] <= 3.0 * metrics["paper_cpu_s"],
        "default_cpu_10x_less_than_fine": metrics["default_cpu_s"] * 10.0 <= metrics["fine_cpu_s"],
        "grid_4x4_3x_faster": args.grid == 4 and gs is not None and gs * 3.0 <= GRID_ANCHOR_S,
        "grid_4x4_peak_le_500mb": args.grid == 4 and gm is not None and gm <= 500.0,
    }
    result = {"name": "feasibility", "metrics": metrics, "anchors": anchors, "goals": goals}
    print(json.dumps(result) if args.json else json.dumps(goals, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
