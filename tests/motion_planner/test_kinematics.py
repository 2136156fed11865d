"""FK against UR's published kinematics, the URDF against the DH model, IK round trips."""

from __future__ import annotations

import math

import numpy as np
import pytest

from abilities.motion_planner import MotionPlanner
from abilities.motion_planner.ik import ik_solutions, nearest_in_limits, ur_ik
from abilities.motion_planner.kinematics import UR5E_DH, dh_fk, ur5e_model
from fcm.pose import Pose

# UR's published UR5e DH parameters [m]
D1, A2, A3, D4, D5, D6 = 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996


def ur_published_fk(q: list[float]) -> np.ndarray:
    """UR's closed-form forward kinematics (the DH product written out, as in UR's support
    article), independent of the package's code: flange position [m] and tool z axis."""
    c = [math.cos(v) for v in q]
    s = [math.sin(v) for v in q]
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    c234, s234 = math.cos(q[1] + q[2] + q[3]), math.sin(q[1] + q[2] + q[3])
    x = (A2 * c[0] * c[1] + A3 * c[0] * c23 + D4 * s[0] + D5 * c[0] * s234
         + D6 * (c[4] * s[0] - c234 * c[0] * s[4]))
    y = (A2 * c[1] * s[0] + A3 * s[0] * c23 - D4 * c[0] + D5 * s[0] * s234
         - D6 * (c[0] * c[4] + c234 * s[0] * s[4]))
    z = D1 + A2 * s[1] + A3 * s23 - D5 * c234 - D6 * s234 * s[4]
    zaxis = np.array([c[4] * s[0] - c234 * c[0] * s[4], -c[0] * c[4] - c234 * s[0] * s[4], -s234 * s[4]])
    return np.concatenate([[x, y, z], zaxis])


KNOWN = [
    # joint vector [rad], flange position in UR's Base frame [m] derived by hand from the DH table
    ([0.0] * 6, (A2 + A3, -(D4 + D6), D1 - D5)),
    ([0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0], (A3 - D5, -D4, D1 - A2 - D6)),
    ([0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0], (0.0, -(D4 + D6), D1 - A2 - A3 + D5)),
]


@pytest.mark.parametrize(("q", "expected"), KNOWN)
def test_fk_known_joint_vectors(q: list[float], expected: tuple[float, float, float]) -> None:
    flange = ur5e_model().flange_in_base(np.asarray(q))
    assert np.allclose(flange[:3, 3], expected, atol=1e-3)
    assert np.allclose(flange[:3, 3], ur_published_fk(q)[:3], atol=1e-3)


def test_fk_matches_published_formula_on_random_joints() -> None:
    rng = np.random.default_rng(1)
    arm = ur5e_model()
    for q in rng.uniform(-math.pi, math.pi, (50, 6)):
        f = arm.flange_in_base(q)
        ref = ur_published_fk(q.tolist())
        assert np.linalg.norm(f[:3, 3] - ref[:3]) < 1e-3
        assert np.allclose(f[:3, 2], ref[3:], atol=1e-6)


def test_urdf_and_dh_agree_with_base_rotated_pi() -> None:
    """The URDF (base_link) and the DH model (UR Base) differ by pi about z; with it, exactly."""
    rng = np.random.default_rng(2)
    arm = ur5e_model()
    for q in rng.uniform(-2 * math.pi, 2 * math.pi, (100, 6)):
        assert np.abs(arm.flange_in_base(q) - dh_fk(q)).max() < 1e-8


def test_tcp_pose_includes_base_and_tool(planner: MotionPlanner) -> None:
    cell = planner.cell
    q = cell.robot("ur_left").home
    expected = cell.robot("ur_left").base * Pose.from_matrix(dh_fk(q)) * cell.tool("screwdriver").tcp
    assert planner.fk("ur_left", q).is_close(expected, 1e-9, 1e-9)


def test_ik_round_trip_random_poses() -> None:
    rng = np.random.default_rng(3)
    limits = np.array([(-2 * math.pi, 2 * math.pi)] * 6)
    for q in rng.uniform(-math.pi, math.pi, (200, 6)):
        target = dh_fk(q)
        sols = ik_solutions(target, limits, np.zeros(6))
        assert 1 <= len(sols) <= 8
        for s in sols:
            assert np.abs(dh_fk(s) - target).max() < 1e-6
            assert np.all(s >= limits[:, 0]) and np.all(s <= limits[:, 1])
        # the joint vector we started from is among them (up to 2 pi per joint)
        assert any(np.allclose(np.angle(np.exp(1j * (s - q))), 0, atol=1e-6) for s in sols)
        d = [np.linalg.norm(s) for s in sols]
        assert d == sorted(d)


def test_ik_generic_pose_has_eight_solutions() -> None:
    q = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.4])
    assert len(ur_ik(dh_fk(q))) == 8


def test_ik_respects_tight_limits() -> None:
    q = np.array([0.3, -1.2, 1.4, -1.6, -1.2, 0.4])
    limits = np.array([(-math.pi, math.pi), (-math.pi, 0.0), (-math.pi, math.pi), (-math.pi, math.pi), (-math.pi, 0.0), (-math.pi, math.pi)])
    sols = ik_solutions(dh_fk(q), limits, q)
    assert sols and np.allclose(sols[0], q, atol=1e-6)  # closest first
    for s in sols:
        assert np.all(s >= limits[:, 0] - 1e-9) and np.all(s <= limits[:, 1] + 1e-9)
    assert len(sols) < len(ur_ik(dh_fk(q)))


def test_ik_out_of_reach_is_empty() -> None:
    target = np.eye(4)
    target[:3, 3] = (1.2, 0.0, 0.3)
    assert ur_ik(target) == []


def test_nearest_in_limits_picks_representative() -> None:
    lim = np.array([(-2 * math.pi, 2 * math.pi)] * 6)
    q = np.array([3.0, 0, 0, 0, 0, 0])
    out = nearest_in_limits(q, lim, np.array([-3.0, 0, 0, 0, 0, 0]))
    assert out is not None and math.isclose(out[0], 3.0 - 2 * math.pi)
    assert nearest_in_limits(q, np.array([(-1.0, 1.0)] * 6), np.zeros(6)) is None


def test_planner_ik_closest_to_state_first(planner: MotionPlanner, home) -> None:
    q = [0.2, -1.4, 1.3, -1.5, -1.57, 0.1]
    sols = planner.ik("ur_right", planner.fk("ur_right", q), home.with_joints("ur_right", q))
    assert sols and np.allclose(sols[0], q, atol=1e-6)
    assert UR5E_DH.d[0] == D1
