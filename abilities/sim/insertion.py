"""Physics at insertions: the final approach of a held part simulated with MuJoCo contacts and
a compliant tool.

The last linear move of a place, press or transfer brings the held part along its insertion
direction into its assembled pose. `simulate` runs that move in a small MuJoCo model of its
own (`mj_step`, contacts on, no gravity: the gripper carries the part's weight):

* the held part is one free body driven toward the commanded pose (the robot's trajectory
  carried to the part) by a compliant coupling, a spring-damper written as a force and torque
  on the body (`xfrc_applied`): stiff along the insertion direction (`stiffness` [N/m]),
  compliant across it (`lateral` [N/m]) and in rotation (`torsion` [N m/rad]), critically
  damped, on an effective moving mass (`mass` [kg]: the part, the fingers and the wrist);
* every other part near the path is static, and so are the jigs (the planner's stand-in
  boxes) and the table;
* contacts are MuJoCo's own (soft, `solref`, Coulomb `friction`). MuJoCo collides convex
  shapes only, and a part's convex hull fills its holes, so a part is a **shell of prisms**:
  each triangle of its mesh near the path, extruded `shell` [m] into the material, is one
  convex mesh geom. Its outer face is the part's surface (shrunk, as the held-part check
  does, by the design's penetration tolerance, and for a press fit by the interference the
  design has), so a clearance of a tenth of a millimetre is a clearance. A held part that is
  convex (its volume is its hull's) is its hull.

The move runs at the trajectory's own timing, from the first sample where the held part comes
within `margin` [m] of anything, then `hold` [s] at the end. Outcome (`Insertion`): the part's
pose at the end against the assembled pose (within the joint's tolerance and `angle` [rad]),
the largest contact force on it [N] and the parts it touched. The robot stops (a protective
stop) when the contact force exceeds `max_force` [N]; a part that ends short of its pose is
jammed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import mujoco
import numpy as np
import trimesh

from abilities.sim.part_check import rotation_angle, world_box
from abilities.sim.shells import is_convex, near, prisms
from planning.raycast import triangle_boxes
from planning.tool_matching import PRESS_FORCE_LIMIT


@dataclass(frozen=True)
class InsertionOptions:
    """The compliant tool and the contact model (see the module docstring); units [m, s, kg,
    N, rad]. `max_force` defaults to the UR5e's force range (`PRESS_FORCE_LIMIT`); the contact
    force is averaged over `window` [s] (as a force sensor's filter: an impact's spike is not
    a press)."""

    timestep: float = 2e-3
    shell: float = 1.5e-3
    margin: float = 1e-3
    mass: float = 2.0
    stiffness: float = 2.0e4
    lateral: float = 2.0e3
    torsion: float = 20.0
    friction: float = 0.3
    solref: tuple[float, float] = (0.004, 1.0)
    hold: float = 0.05
    window: float = 0.02
    max_force: float = PRESS_FORCE_LIMIT
    angle: float = 0.0175


@dataclass(frozen=True)
class Solid:
    """A part for the insertion model: `mesh` in its local frame [m] (already shrunk by the
    clearance the check allows) and its `pose` (4x4, cell frame; for the held part, unused)."""

    mesh: trimesh.Trimesh
    pose: np.ndarray


@dataclass(frozen=True)
class Insertion:
    """The simulated final approach of `part`: `reached` its target; `depth` [m] it went along
    the insertion direction from the trajectory's start, of `needed` [m]; `error` [m] and
    `turn` [rad] from the target at the end; `force` [N] the largest contact force on it;
    `contacts` the ids it touched (parts, `jig <id>`, `table`); `stop` [s into the trajectory]
    the last instant it followed the robot; `limited`: the force limit stopped the robot."""

    part: str
    reached: bool
    depth: float
    needed: float
    error: float
    turn: float
    force: float
    contacts: tuple[str, ...]
    stop: float
    limited: bool


def _add_mesh(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, verts: np.ndarray, group: int,
              o: InsertionOptions) -> None:
    mesh = spec.add_mesh()
    mesh.name = "m/" + name
    mesh.uservert = np.asarray(verts, dtype=np.float32).ravel().tolist()
    body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname="m/" + name, contype=group,
                  conaffinity=3 - group, friction=[o.friction, 0.005, 0.0001], solref=list(o.solref), density=0)


def _start_index(moving: Solid, poses: np.ndarray, statics: Mapping[str, tuple[np.ndarray, np.ndarray]],
                 grow: float) -> int:
    """The first sample at which the held part's box comes within `grow` [m] of a static box."""
    corners = trimesh.bounds.corners(moving.mesh.bounds)
    for i, m in enumerate(poses):
        lo, hi = world_box(corners, m)
        if any(np.all(lo <= b[1] + grow) and np.all(hi >= b[0] - grow) for b in statics.values()):
            return max(0, i - 1)
    return len(poses) - 1


