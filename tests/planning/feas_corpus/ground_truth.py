"""Computes the oracle's ground truth of every case and writes ground_truth.json beside
this file (slow: minutes). Every AND edge of each case's AND/OR graph is decided.

    python tests/planning/feas_corpus/ground_truth.py [CASE ...]
    python tests/planning/feas_corpus/ground_truth.py --cone [CASE ...]

Non-axis directions: which ones are asked about is what the checker's free cone proposes
(`FeasibilityChecker.cone_directions`, cached here as `cone_candidates`, so a change in the
proposals shows in the tests); whether each is free is the oracle's verdict (`cone_free`).
`--cone` recomputes only that part of the cached cases (seconds; the full run takes minutes).

Per case: the oracle's step [m] and threshold [m^3], the joins (base, moving, candidate
insertion directions, the free ones by translation and by screw motion, feasible), the
number of sequences and of feasible sequences (planning.sequences.AndOrGraph over the
design's joints, or over contacts inferred by planning.liaison when it has none).
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parents[2]), str(HERE.parent)]

import networkx as nx  # noqa: E402

from fcm.loaders import load_design  # noqa: E402
from feas_corpus.make_corpus import CASES, build  # noqa: E402
from feas_corpus.oracle import Oracle  # noqa: E402
from planning.liaison import liaison_graph  # noqa: E402
from planning.sequences import AndOrGraph  # noqa: E402

OUT = HERE / "ground_truth.json"


def graph_of(design_file: Path) -> nx.Graph:
    """Liaison graph: the design's joints (read raw, so a `thread` field is fine), else
    contacts inferred by planning.liaison."""
    raw = json.loads(design_file.read_text(encoding="utf-8"))
    if not raw.get("joints"):
        return liaison_graph(load_design(design_file))
    g = nx.Graph(design=raw["name"])
    g.add_nodes_from(p["id"] for p in raw["parts"])
    for j in raw["joints"]:
        g.add_edge(*j["parts"], joints=[j["id"]])
    return g


def proposals(design_file: Path) -> Callable[[frozenset[str], frozenset[str]], list[Any]]:
    """The checker's free-cone candidates of a join (insertion directions), or none when the
    design does not load (the oracle reads it raw)."""
    from planning.feasibility import FeasibilityChecker

    try:
        checker = FeasibilityChecker(load_design(design_file), design_file)
    except Exception as exc:  # e.g. a field the fcm does not know yet
        print(f"{design_file}: no free-cone proposals ({exc})", file=sys.stderr)
        return lambda b, m: []
    return lambda b, m: checker.cone_directions(b, m, checker.directions(b, m, cone=False))


def case_truth(name: str, design_file: Path) -> dict[str, Any]:
    spec = CASES[name]
    t = time.perf_counter()
    oracle = Oracle(design_file, spec.step, spec.threshold)
    and_or = AndOrGraph(graph_of(design_file))
    cone = proposals(design_file)
    joins = {}
    for b, m in and_or.and_edges():
        base, moving = and_or.set_of(b), and_or.set_of(m)
        joins[b, m] = j = oracle.join(base, moving, extra=cone(base, moving))
        if j["free_directions"]:  # an axis frees it: the checker searches no cone
            j.pop("cone_candidates", None), j.pop("cone_free", None)
            j["feasible"] = True
    feasible = and_or.count_feasible(lambda b, m: joins[b, m]["feasible"])
    return {"step_m": spec.step, "thinnest": spec.thin, "threshold_m3": spec.threshold,
            "parts": list(and_or.parts), "count": and_or.count(), "feasible_count": feasible,
            "joins": list(joins.values()), "booleans": oracle.booleans,
            "noise_max_mm3": oracle.noise, "blocked_min_mm3": None if oracle.margin == math.inf else oracle.margin,
            "seconds": round(time.perf_counter() - t, 1)}


def cone_truth(name: str, design_file: Path, cached: dict[str, Any]) -> dict[str, Any]:
    """`cached` with its joins' free-cone part (re)computed: the axis candidates' verdicts
    are kept as they are; `feasible` and `feasible_count` follow the new verdicts."""
    spec = CASES[name]
    oracle = Oracle(design_file, spec.step, spec.threshold)
    cone = proposals(design_file)
    and_or = AndOrGraph(graph_of(design_file))
    verdict = {}
    for j in cached["joins"]:
        base, moving = frozenset(j["base"]), frozenset(j["moving"])
        j.pop("cone_candidates", None), j.pop("cone_free", None)
        extra = [] if j["free_directions"] else cone(base, moving)  # the cone only when no axis frees it
        if extra:
            live = oracle.join(base, moving, screw_motion=False, extra=extra)
            j["cone_candidates"], j["cone_free"] = live["cone_candidates"], live["cone_free"]
        j["feasible"] = bool(j["free_directions"]) or bool(j.get("cone_free"))
        verdict[and_or.mask_of(base), and_or.mask_of(moving)] = j["feasible"]
    cached["feasible_count"] = and_or.count_feasible(lambda b, m: verdict[b, m])
    return cached


def main(names: list[str]) -> None:
    data: dict[str, Any] = json.loads(OUT.read_text()) if OUT.is_file() else {}
    from fcm.paths import allow_outside_paths

    allow_outside_paths()  # the real cases name meshes in ../shared/testdata
    only_cone = names[:1] == ["--cone"]
    names = names[1:] if only_cone else names
    with tempfile.TemporaryDirectory() as tmp:
        for name in names or list(CASES):
            try:
                path = build(Path(tmp), [name])[name]
            except BaseException as exc:  # pytest.skip when ../shared/testdata is absent
                print(f"{name}: skipped ({exc})", file=sys.stderr)
                continue
            data[name] = cone_truth(name, path, data[name]) if only_cone and name in data else case_truth(name, path)
            d = data[name]
            print(f"{name}: {len(d['joins'])} joins, {sum(j['feasible'] for j in d['joins'])} feasible, "
                  f"{d['feasible_count']}/{d['count']} sequences, {d['booleans']} booleans, {d['seconds']} s", flush=True)
            OUT.write_text(json.dumps({k: data[k] for k in CASES if k in data}, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main(sys.argv[1:])
