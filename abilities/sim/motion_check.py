"""Collision checking of a trajectory as it will run, against the other robots' motions.

Each trajectory is planned against the other robots' joints at planning time; in parallel
branches those robots may move before or while it runs. Before a trajectory starts, the twin
samples it every `dt` [s] and checks each sample with the motion planner's collision world
built from the cell state at that simulated time (the other robots interpolated along their
running trajectories, the parts they carry with them). Motions that start later are checked
when they start, against this one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from abilities.motion_planner import CellState, Trajectory
from abilities.sim.twin import Motion

if TYPE_CHECKING:
    from abilities.sim.services import SimServices


@dataclass(frozen=True)
class Contact:
    """The first colliding sample: at simulated `time` [s], `after` [s] into the trajectory,
    the object `pairs` in contact, with the robot at `q` [rad]; `last_free` [s] is the time
    into the trajectory of the last sample found free."""

    time: float
    after: float
    last_free: float
    pairs: tuple[tuple[str, str], ...]
    q: tuple[float, ...]


def first_contact(services: SimServices, robot: str, traj: Trajectory, t: float, dt: float) -> Contact | None:
    """The first sample of `traj` (starting at `t` on `robot`) in collision, or None."""
    twin = services.twin
    motion = Motion(t, np.asarray(traj.times, dtype=float), traj.array())
    others = [r for r in twin.rest if r != robot]
    n = max(1, int(np.ceil(traj.duration / dt)))
    times = [t + min(k * dt, traj.duration) for k in range(n + 1)]
    end_pose = services.planner.fk(robot, traj.end)
    base = services.cell_state(t)
    carried_by_others = {pid for pid, p in twin.parts.items() if p.robot is not None and p.robot != robot}
    world = None
    private = False  # the planner's cached world is shared: moving robots in it needs our own
    world_key: tuple[tuple[float, ...], ...] | None = None
    last_free = 0.0
    for tk in times:
        # the state at tk: this robot (and what it holds) as it is now, the others at tk
        robots = dict(base.robots)
        for r in others:
            robots[r] = twin.joints(r, tk).tolist()
        key = tuple(tuple(round(v, 9) for v in robots[r]) for r in others)
        if world is None or (key != world_key and not private):
            parts = [p.model_copy(update={"pose": twin.part_pose(p.id, tk)}) if p.id in carried_by_others else p
                     for p in base.parts]
            state = services.grasp_contacts(CellState(robots=robots, parts=parts, allowed_contacts=base.allowed_contacts),
                                            robot, end_pose)
            private = world is not None  # the first: the planning query's world (cached); then one of our own
            world = services.planner.world(state, robot, cached=not private)
        elif key != world_key:  # our own world: the other robots (and what they carry) moved in it
            for r in others:
                world.move_robot(r, robots[r], {pid: twin.part_pose(pid, tk).matrix() for pid in carried_by_others
                                                if twin.parts[pid].robot == r})
        world_key = key
        q = motion.at(tk)
        if not world.is_valid(q):
            return Contact(tk, tk - t, last_free, tuple(world.colliding_pairs(q)), tuple(float(v) for v in q))
        last_free = tk - t
    return None
