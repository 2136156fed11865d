"""The cached ground truth (ground_truth.json) and the adapters that read a checker's
answer for one join the same way in the tests and in bench/feasibility.py.

Directions are compared in two parts. The axis candidates (joint axes and the coordinate
axes, the join's cached `candidates`) exactly, in order, as before the free cone: the free
ones among them must be the oracle's `free_directions`. The other directions a checker
reports (the free cone's, `planning.free_cone`) are compared within `CONE_ANGLE`: the
checker's proposals must be the cached `cone_candidates` and the free ones among them the
oracle's `cone_free`, each matched to one within that angle, in order.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from planning.feasibility import FeasibilityChecker

Vec = tuple[float, float, float]
TRUTH: dict[str, Any] = json.loads((Path(__file__).parent / "ground_truth.json").read_text(encoding="utf-8"))
CONE_ANGLE = 1e-4
"""Non-axis directions within this angle [rad] of each other are the same direction."""


_RESULTS: dict[tuple[int, frozenset[str], frozenset[str]], Any] = {}


def _check(checker: FeasibilityChecker, base: frozenset[str], moving: frozenset[str]) -> Any:
    """`checker.check(base, moving)`, once per checker and join (a screw test is not memoised
    by the checker, and both adapters below read the same result)."""
    key = (id(checker), base, moving)
    if key not in _RESULTS:
        if len(_RESULTS) > 10_000:
            _RESULTS.clear()
        _RESULTS[key] = (checker, checker.check(base, moving))  # the checker kept: its id stays its own
    return _RESULTS[key][1]


def vec(d: Any) -> Vec:
    """A direction rounded to 1e-6 (and -0.0 made 0.0), for comparison."""
    return (round(float(d[0]), 6) + 0.0, round(float(d[1]), 6) + 0.0, round(float(d[2]), 6) + 0.0)


def same_directions(got: list[Any], want: list[Any], angle: float = CONE_ANGLE) -> bool:
    """Whether two lists of unit directions are the same, in order, each within `angle`."""
    return len(got) == len(want) and all(
        sum(float(a) * float(b) for a, b in zip(g, w, strict=True)) >= math.cos(angle) for g, w in zip(got, want, strict=True))


def free_directions(checker: FeasibilityChecker, base: frozenset[str], moving: frozenset[str],
                    join: dict[str, Any] | None = None) -> tuple[bool, list[Vec]]:
    """(feasible, the free insertion directions among the axis candidates, in candidate
    order) of a join: `JoinResult.free_directions` (every candidate `checker.sweep` finds
    free where the result has none), keeping those among the cached join's `candidates`."""
    r = _check(checker, base, moving)
    got = getattr(r, "free_directions", None)
    if got is None:
        got = [d for d in checker.directions(base, moving) if not checker.sweep(base, moving, d)]
    axes = {vec(d) for d in join["candidates"]} if join is not None else None
    return bool(r.feasible), [vec(d) for d in got if axes is None or vec(d) in axes]


def cone_part(checker: FeasibilityChecker, join: dict[str, Any]) -> tuple[list[Vec], list[Vec]]:
    """The checker's free-cone candidates of a cached join (those not among its axis
    candidates; none when an axis candidate is free, as the cone is then not searched) and
    the free ones among them (`JoinResult.free_directions`)."""
    base, moving = frozenset(join["base"]), frozenset(join["moving"])
    axes = {vec(d) for d in join["candidates"]}
    result = _check(checker, base, moving).free_directions
    free = [d for d in result if vec(d) not in axes]
    if len(free) < len(result):  # an axis is free: the cone is not searched
        return [], free
    cands = [d for d in checker.cone_directions(base, moving, checker.directions(base, moving))
             if vec(d) not in axes]
    return cands, free


def cone_right(checker: FeasibilityChecker, join: dict[str, Any]) -> bool:
    """Whether the checker proposes the cached free-cone candidates and finds free exactly
    the oracle's free ones among them (both within `CONE_ANGLE`, in order)."""
    cands, free = cone_part(checker, join)
    return same_directions(cands, join.get("cone_candidates", [])) and same_directions(free, join.get("cone_free", []))