def simulate(part: str, moving: Solid, poses: np.ndarray, times: np.ndarray, target: np.ndarray, axis: np.ndarray,
             statics: Mapping[str, Solid], boxes: Mapping[str, np.ndarray], tolerance: float,
             options: InsertionOptions) -> Insertion:
    """Simulate `part` (`moving`) commanded through `poses` (N x 4 x 4, cell frame, a straight
    move at a fixed orientation) at `times` [s] toward `target` (4x4) along unit `axis`,
    against the static parts `statics` and the boxes `boxes` (id -> corners, `box_solid`);
    `tolerance` [m]: how close to `target` the part must end."""
    o = options
    lo_path, hi_path = world_box(trimesh.bounds.corners(moving.mesh.bounds), poses[0])
    lo_end, hi_end = world_box(trimesh.bounds.corners(moving.mesh.bounds), poses[-1])
    swept = (np.minimum(lo_path, lo_end), np.maximum(hi_path, hi_end))
    spec = mujoco.MjSpec()
    spec.option.timestep = o.timestep
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_GRAVITY
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    wb = spec.worldbody
    names: list[str] = []
    regions: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for pid, s in statics.items():
        v = np.asarray(s.mesh.vertices) @ s.pose[:3, :3].T + s.pose[:3, 3]
        lo, hi = triangle_boxes(v[np.asarray(s.mesh.faces)], 0.0)
        keep = near(lo, hi, swept, o.margin)
        if not keep.any():
            continue
        regions[pid] = (lo[keep].min(axis=0), hi[keep].max(axis=0))
        for k, verts in enumerate(prisms(s.mesh, s.pose, keep, o.shell)):
            _add_mesh(spec, wb, f"{pid}#{k}", verts, 2, o)
            names.append(pid)
    for bid, verts in boxes.items():
        lo, hi = verts.min(axis=0), verts.max(axis=0)
        if np.all(lo <= swept[1] + o.margin) and np.all(hi >= swept[0] - o.margin):
            regions[bid] = (lo, hi)
            _add_mesh(spec, wb, f"{bid}#0", verts, 2, o)
            names.append(bid)
    if not names:  # nothing near the path: the part follows the robot
        ahead = float(np.dot(poses[-1, :3, 3] - poses[0, :3, 3], axis))
        error, turn = _off(poses[-1], target)
        return Insertion(part, error <= tolerance and turn <= o.angle, ahead, float(np.dot(target[:3, 3] - poses[0, :3, 3], axis)),
                         error, turn, 0.0, (), float(times[-1]), False)
    i0 = _start_index(moving, poses, regions, o.margin)
    center = moving.mesh.bounds.mean(axis=0)
    frame = np.eye(4)
    frame[:3, 3] = center  # the body frame: the part frame moved to its box centre
    m0 = poses[i0] @ frame
    body = wb.add_body(name="held", pos=m0[:3, 3].tolist(), quat=_quat(m0[:3, :3]).tolist())
    body.add_freejoint()
    radius = float(np.max(np.linalg.norm(np.asarray(moving.mesh.vertices) - center, axis=1)))
    inertia = o.mass * max(radius / 2, 0.01) ** 2
    body.mass, body.inertia, body.explicitinertial = o.mass, [inertia] * 3, True
    shift = np.eye(4)
    shift[:3, 3] = -center
    n_static = len(names)
    if is_convex(moving.mesh):
        _add_mesh(spec, body, "held#0", np.asarray(moving.mesh.convex_hull.vertices) - center, 1, o)
    else:
        rest = (poses[-1] @ frame)[:3, 3] - m0[:3, 3]
        v = (np.asarray(moving.mesh.vertices) - center) @ m0[:3, :3].T + m0[:3, 3]
        lo, hi = triangle_boxes(v[np.asarray(moving.mesh.faces)], 0.0)
        lo, hi = np.minimum(lo, lo + rest), np.maximum(hi, hi + rest)
        keep = np.zeros(len(moving.mesh.faces), dtype=bool)
        for b in regions.values():
            keep |= near(lo, hi, b, o.margin)
        for k, verts in enumerate(prisms(moving.mesh, shift, keep, o.shell)):
            _add_mesh(spec, body, f"held#{k}", verts, 1, o)
    model = spec.compile()
    data = mujoco.MjData(model)
    return _run(part, model, data, names[:n_static], poses @ frame, times, i0, target @ frame, axis, tolerance, o)


def _quat(r: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(r, dtype=float).ravel())
    return q


