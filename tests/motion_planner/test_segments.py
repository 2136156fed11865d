"""Motion checking: the states of a segment, the batched check, and the OMPL motion validator
against OMPL's own discrete validator at the same resolution."""

from __future__ import annotations

import math

import numpy as np
from ompl import base as ob

from abilities.motion_planner import CellState, MotionPlanner
from abilities.motion_planner.joint_planner import (
    SegmentMotionValidator,
    segment_states,
    segment_valid,
)

RES = 0.02
"""[rad] the planner's default resolution."""


def test_segment_states_cover_the_segment_coarse_to_fine() -> None:
    a, b = np.array([0.1, -1.0, 0.5, 0.0, 0.3, -0.2]), np.array([1.3, -0.4, -0.7, 0.9, 0.3, 0.4])
    n = math.ceil(float(np.linalg.norm(b - a)) / RES)
    states = segment_states(a, b, RES)
    assert len(states) == n + 1
    assert np.allclose(states[0], b) and np.allclose(states[1], a)
    assert np.linalg.norm(states[2] - (a + b) / 2) <= RES  # the (rounded) midpoint third
    # every state on the line, all distinct, neighbours at most RES apart
    u = np.sort((states - a) @ (b - a) / float((b - a) @ (b - a)))
    assert np.allclose(a + np.outer(u, b - a), states[np.argsort((states - a) @ (b - a))])
    assert u[0] == 0.0 and math.isclose(u[-1], 1.0) and len(np.unique(np.round(u, 12))) == n + 1
    assert np.max(np.diff(u)) * np.linalg.norm(b - a) <= RES + 1e-12
    no_start = segment_states(a, b, RES, include_start=False)
    assert len(no_start) == n and not any(np.allclose(q, a) for q in no_start)


def test_batched_check_stops_at_the_first_invalid_state(planner: MotionPlanner, home: CellState) -> None:
    world = planner.world(home, "ur_right")
    rng = np.random.default_rng(11)
    qs = rng.uniform(-math.pi, math.pi, (400, 6))
    flags = np.array([world.is_valid(q) for q in qs])
    good, bad = qs[flags][:5], qs[~flags][:1]
    world.checks = 0
    assert world.states_valid(good) and world.checks == 5
    world.checks = 0
    assert not world.states_valid(np.vstack([good[:2], bad, good[2:]])) and world.checks == 3
    # the same answer as one state at a time, on random segments
    for _ in range(20):
        a, b = good[rng.integers(5)], qs[rng.integers(400)]
        assert segment_valid(world.is_valid, a, b, RES, world.states_valid) == segment_valid(world.is_valid, a, b, RES)


def test_motion_validator_agrees_with_ompl_discrete_validator(planner: MotionPlanner, home: CellState) -> None:
    """`SegmentMotionValidator` (one batched call per motion) and OMPL's DiscreteMotionValidator
    (one callback per state) at the same resolution give the same answer on random motions."""
    world = planner.world(home, "ur_right")
    limits = planner.kin["ur_right"].limits

    def space_info() -> tuple[ob.RealVectorStateSpace, ob.SpaceInformation]:
        space = ob.RealVectorStateSpace(6)
        bounds = ob.RealVectorBounds(6)
        for i, (lo, hi) in enumerate(limits):
            bounds.setLow(i, float(lo))
            bounds.setHigh(i, float(hi))
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        si.setStateValidityChecker(lambda s: world.is_valid(np.array([s[i] for i in range(6)])))
        si.setStateValidityCheckingResolution(RES / space.getMaximumExtent())
        si.setup()
        return space, si

    space, ompl_si = space_info()
    _, ours_si = space_info()
    ours = SegmentMotionValidator(ours_si, world.states_valid, RES)
    rng = np.random.default_rng(2)
    valid_states = [q for q in rng.uniform(-math.pi, math.pi, (600, 6)) if world.is_valid(q)][:120]
    answers = []
    for a, b in zip(valid_states[0::2], valid_states[1::2], strict=True):
        b = a + (b - a) * rng.uniform(0.02, 1.0)  # short and long motions
        s1, s2 = space.allocState(), space.allocState()
        for i in range(6):
            s1[i], s2[i] = float(a[i]), float(b[i])
        expected = ompl_si.checkMotion(s1, s2)
        assert ours.checkMotion(s1, s2) == expected
        answers.append(expected)
    assert 0 < sum(answers) < len(answers)  # both outcomes exercised
