"""The feasibility corpus (tests/planning/feas_corpus) against the oracle's cached ground truth:
per case zero false-feasible and zero false-infeasible joins, the exact set of free insertion
directions of every join, and the sequence counts. One test recomputes cached entries live
with the oracle, so the cache is what the oracle says.

The default (exact) test must be right on every case; what the paper's stepwise test gets
wrong on the same corpus is measured by bench/feasibility.py.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from feas_corpus.make_corpus import CASES, build
from feas_corpus.oracle import Oracle
from feas_corpus.truth import TRUTH, cone_part, cone_right, free_directions, vec

from fcm.loaders import load_design
from planning.analysis import SequenceOptions, analyse_sequences
from planning.feasibility import FeasibilityChecker, FeasibilityOptions


def _params() -> list[Any]:
    return [n for n in CASES if n in TRUTH]


@pytest.fixture(autouse=True)
def _third_party_meshes(outside_paths: None) -> None:
    """The real cases name meshes in ../shared/testdata, outside their design's folder."""


@pytest.fixture(scope="session")
def corpus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Each case built once, lazily (the real cases skip when ../shared/testdata is absent)."""
    root = tmp_path_factory.mktemp("feas_corpus")
    built: dict[str, Path] = {}

    class Lazy(dict[str, Path]):
        def __missing__(self, name: str) -> Path:
            built[name] = build(root, [name])[name]
            return built[name]

    return Lazy()


@pytest.fixture(scope="session")
def checkers(corpus: dict[str, Path]) -> dict[str, FeasibilityChecker]:
    class Lazy(dict[str, FeasibilityChecker]):
        def __missing__(self, name: str) -> FeasibilityChecker:
            path = corpus[name]
            self[name] = FeasibilityChecker(load_design(path), path, FeasibilityOptions())
            return self[name]

    return Lazy()


def _mismatches(checker: FeasibilityChecker, name: str, directions: bool) -> list[str]:
    bad = []
    for j in TRUTH[name]["joins"]:
        base, moving = frozenset(j["base"]), frozenset(j["moving"])
        feasible, free = free_directions(checker, base, moving, j)
        what = f"{'+'.join(j['base'])} <- {'+'.join(j['moving'])}"
        if feasible != j["feasible"]:
            bad.append(f"{what}: {'false feasible' if feasible else 'false infeasible'}")
        elif directions and free != [vec(d) for d in j["free_directions"]]:
            bad.append(f"{what}: free {free}, expected {[vec(d) for d in j['free_directions']]}")
        elif directions and not cone_right(checker, j):
            cands, cone_free = cone_part(checker, j)
            bad.append(f"{what}: free-cone candidates {[vec(d) for d in cands]} (free {[vec(d) for d in cone_free]}), "
                       f"expected {[vec(d) for d in j.get('cone_candidates', [])]} (free {[vec(d) for d in j.get('cone_free', [])]})")
    return bad


@pytest.mark.parametrize("name", _params())
def test_join_verdicts(checkers: dict[str, FeasibilityChecker], name: str) -> None:
    bad = _mismatches(checkers[name], name, directions=False)
    assert not bad, f"{name}: {len(bad)} of {len(TRUTH[name]['joins'])} joins wrong:\n" + "\n".join(bad[:20])


@pytest.mark.parametrize("name", _params())
def test_free_directions(checkers: dict[str, FeasibilityChecker], name: str) -> None:
    bad = _mismatches(checkers[name], name, directions=True)
    assert not bad, f"{name}: {len(bad)} of {len(TRUTH[name]['joins'])} joins wrong:\n" + "\n".join(bad[:20])


@pytest.mark.parametrize("name", _params())
def test_sequence_counts(corpus: dict[str, Path], name: str) -> None:
    a = analyse_sequences(load_design(corpus[name]), SequenceOptions(check=FeasibilityOptions()), limit=0)
    assert (a.count, a.feasible_count) == (TRUTH[name]["count"], TRUTH[name]["feasible_count"])


LIVE = ["tslot", "peg_hole", "closed_box", "thin_walls", "interlock", "l_bracket", "nut_bolt", "dovetail_30",
        "slanted_bore", "wedge_pocket"]


@pytest.mark.parametrize("name", LIVE)
def test_cache_is_the_oracle(corpus: dict[str, Path], name: str) -> None:
    """Recompute the cached joins with the oracle (straight translations; the nut's screw
    sweep takes minutes, so live only: a left-hand screw motion is blocked)."""
    spec, truth = CASES[name], TRUTH[name]
    assert (truth["step_m"], truth["threshold_m3"]) == (spec.step, spec.threshold)
    oracle = Oracle(corpus[name], spec.step, spec.threshold)
    for j in truth["joins"]:
        live = oracle.join(frozenset(j["base"]), frozenset(j["moving"]), screw_motion=False,
                           extra=[tuple(d) for d in j.get("cone_candidates", [])])
        assert (live["candidates"], live["free"]) == (j["candidates"], j["free"]), (name, j["base"], j["moving"])
        assert live.get("cone_free", []) == j.get("cone_free", []), (name, j["base"], j["moving"])
    if name == "nut_bolt":  # the cached screw verdicts: right hand free; the left hand jams at once
        assert [j["screw"] for j in truth["joins"]] == [[[0.0, 0.0, -1.0]], [[0.0, 0.0, 1.0]]]
        for sign in (1.0, -1.0):
            assert not oracle.pair_screw_free("bolt", "nut", (0.0, 0.0, 1.0), (0.0, 0.0, 0.0), -2.0, sign)


def test_corpus_ground_truth_summary() -> None:
    """The corpus is what the issue asks: at least 12 cases, each with an assembled pose
    whose parts do not overlap (beyond their own assembled overlap) and both feasible and
    infeasible joins across the corpus."""
    assert len(TRUTH) >= 12
    joins = [j for t in TRUTH.values() for j in t["joins"]]
    assert any(j["feasible"] for j in joins) and any(not j["feasible"] for j in joins)
    assert TRUTH["closed_box"]["feasible_count"] == 0
    assert TRUTH["nut_bolt"]["feasible_count"] == TRUTH["nut_bolt"]["count"] == 2
    assert all(j["screw"] and not j["free"] for j in TRUTH["nut_bolt"]["joins"])


SYNTHETIC = ["nut_bolt", "tslot", "spigot_stack", "l_bracket", "peg_hole", "closed_box", "ring_shaft", "thin_walls",
             "sliding_trays", "tray_stack", "gears", "interlock", "dovetail_30", "slanted_bore", "wedge_pocket"]


@pytest.mark.parametrize("name", SYNTHETIC)
def test_synthetic_parts_do_not_overlap_as_assembled(corpus: dict[str, Path], name: str) -> None:
    """The generated assemblies are physical: no two parts share volume in the assembled
    pose (they touch or keep their clearance)."""
    oracle = Oracle(corpus[name], CASES[name].step)
    ids = sorted(oracle.bodies)
    overlaps = {(a, b): oracle.assembled_overlap(a, b) for i, a in enumerate(ids) for b in ids[i + 1:]}
    assert max(overlaps.values()) < 1e-6, overlaps