def _off(m: np.ndarray, goal: np.ndarray) -> tuple[float, float]:
    """Distance [m] and angle [rad] of pose `m` from `goal` (4x4 each)."""
    rel = m[:3, :3].T @ goal[:3, :3]
    return float(np.linalg.norm(m[:3, 3] - goal[:3, 3])), float(rotation_angle(rel))


def _mat(q: np.ndarray) -> np.ndarray:
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(q, dtype=float))
    return m.reshape(3, 3)


def _rotvec(r: np.ndarray) -> np.ndarray:
    """The rotation vector [rad] of rotation matrix `r`."""
    q = _quat(r)
    v = np.zeros(3)
    mujoco.mju_quat2Vel(v, q, 1.0)
    return v


def _run(part: str, model: mujoco.MjModel, data: mujoco.MjData, owners: list[str], cmd: np.ndarray,
         times: np.ndarray, i0: int, goal: np.ndarray, axis: np.ndarray, tolerance: float,
         o: InsertionOptions) -> Insertion:
    """Step the model with the held body driven along `cmd` (body poses) from sample `i0`."""
    held = model.body("held").id
    held_geoms = set(np.nonzero(model.geom_bodyid == held)[0].tolist())
    axis = axis / np.linalg.norm(axis)
    k_lin = o.lateral * np.eye(3) + (o.stiffness - o.lateral) * np.outer(axis, axis)
    d_lin = 2 * np.sqrt(o.mass) * (np.sqrt(o.lateral) * np.eye(3)
                                   + (np.sqrt(o.stiffness) - np.sqrt(o.lateral)) * np.outer(axis, axis))
    inertia = float(model.body_inertia[held][0])
    d_rot = 2 * np.sqrt(o.torsion * inertia)
    t0, t_end = float(times[i0]), float(times[-1])
    pos_c = cmd[i0:, :3, 3]
    vel_c = np.gradient(pos_c, times[i0:], axis=0) if len(pos_c) > 1 else np.zeros_like(pos_c)
    rot_c = cmd[-1, :3, :3]
    start = cmd[0, :3, 3].copy()
    needed = float(np.dot(goal[:3, 3] - start, axis))
    data.qvel[0:3] = vel_c[0]
    mujoco.mj_forward(model, data)
    peak, touched, limited = 0.0, set(), False
    recent: list[float] = []
    span = max(1, round(o.window / o.timestep))
    force6 = np.zeros(6)
    stop = t_end
    steps = int(np.ceil((t_end - t0 + o.hold) / o.timestep))
    for k in range(steps):
        tau = min(t0 + k * o.timestep, t_end)
        j = min(int(np.searchsorted(times[i0:], tau)), len(pos_c) - 1)
        x = np.array(data.qpos[0:3])
        xc = pos_c[j] if j == 0 else pos_c[j - 1] + (pos_c[j] - pos_c[j - 1]) * (
            (tau - times[i0 + j - 1]) / max(times[i0 + j] - times[i0 + j - 1], 1e-12))
        vc = vel_c[j] if t0 + k * o.timestep <= t_end else np.zeros(3)
        lin = np.asarray(data.qvel[0:3])
        ang = np.asarray(data.qvel[3:6])  # body frame
        r = _mat(data.qpos[3:7])
        data.xfrc_applied[held, :3] = k_lin @ (xc - x) + d_lin @ (vc - lin)
        data.xfrc_applied[held, 3:] = o.torsion * _rotvec(rot_c @ r.T) - d_rot * (r @ ang)
        mujoco.mj_step(model, data)
        total = np.zeros(3)
        for i in range(data.ncon):
            c = data.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if g1 not in held_geoms and g2 not in held_geoms:
                continue
            mujoco.mj_contactForce(model, data, i, force6)
            f = np.asarray(c.frame).reshape(3, 3).T @ force6[:3]
            total += f if g2 in held_geoms else -f
            other = g1 if g2 in held_geoms else g2
            touched.add(owners[other] if other < len(owners) else "?")
        recent = [*recent[-(span - 1):], float(np.linalg.norm(total))] if span > 1 else [float(np.linalg.norm(total))]
        peak = max(peak, sum(recent) / span)
        depth = float(np.dot(data.qpos[0:3] - start, axis))
        if np.dot(xc - start, axis) - depth > tolerance and stop == t_end:
            stop = tau
        if peak > o.max_force:
            limited = True
            break
    final = np.eye(4)
    final[:3, :3], final[:3, 3] = _mat(data.qpos[3:7]), data.qpos[0:3]
    error, turn = _off(final, goal)
    depth = float(np.dot(final[:3, 3] - start, axis))
    reached = error <= tolerance and turn <= o.angle
    if stop == t_end and not reached:
        stop = float(times[i0])
    return Insertion(part, reached, depth, needed, error, turn, peak, tuple(sorted(touched)), stop, limited)

