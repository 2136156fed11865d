"""Analytic UR inverse kinematics: all (up to 8) closed-form solutions.

After K. Hawkins, "Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10 Arms"
(2013), for UR's standard DH convention. Every candidate is verified against the DH forward
kinematics; each solution is then mapped, joint by joint, to the representative (q + 2 pi k)
inside the joint limits nearest a reference joint vector.
"""

from __future__ import annotations

import math

import numpy as np

from abilities.motion_planner.kinematics import DH, UR5E_DH, dh_fk, dh_matrix

IK_TOLERANCE = 1e-6
"""A candidate whose FK misses the target by more than this [m, rad-ish matrix norm] is dropped."""


def _clip_unit(v: float, tol: float = 1e-9) -> float | None:
    if v > 1.0 + tol or v < -1.0 - tol:
        return None
    return max(-1.0, min(1.0, v))


def ur_ik(flange: np.ndarray, dh: DH = UR5E_DH, q6_ref: float = 0.0) -> list[np.ndarray]:
    """All joint vectors [rad], each joint in (-pi, pi], putting the flange at `flange` (4x4, in
    UR's Base frame). At a wrist singularity (sin q5 = 0) q6 is set to `q6_ref`."""
    d4, d6 = dh.d[3], dh.d[5]
    a2, a3 = dh.a[1], dh.a[2]
    p06 = flange[:3, 3]
    p05 = p06 - d6 * flange[:3, 2]
    r = math.hypot(p05[0], p05[1])
    if r < abs(d4) - 1e-12:
        return []
    psi = math.atan2(p05[1], p05[0])
    phi = math.acos(max(-1.0, min(1.0, d4 / r)))
    inv = np.linalg.inv(flange)
    x60, y60 = inv[:3, 0], inv[:3, 1]
    out: list[np.ndarray] = []
    for t1 in (psi + phi + math.pi / 2, psi - phi + math.pi / 2):
        c1, s1 = math.cos(t1), math.sin(t1)
        c5 = _clip_unit((p06[0] * s1 - p06[1] * c1 - d4) / d6)
        if c5 is None:
            continue
        for t5 in (math.acos(c5), -math.acos(c5)):
            s5 = math.sin(t5)
            if abs(s5) < 1e-10:
                t6 = q6_ref
            else:
                t6 = math.atan2((-x60[1] * s1 + y60[1] * c1) / s5, (x60[0] * s1 - y60[0] * c1) / s5)
            t14 = np.linalg.inv(dh_matrix(dh, 0, t1)) @ flange @ np.linalg.inv(dh_matrix(dh, 4, t5) @ dh_matrix(dh, 5, t6))
            p13 = t14 @ np.array([0.0, -d4, 0.0, 1.0])
            n13 = math.hypot(p13[0], p13[1])
            c3 = _clip_unit((n13 * n13 - a2 * a2 - a3 * a3) / (2 * a2 * a3))
            if c3 is None or n13 < 1e-12:
                continue
            for t3 in (math.acos(c3), -math.acos(c3)):
                t2 = -math.atan2(p13[1], -p13[0]) + math.asin(max(-1.0, min(1.0, a3 * math.sin(t3) / n13)))
                t34 = np.linalg.inv(dh_matrix(dh, 1, t2) @ dh_matrix(dh, 2, t3)) @ t14
                t4 = math.atan2(t34[1, 0], t34[0, 0])
                q = np.array([t1, t2, t3, t4, t5, t6])
                q = (q + math.pi) % (2 * math.pi) - math.pi
                q[q <= -math.pi] += 2 * math.pi
                if np.abs(dh_fk(q, dh) - flange).max() <= IK_TOLERANCE and not any(np.allclose(q, o, atol=1e-9) for o in out):
                    out.append(q)
    return out


def nearest_in_limits(q: np.ndarray, limits: np.ndarray, q_ref: np.ndarray) -> np.ndarray | None:
    """`q` with each joint shifted by a multiple of 2 pi to the value inside `limits` (6, 2)
    [rad] nearest `q_ref`; None when some joint has no representative inside its limits."""
    out = np.empty(6)
    for i in range(6):
        lo, hi = limits[i]
        k_lo, k_hi = math.ceil((lo - q[i]) / (2 * math.pi) - 1e-12), math.floor((hi - q[i]) / (2 * math.pi) + 1e-12)
        if k_lo > k_hi:
            return None
        k = round((q_ref[i] - q[i]) / (2 * math.pi))
        k = min(max(k, k_lo), k_hi)
        out[i] = q[i] + 2 * math.pi * k
    return out


def ik_solutions(flange: np.ndarray, limits: np.ndarray, q_ref: np.ndarray, dh: DH = UR5E_DH,
                 raw: list[np.ndarray] | None = None) -> list[np.ndarray]:
    """Analytic solutions inside `limits`, each at its representative nearest `q_ref`, sorted by
    joint-space distance to `q_ref` (closest first); `raw`: `ur_ik`'s answer if already known."""
    sols = []
    for q in raw if raw is not None else ur_ik(flange, dh, q6_ref=float(q_ref[5])):
        s = nearest_in_limits(q, limits, q_ref)
        if s is not None:
            sols.append(s)
    sols.sort(key=lambda s: float(np.linalg.norm(s - q_ref)))
    return sols
