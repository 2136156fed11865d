"""fcm.Pose: composition and inversion against 4x4 matrices, Euler angles, quaternion norms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError
from scipy.spatial.transform import Rotation

from fcm import Pose
from fcm.pose import QUATERNION_TOLERANCE


def random_poses(n: int, seed: int = 7) -> list[Pose]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        out.append(Pose(position=tuple(rng.uniform(-2, 2, 3)), quaternion=tuple(q)))
    return out


def test_matrix_matches_scipy_rotation() -> None:
    for p in random_poses(20):
        w, x, y, z = p.quaternion
        expected = Rotation.from_quat([x, y, z, w]).as_matrix()
        np.testing.assert_allclose(p.matrix()[:3, :3], expected, atol=1e-12)
        np.testing.assert_allclose(p.matrix()[:3, 3], p.position)
        np.testing.assert_allclose(p.matrix()[3], [0, 0, 0, 1])


def test_compose_equals_matrix_product() -> None:
    poses = random_poses(30)
    for a, b in zip(poses[::2], poses[1::2], strict=True):
        np.testing.assert_allclose((a * b).matrix(), a.matrix() @ b.matrix(), atol=1e-12)


def test_composition_is_associative() -> None:
    a, b, c = random_poses(3, seed=3)
    assert ((a * b) * c).is_close(a * (b * c), tol_m=1e-12, tol_rad=1e-7)


def test_inverse() -> None:
    for p in random_poses(20):
        np.testing.assert_allclose(p.inverse().matrix(), np.linalg.inv(p.matrix()), atol=1e-12)
        assert (p * p.inverse()).is_close(Pose.identity(), tol_m=1e-12, tol_rad=1e-7)
        assert (p.inverse() * p).is_close(Pose.identity(), tol_m=1e-12, tol_rad=1e-7)


def test_apply_maps_points_like_the_matrix() -> None:
    p = random_poses(1, seed=11)[0]
    pts = np.random.default_rng(0).uniform(-1, 1, (10, 3))
    homog = np.c_[pts, np.ones(len(pts))] @ p.matrix().T
    np.testing.assert_allclose(p.apply(pts), homog[:, :3], atol=1e-12)
    # composing then applying equals applying twice
    q = random_poses(1, seed=12)[0]
    np.testing.assert_allclose((p * q).apply(pts), p.apply(q.apply(pts)), atol=1e-12)


def test_from_matrix_round_trip() -> None:
    for p in random_poses(20):
        back = Pose.from_matrix(p.matrix())
        assert back.is_close(p, tol_m=1e-12, tol_rad=1e-7)
        assert back.quaternion[0] >= 0  # the representative with w >= 0


def test_from_matrix_of_half_turns() -> None:
    # trace <= 0 branches of the matrix -> quaternion conversion
    for axis in np.eye(3):
        r = Rotation.from_rotvec(math.pi * axis).as_matrix()
        m = np.eye(4)
        m[:3, :3] = r
        np.testing.assert_allclose(Pose.from_matrix(m).rotation(), r, atol=1e-12)


def test_from_xyz_rpy_is_extrinsic_xyz() -> None:
    rng = np.random.default_rng(5)
    for _ in range(20):
        rx, ry, rz = rng.uniform(-math.pi, math.pi), rng.uniform(-1.5, 1.5), rng.uniform(-math.pi, math.pi)
        p = Pose.from_xyz_rpy(0.1, -0.2, 0.3, rx, ry, rz)
        # scipy's lower-case 'xyz' is extrinsic: R = Rz @ Ry @ Rx
        np.testing.assert_allclose(p.rotation(), Rotation.from_euler("xyz", [rx, ry, rz]).as_matrix(), atol=1e-12)
        assert p.position == (0.1, -0.2, 0.3)


def test_rpy_round_trip() -> None:
    rng = np.random.default_rng(9)
    for _ in range(50):
        angles = (rng.uniform(-math.pi + 1e-3, math.pi - 1e-3), rng.uniform(-1.5, 1.5),
                  rng.uniform(-math.pi + 1e-3, math.pi - 1e-3))
        np.testing.assert_allclose(Pose.from_xyz_rpy(0, 0, 0, *angles).rpy(), angles, atol=1e-9)


def test_rpy_at_gimbal_lock_keeps_the_rotation() -> None:
    p = Pose.from_xyz_rpy(0, 0, 0, 0.3, math.pi / 2, -0.4)
    back = Pose.from_xyz_rpy(0, 0, 0, *p.rpy())
    np.testing.assert_allclose(back.rotation(), p.rotation(), atol=1e-9)


def test_quaternion_within_tolerance_is_normalised() -> None:
    off = 0.9 * QUATERNION_TOLERANCE
    for q in [(1 + off, 0, 0, 0), (0.5, 0.5, 0.5, 0.5 * (1 + off)), (0, 0, 0, 1 - off)]:
        p = Pose(quaternion=q)
        assert abs(math.sqrt(sum(c * c for c in p.quaternion)) - 1) < 1e-15
        np.testing.assert_allclose(p.quaternion, np.asarray(q) / np.linalg.norm(q), atol=1e-15)


@pytest.mark.parametrize("q", [(1.01, 0, 0, 0), (0.7, 0, 0, 0.7), (0, 0, 0, 0), (1 + 3 * QUATERNION_TOLERANCE, 0, 0, 0)])
def test_quaternion_beyond_tolerance_is_rejected(q: tuple[float, ...]) -> None:
    with pytest.raises(ValidationError, match="unit norm"):
        Pose(quaternion=q)


def test_position_must_be_finite() -> None:
    with pytest.raises(ValidationError, match="finite"):
        Pose(position=(0.0, math.nan, 0.0))


def test_distance_and_is_close() -> None:
    a = Pose.translation(1.0, 0.0, 0.0)
    b = Pose.from_xyz_rpy(1.0, 0.3, 0.4, 0.0, 0.0, 0.25)
    d, ang = a.distance(b)
    assert d == pytest.approx(0.5)
    assert ang == pytest.approx(0.25)
    assert not a.is_close(b)
    # q and -q are the same rotation
    c = Pose(position=b.position, quaternion=tuple(-x for x in b.quaternion))
    assert b.is_close(c, tol_rad=1e-7)


def test_pose_is_immutable_and_strict() -> None:
    p = Pose()
    with pytest.raises(ValidationError):
        p.position = (1.0, 0.0, 0.0)  # type: ignore[misc]
    with pytest.raises(ValidationError, match="Extra inputs"):
        Pose.model_validate({"position": [0, 0, 0], "quaternion": [1, 0, 0, 0], "frame": "world"})
