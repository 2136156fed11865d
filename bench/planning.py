"""Motion-planning benchmark on the paper cell: our configuration next to OMPL's default
RRTConnect with a naive per-link collision check, in the same run.

Queries: for each robot, from home to a TCP pose above every jig it can reach (input jigs,
the assembly jig), to the screw holes of the paper design on the assembly jig (ur_left, the
screwdriver), and back home (joint goal); then random valid start/goal joint pairs. Every
returned trajectory is re-checked densely (every 500 Hz sample) for collisions, with
python-fcl (`CollisionWorld.is_valid_fcl`), independently of the planner's coal check.

    python bench/planning.py [--pairs N] [--json]
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import replace
from functools import partial
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from abilities.motion_planner import (  # noqa: E402
    CellState,
    MotionPlanner,
    PlannerOptions,
    PlanningFailure,
    Trajectory,
)
from abilities.motion_planner.errors import Unreachable  # noqa: E402
from fcm.cell import Cell  # noqa: E402
from fcm.loaders import load_cell, load_design  # noqa: E402
from fcm.pose import Pose  # noqa: E402

CELL = ROOT / "examples" / "paper_profiles" / "cell.json"
DESIGN = ROOT / "examples" / "paper_profiles" / "design_v1.json"
DOWN = Pose.from_xyz_rpy(0, 0, 0, math.pi, 0, 0)
"""TCP +z pointing down."""


def cell_queries(cell: Cell) -> list[tuple[str, str, Pose]]:
    """(robot, label, TCP target) for the cell's real queries: 12 cm above every jig, and
    2 cm above every screw hole of the paper design on the assembly jig (screwdriver robot)."""
    out: list[tuple[str, str, Pose]] = []
    holes: list[Pose] = []
    asm = next((j for j in cell.jigs if j.role == "assembly"), None)
    if asm is not None and DESIGN.exists():
        design = load_design(DESIGN)
        first = design.parts[0]
        seat = Pose.translation(0, 0, 0.03)  # the assembly jig's part pose of the base profile (tooling.json)
        design_in_cell = asm.pose * seat * first.pose.inverse()
        holes = [Pose.translation(*(design_in_cell * f.pose).position) * Pose.translation(0, 0, 0.02) * DOWN
                 for f in design.fasteners]
    for r in cell.robots:
        for j in cell.jigs:
            out.append((r.id, f"above {j.id}", Pose.translation(*j.pose.position) * Pose.translation(0, 0, 0.12) * DOWN))
        if r.tool and cell.tool(r.tool).kind == "screwdriver":
            out += [(r.id, f"screw hole {i}", h) for i, h in enumerate(holes)]
    return out


def random_pairs(planner: MotionPlanner, state: CellState, n: int, seed: int) -> list[tuple[str, list[float], list[float]]]:
    """`n` (robot, start, goal) joint pairs, collision-free, with the TCP inside the cell's
    workspace and at least 5 cm above the table top. Joints are uniform in [-pi, pi] except the
    shoulder lift, in [-pi, 0] (upper arm above the horizontal): a table-mounted arm cannot
    move its upper arm from one side to the other through the table, so pairs across that
    divide have no path at all (the arms hanging below the table edge are left out too)."""
    rng = np.random.default_rng(seed)
    out: list[tuple[str, list[float], list[float]]] = []
    robots = list(planner.kin)
    cell = planner.cell
    top = cell.table.pose.position[2]
    lo, hi = np.asarray(cell.workspace.min), np.asarray(cell.workspace.max)
    while len(out) < n:
        rid = robots[len(out) % len(robots)]
        world = planner.world(state, rid)
        qs: list[list[float]] = []
        while len(qs) < 2:
            q = rng.uniform(-math.pi, math.pi, 6)
            q[1] = rng.uniform(-math.pi, 0.0)
            p = np.asarray(planner.fk(rid, q.tolist()).position)
            if p[2] > top + 0.05 and np.all(p >= lo) and np.all(p <= hi) and world.is_valid(q):
                qs.append(q.tolist())
        out.append((rid, qs[0], qs[1]))
    return out


def run(cell: Cell, options: PlannerOptions, pairs: list[tuple[str, list[float], list[float]]]) -> dict[str, object]:
    """Plan every query with `options`; timings [s] of whole `plan`/`plan_joints` calls
    (world built from the state, IK, planning, simplification, time parametrization)."""
    planner = MotionPlanner(cell, options)
    home = CellState.at_home(cell)
    times: list[float] = []
    failures: dict[str, int] = {}
    counts = {"ok": 0, "dense_bad": 0, "checks": 0, "unreachable": 0}

    def measure(fn: Callable[[], Trajectory], state: CellState, rid: str) -> Trajectory | None:
        gc.collect()
        t = time.perf_counter()
        try:
            traj = fn()
        except Unreachable:
            counts["unreachable"] += 1  # the target is out of this robot's reach: not a planning query
            return None
        except PlanningFailure as e:
            times.append(time.perf_counter() - t)
            failures[type(e).__name__] = failures.get(type(e).__name__, 0) + 1
            return None
        times.append(time.perf_counter() - t)
        counts["ok"] += 1
        counts["checks"] += planner.last_world.checks if planner.last_world else 0
        dense = planner.world(state, rid)
        # independent of the planner's coal check: python-fcl on the same shapes
        if any(not dense.is_valid_fcl(np.asarray(q)) for q in traj.positions):
            counts["dense_bad"] += 1
        return traj

    for rid, _label, goal in cell_queries(cell):
        traj = measure(partial(planner.plan, home, rid, goal), home, rid)
        if traj is not None:  # and back home from there
            state = home.with_joints(rid, traj.end)
            measure(partial(planner.plan_joints, state, rid, list(cell.robot(rid).home)), state, rid)
    cell_times = list(times)
    for rid, a, b in pairs:
        state = home.with_joints(rid, a)
        measure(partial(planner.plan_joints, state, rid, b), state, rid)
    all_t = sorted(times)
    return {
        "queries": len(all_t), "cell_queries": len(cell_times), "unreachable_targets": counts["unreachable"],
        "median_ms": 1e3 * statistics.median(all_t),
        "p95_ms": 1e3 * all_t[min(len(all_t) - 1, math.ceil(0.95 * len(all_t)) - 1)],
        "cell_median_ms": 1e3 * statistics.median(cell_times) if cell_times else None,
        "success_rate": counts["ok"] / len(all_t), "failures": failures,
        "dense_recheck_collisions": counts["dense_bad"], "checks_per_query": counts["checks"] / max(counts["ok"], 1),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=100, help="random start/goal pairs (default 100)")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    args = ap.parse_args(argv)
    cell = load_cell(CELL)
    ours = PlannerOptions(cache_size=0)
    baseline = replace(ours, try_direct=False, naive_collision=True, range=0.0, rope_delta=1.0)
    pairs = random_pairs(MotionPlanner(cell, ours), CellState.at_home(cell), args.pairs, args.seed)
    res_ours = run(cell, ours, pairs)
    res_base = run(cell, baseline, pairs)
    report = {
        "name": "planning",
        "metrics": {"ours": res_ours, "ompl_default_rrtconnect_naive_check": res_base,
                    "config": {"planner": ours.planner, "resolution_rad": ours.resolution, "range_rad": ours.range,
                               "try_direct": ours.try_direct, "simplify": ours.simplify, "rope_delta": ours.rope_delta,
                               "timeout_s": ours.timeout, "collision": "coal via pinocchio (airo-models meshes), broad phase, one C++ call per motion"}},
        "anchors": {"ompl_default_rrtconnect_naive_check_median_ms (measured)": res_base["median_ms"],
                    "moveit_ompl_ur5_ms (published)": "30-100", "curobo_median_ms (published, GPU)": 31,
                    "vamp_us (published, primitive geometry)": 35},
        "goals": {"median_ms": "< 10", "p95_ms": "< 100", "success_rate": ">= 0.99"},
    }
    for name, r in (("ours", res_ours), ("baseline", res_base)):
        print(f"{name:9s} median {r['median_ms']:.1f} ms  p95 {r['p95_ms']:.1f} ms  success {r['success_rate']:.3f}  "
              f"dense re-check collisions {r['dense_recheck_collisions']}  checks/query {r['checks_per_query']:.0f}  "
              f"(n={r['queries']}, cell queries {r['cell_queries']}, unreachable {r['unreachable_targets']})")
    if args.json:
        print(json.dumps(report))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
