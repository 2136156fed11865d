"""Analytic UR inverse kinematics: all (up to 8) closed-form solutions.

After K. Hawkins, "Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10 Arms"
(2013), for UR's standard DH convention. Every candidate is verified against the DH forward
kinematics; each solution is then mapped, joint by joint, to the representative (q + 2 pi k)
inside the joint limits nearest a reference joint vector.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from abilities.motion_planner.kinematics import DH, UR5E_DH

IK_TOLERANCE = 1e-6
"""A candidate whose FK misses the target by more than this [m, rad-ish matrix norm] is dropped."""


def _clip_unit(v: float, tol: float = 1e-9) -> float | None:
    if v > 1.0 + tol or v < -1.0 - tol:
        return None
    return max(-1.0, min(1.0, v))


Affine = tuple[float, ...]
"""A rigid transform as the 12 floats of its top 3 x 4 rows (row-major): IK runs on Python
floats, which for 4x4 products is several times faster than numpy's per-call overhead."""


def _dh(dh: DH, i: int, theta: float) -> Affine:
    """`dh_matrix` as an `Affine`."""
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(dh.alpha[i]), math.sin(dh.alpha[i])
    return (ct, -st * ca, st * sa, dh.a[i] * ct, st, ct * ca, -ct * sa, dh.a[i] * st, 0.0, sa, ca, dh.d[i])


def _mul(a: Affine, b: Affine) -> Affine:
    out = []
    for r in (0, 4, 8):
        a0, a1, a2, a3 = a[r], a[r + 1], a[r + 2], a[r + 3]
        out += [a0 * b[0] + a1 * b[4] + a2 * b[8], a0 * b[1] + a1 * b[5] + a2 * b[9],
                a0 * b[2] + a1 * b[6] + a2 * b[10], a0 * b[3] + a1 * b[7] + a2 * b[11] + a3]
    return tuple(out)


def _inv(a: Affine) -> Affine:
    """The inverse of a rigid `Affine`: R^T, -R^T p."""
    r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz = a
    return (r00, r10, r20, -(r00 * px + r10 * py + r20 * pz), r01, r11, r21, -(r01 * px + r11 * py + r21 * pz),
            r02, r12, r22, -(r02 * px + r12 * py + r22 * pz))


def _fk(q: Sequence[float], dh: DH) -> Affine:
    t = _dh(dh, 0, q[0])
    for i in range(1, 6):
        t = _mul(t, _dh(dh, i, q[i]))
    return t


def ur_ik(flange: np.ndarray, dh: DH = UR5E_DH, q6_ref: float = 0.0) -> list[np.ndarray]:
    """All joint vectors [rad], each joint in (-pi, pi], putting the flange at `flange` (4x4, in
    UR's Base frame). At a wrist singularity (sin q5 = 0) q6 is set to `q6_ref`."""
    d4, d6 = dh.d[3], dh.d[5]
    a2, a3 = dh.a[1], dh.a[2]
    f: Affine = tuple(float(v) for v in np.asarray(flange, dtype=float)[:3].ravel())
    p06 = (f[3], f[7], f[11])
    p05 = (p06[0] - d6 * f[2], p06[1] - d6 * f[6])
    r = math.hypot(p05[0], p05[1])
    if r < abs(d4) - 1e-12:
        return []
    psi = math.atan2(p05[1], p05[0])
    phi = math.acos(max(-1.0, min(1.0, d4 / r)))
    x60, y60 = (f[0], f[1]), (f[4], f[5])  # the inverse's first two columns (x, y parts): rows of R
    out: list[np.ndarray] = []
    for t1 in (psi + phi + math.pi / 2, psi - phi + math.pi / 2):
        c1, s1 = math.cos(t1), math.sin(t1)
        c5 = _clip_unit((p06[0] * s1 - p06[1] * c1 - d4) / d6)
        if c5 is None:
            continue
        inv0_f = _mul(_inv(_dh(dh, 0, t1)), f)
        for t5 in (math.acos(c5), -math.acos(c5)):
            s5 = math.sin(t5)
            if abs(s5) < 1e-10:
                t6 = q6_ref
            else:
                t6 = math.atan2((-x60[1] * s1 + y60[1] * c1) / s5, (x60[0] * s1 - y60[0] * c1) / s5)
            t14 = _mul(inv0_f, _inv(_mul(_dh(dh, 4, t5), _dh(dh, 5, t6))))
            p13x, p13y = t14[3] - d4 * t14[1], t14[7] - d4 * t14[5]
            n13 = math.hypot(p13x, p13y)
            c3 = _clip_unit((n13 * n13 - a2 * a2 - a3 * a3) / (2 * a2 * a3))
            if c3 is None or n13 < 1e-12:
                continue
            for t3 in (math.acos(c3), -math.acos(c3)):
                t2 = -math.atan2(p13y, -p13x) + math.asin(max(-1.0, min(1.0, a3 * math.sin(t3) / n13)))
                t34 = _mul(_inv(_mul(_dh(dh, 1, t2), _dh(dh, 2, t3))), t14)
                t4 = math.atan2(t34[4], t34[0])
                q = [(v + math.pi) % (2 * math.pi) - math.pi for v in (t1, t2, t3, t4, t5, t6)]
                q = [v + 2 * math.pi if v <= -math.pi else v for v in q]
                if max(abs(a - b) for a, b in zip(_fk(q, dh), f, strict=True)) > IK_TOLERANCE:
                    continue  # (the bottom row of both is 0 0 0 1)
                if not any(all(abs(a - b) <= 1e-9 + 1e-5 * abs(b) for a, b in zip(q, o, strict=True)) for o in out):
                    out.append(np.array(q))
    return out


def nearest_in_limits(q: np.ndarray, limits: np.ndarray, q_ref: np.ndarray) -> np.ndarray | None:
    """`q` with each joint shifted by a multiple of 2 pi to the value inside `limits` (6, 2)
    [rad] nearest `q_ref`; None when some joint has no representative inside its limits."""
    out = []
    two_pi = 2 * math.pi
    for qi, (lo, hi), ri in zip(q.tolist(), limits.tolist(), q_ref.tolist(), strict=True):
        k_lo, k_hi = math.ceil((lo - qi) / two_pi - 1e-12), math.floor((hi - qi) / two_pi + 1e-12)
        if k_lo > k_hi:
            return None
        k = min(max(round((ri - qi) / two_pi), k_lo), k_hi)
        out.append(qi + two_pi * k)
    return np.array(out)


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
