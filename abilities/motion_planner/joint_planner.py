"""Joint-space planning with OMPL and the FCL validity checker.

The state space is the robot's 6 joints within its limits; motions are validated by OMPL's
discrete motion validator every `resolution` [rad] of joint-space (Euclidean) distance.
Before sampling, the straight segment start-goal is checked at the same resolution
(`try_direct`); a found path is simplified (OMPL PathSimplifier, shortcutting and vertex
reduction), one pass each.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

ou.setLogLevel(ou.LOG_WARN)

PLANNERS: dict[str, Callable[[ob.SpaceInformation], ob.Planner]] = {
    "RRTConnect": og.RRTConnect, "RRT": og.RRT, "PRM": og.PRM, "KPIECE1": og.KPIECE1,
    "BKPIECE1": og.BKPIECE1, "LBKPIECE1": og.LBKPIECE1, "RRTstar": og.RRTstar, "BITstar": og.BITstar,
}
"""OMPL geometric planners selectable by `PlannerOptions.planner`."""

_SEEDED = [False]


def seed_ompl(seed: int) -> None:
    """Seed OMPL's random generator once per process (OMPL ignores seeds set after its first
    random number), so that runs are reproducible."""
    if not _SEEDED[0]:
        ou.RNG.setSeed(seed)
        _SEEDED[0] = True


@dataclass(frozen=True)
class JointPlanResult:
    path: np.ndarray | None
    """(K, 6) joint vectors [rad], start first and a goal last, or None."""
    time_spent: float
    """[s]"""
    direct: bool
    """True when the straight segment was valid (no sampling needed)."""


def segment_valid(valid: Callable[[np.ndarray], bool], a: np.ndarray, b: np.ndarray, resolution: float) -> bool:
    """True when every state on the straight segment a-b, every `resolution` [rad], is valid
    (the end states included)."""
    n = max(1, math.ceil(float(np.linalg.norm(b - a)) / resolution))
    # coarse-to-fine order finds a collision early
    order = _bisection_order(n)
    return all(valid(a + (b - a) * (k / n)) for k in order)


def _bisection_order(n: int) -> list[int]:
    out, seen = [n, 0], {0, n}
    step = n
    while step > 1:
        half = step // 2 if step % 2 == 0 else (step + 1) // 2
        for k in range(half, n, step):
            if k not in seen:
                seen.add(k)
                out.append(k)
        step = half
    out.extend(k for k in range(n + 1) if k not in seen)
    return out


def plan_joint_path(valid: Callable[[np.ndarray], bool], start: np.ndarray, goals: list[np.ndarray],
                    limits: np.ndarray, planner: str, timeout: float, resolution: float,
                    try_direct: bool = True, simplify: bool = True,
                    planner_range: float = 0.0, via: list[np.ndarray] | None = None) -> JointPlanResult:
    """A valid joint path from `start` to one of `goals` (closest first), or `path=None`.
    `planner_range` [rad]: the planner's maximum extension (0: OMPL's default, 20% of the
    space's extent). With `try_direct`, the straight segment to each goal is tried first, then
    the two segments through each of `via` (e.g. the robot's home), before OMPL samples."""
    t0 = time.perf_counter()
    if try_direct:
        for g in goals:
            if segment_valid(valid, start, g, resolution):
                return JointPlanResult(np.vstack([start, g]), time.perf_counter() - t0, True)
        for v in via or []:
            if valid(v) and segment_valid(valid, start, v, resolution):
                for g in goals:
                    if segment_valid(valid, v, g, resolution):
                        return JointPlanResult(np.vstack([start, v, g]), time.perf_counter() - t0, True)
    space = ob.RealVectorStateSpace(6)
    bounds = ob.RealVectorBounds(6)
    for i, (lo, hi) in enumerate(limits):
        bounds.setLow(i, float(lo))
        bounds.setHigh(i, float(hi))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)

    def checker(s: ob.State) -> bool:
        return valid(np.array([s[0], s[1], s[2], s[3], s[4], s[5]]))

    ss.setStateValidityChecker(checker)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(min(1.0, resolution / space.getMaximumExtent()))
    st = space.allocState()
    for i in range(6):
        st[i] = float(start[i])
    ss.setStartState(st)
    gs = ob.GoalStates(si)
    for g in goals:
        s = space.allocState()
        for i in range(6):
            s[i] = float(g[i])
        gs.addState(s)
    ss.setGoal(gs)
    if planner not in PLANNERS:
        raise ValueError(f"planner '{planner}' is not available; available: {', '.join(PLANNERS)}")
    p = PLANNERS[planner](si)
    if planner_range > 0 and hasattr(p, "setRange"):
        p.setRange(planner_range)
    ss.setPlanner(p)
    solved = ss.solve(max(1e-3, timeout - (time.perf_counter() - t0)))
    if not solved or not ss.haveExactSolutionPath():
        return JointPlanResult(None, time.perf_counter() - t0, False)
    sol = ss.getSolutionPath()
    if simplify:
        ps = og.PathSimplifier(si)
        ps.reduceVertices(sol)
        ps.ropeShortcutPath(sol)
        ps.reduceVertices(sol)
    path = np.array([[sol.getState(k)[i] for i in range(6)] for k in range(sol.getStateCount())])
    return JointPlanResult(path, time.perf_counter() - t0, False)
