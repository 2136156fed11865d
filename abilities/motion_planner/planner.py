"""`MotionPlanner`: the ability provider behind `get_cell_state`, `plan_trajectory` and the
linear approach moves, for the sim and the UR backends alike.

Targets are TCP poses in the cell frame; joint vectors are in [rad]; trajectories are sampled
at the UR controller rate (see `trajectory.py` for the limits and their sources).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from abilities.motion_planner.cache import PlanCache, plan_key
from abilities.motion_planner.errors import (
    GoalInCollision,
    NoPlan,
    StartInCollision,
    Unreachable,
    WorldTimeout,
)
from abilities.motion_planner.ik import ik_solutions, ur_ik
from abilities.motion_planner.joint_planner import BatchValid, plan_joint_path, query_seed
from abilities.motion_planner.kinematics import JOINT_NAMES, UR5E_DH, RobotKinematics
from abilities.motion_planner.state import CellState
from abilities.motion_planner.trajectory import Trajectory, TrajectoryLimits, time_parametrize
from abilities.motion_planner.world import CollisionWorld, WorldOptions
from fcm.cell import Cell
from fcm.pose import Pose

WORLD_CACHE_SIZE = 16
"""Collision worlds kept per planner, keyed by the moving robot and `CellState.world_key`
(and the robot's joints when it holds a part: the part's offset to the flange depends on them)."""


@dataclass(frozen=True)
class PlannerOptions:
    """How the planner plans.

    `planner`: an OMPL geometric planner name (RRTConnect by default); `range` [rad] its
    maximum extension (0: OMPL's default, 20% of the space's extent, ~6 rad for +-2pi
    joints). `timeout` [s] per query: the planning thread's CPU time from the moment the
    collision world is ready (IK, direct tries, OMPL, simplification), so neither building
    the world nor other processes count; `wall_timeout` [s] bounds the same planning in wall
    time (a machine so loaded that the CPU budget would take forever); `world_timeout` [s]
    bounds building one collision world (wall time, checked when the build returns:
    `WorldTimeout`).
    `resolution` [rad]: joint-space distance between collision-checked states on every motion.
    `try_direct`: check the straight joint segment to each goal, then through home, before
    sampling. `simplify`: one pass of OMPL's PathSimplifier (vertex reduction, rope
    shortcutting with step `rope_delta`, vertex reduction). `naive_collision`: test every
    object pair with no broad phase (the bench baseline). `linear_step` [m] and
    `linear_angle_step` [rad]: TCP interpolation of linear moves; `linear_max_joint_step`
    [rad]: the largest joint change allowed between two linear waypoints (continuity).
    `seed`: the run seed; each query is planned with OMPL seeded from it and the query
    (`joint_planner.query_seed`), so the same query with the same seed gives the same path
    whatever was planned before in the process. `cache_size`: plans kept.
    """

    planner: str = "RRTConnect"
    range: float = 2.0
    timeout: float = 2.0
    wall_timeout: float = 20.0
    world_timeout: float = 30.0
    resolution: float = 0.02
    try_direct: bool = True
    simplify: bool = True
    rope_delta: float = 3.0
    naive_collision: bool = False
    linear_step: float = 0.005
    linear_angle_step: float = 0.05
    linear_max_joint_step: float = 0.2
    seed: int = 1
    cache_size: int = 256
    limits: TrajectoryLimits = field(default_factory=TrajectoryLimits)
    world: WorldOptions = field(default_factory=WorldOptions)


class MotionPlanner:
    """Kinematics, IK, collision checking and planning for the robots of `cell`."""

    def __init__(self, cell: Cell, options: PlannerOptions | None = None) -> None:
        self.cell = cell
        self.options = options or PlannerOptions()
        self.kin = {r.id: RobotKinematics(cell, r.id) for r in cell.robots}
        self.cache = PlanCache(self.options.cache_size)
        self._worlds: dict[tuple[object, ...], CollisionWorld] = {}
        self.last_world: CollisionWorld | None = None
        """The collision world of the last query (for inspection and tests)."""
        self.last_path: np.ndarray | None = None
        """The joint path [rad] (K x 6) of the last plan, before time parametrization."""

    # -- kinematics ----------------------------------------------------------------------
    def _robot(self, robot_id: str) -> RobotKinematics:
        if robot_id not in self.kin:
            raise KeyError(f"robot '{robot_id}' does not exist; available: {', '.join(self.kin)}")
        return self.kin[robot_id]

    def fk(self, robot_id: str, q: list[float]) -> Pose:
        """TCP pose in the cell frame for joint vector `q` [rad]."""
        return Pose.from_matrix(self._robot(robot_id).tcp_pose(np.asarray(q, dtype=float)))

    def ik(self, robot_id: str, target: Pose, state: CellState | None = None) -> list[list[float]]:
        """Joint vectors [rad] putting the TCP at `target` (cell frame): every analytic UR
        solution inside the joint limits, each at the 2-pi representative nearest the current
        joints (`state`, else home), closest first; with a `state`, those in collision dropped."""
        k = self._robot(robot_id)
        q_ref = np.asarray(state.robots[robot_id], dtype=float) if state else k.home
        sols = ik_solutions(k.flange_target(target.matrix()), k.limits, q_ref)
        if state is not None:
            world = self.world(state, robot_id)
            sols = [s for s in sols if world.is_valid(s)]
        return [s.tolist() for s in sols]

    # -- collision -----------------------------------------------------------------------
    def world(self, state: CellState, robot_id: str, cached: bool = True) -> CollisionWorld:
        """The collision world of `state` with `robot_id` moving; `cached=False`: a new one,
        not kept (its owner may move the other robots in it: `CollisionWorld.move_robot`)."""
        self._robot(robot_id)
        missing = [r for r in self.kin if r not in state.robots]
        if missing:
            raise KeyError(f"cell state has no joints for robot(s) {', '.join(missing)}; it has: {', '.join(state.robots)}")
        if not cached:
            t0 = time.perf_counter()
            w = CollisionWorld(self.cell, self.kin, state, robot_id, self.options.world)
            if time.perf_counter() - t0 > self.options.world_timeout:
                raise WorldTimeout(robot_id, time.perf_counter() - t0, self.options.world_timeout)
            return w
        holds = any(p.attached_to in (robot_id, self.cell.robot(robot_id).tool) for p in state.parts)
        key = (robot_id, state.world_key(robot_id), tuple(state.robots[robot_id]) if holds else None)
        w = self._worlds.get(key)
        if w is None:
            t0 = time.perf_counter()
            w = CollisionWorld(self.cell, self.kin, state, robot_id, self.options.world)
            spent = time.perf_counter() - t0
            if spent > self.options.world_timeout:
                raise WorldTimeout(robot_id, spent, self.options.world_timeout)
            self._worlds[key] = w
            while len(self._worlds) > WORLD_CACHE_SIZE:
                self._worlds.pop(next(iter(self._worlds)))
        w.checks = 0
        self.last_world = w
        return w

    def check_state(self, state: CellState) -> list[tuple[str, str]]:
        """Every colliding pair of objects (names as in the collision world) in `state`."""
        seen: set[frozenset[str]] = set()
        out: list[tuple[str, str]] = []
        for rid in self.kin:
            w = self.world(state, rid)
            for a, b in w.colliding_pairs(np.asarray(state.robots[rid], dtype=float)):
                if frozenset((a, b)) not in seen:
                    seen.add(frozenset((a, b)))
                    out.append((a, b))
        return out

    def _validator(self, world: CollisionWorld) -> Callable[[np.ndarray], bool]:
        return world.is_valid_naive if self.options.naive_collision else world.is_valid

    def _batch_validator(self, world: CollisionWorld) -> BatchValid | None:
        """The batched check of many states (None for the naive baseline: one by one)."""
        return None if self.options.naive_collision else world.states_valid

    # -- planning ------------------------------------------------------------------------
    def _start(self, state: CellState, robot_id: str) -> tuple[np.ndarray, CollisionWorld]:
        k = self._robot(robot_id)
        world = self.world(state, robot_id)
        q0 = np.asarray(state.robots[robot_id], dtype=float)
        if not k.within_limits(q0):
            raise StartInCollision(robot_id, ((f"{robot_id}/joints", "joint_limits"),))
        if not world.is_valid(q0):
            raise StartInCollision(robot_id, tuple(world.colliding_pairs(q0)))
        return q0, world

    def goal_solutions(self, world: CollisionWorld, robot_id: str, target: Pose, q_ref: np.ndarray) -> list[np.ndarray]:
        """Collision-free IK solutions for `target`, closest to `q_ref` first; raises
        `Unreachable` with the reason (and the colliding pairs when all collide)."""
        k = self._robot(robot_id)
        flange = k.flange_target(target.matrix())
        raw = ur_ik(flange, UR5E_DH, q6_ref=float(q_ref[5]))
        if not raw:
            wrist = flange[:3, 3] - UR5E_DH.d[5] * flange[:3, 2]
            dist = float(np.linalg.norm(wrist - np.array([0.0, 0.0, UR5E_DH.d[0]])))
            raise Unreachable(robot_id, target, f"no IK solution: out of reach (wrist centre {dist:.3f} m from the shoulder; "
                              f"reach {abs(UR5E_DH.a[1]) + abs(UR5E_DH.a[2]):.3f} m)")
        sols = ik_solutions(flange, k.limits, q_ref, raw=raw)
        if not sols:
            raise Unreachable(robot_id, target, f"all {len(raw)} IK solutions outside the joint limits")
        free = [s for s in sols if world.is_valid(s)]
        if not free:
            pairs: list[tuple[str, str]] = []
            for s in sols:
                for p in world.colliding_pairs(s):
                    if p not in pairs:
                        pairs.append(p)
            raise Unreachable(robot_id, target, f"all {len(sols)} IK solutions within limits in collision", tuple(pairs))
        return free

    def plan(self, state: CellState, robot_id: str, target: Pose) -> Trajectory:
        """A collision-free trajectory moving `robot_id`'s TCP from its state to `target`."""
        key = plan_key("pose", robot_id, state.robots.get(robot_id, []), (*target.position, *target.quaternion),
                       state.world_key(robot_id), self.options)
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        q0, world = self._start(state, robot_id)
        t0 = time.thread_time(), time.perf_counter()  # planning starts once the world is built
        goals = self.goal_solutions(world, robot_id, target, q0)
        traj = self._plan_to(world, robot_id, q0, goals, target, t0, key)
        self.cache.put(key, traj)
        return traj

    def plan_joints(self, state: CellState, robot_id: str, q_goal: list[float]) -> Trajectory:
        """A collision-free trajectory from `robot_id`'s state to the joint vector `q_goal` [rad]."""
        key = plan_key("joints", robot_id, state.robots.get(robot_id, []), q_goal, state.world_key(robot_id), self.options)
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        q0, world = self._start(state, robot_id)
        t0 = time.thread_time(), time.perf_counter()
        g = np.asarray(q_goal, dtype=float)
        k = self._robot(robot_id)
        if len(g) != 6 or not k.within_limits(g):
            raise Unreachable(robot_id, self.fk(robot_id, list(g)) if len(g) == 6 else Pose(),
                              f"goal joints {np.round(g, 3).tolist()} outside the joint limits")
        if not world.is_valid(g):  # the pairs (python-fcl, all of them) only to name them
            raise GoalInCollision(robot_id, tuple(float(v) for v in g), tuple(world.colliding_pairs(g)))
        traj = self._plan_to(world, robot_id, q0, [g], tuple(float(v) for v in g), t0, key)
        self.cache.put(key, traj)
        return traj

    def _plan_to(self, world: CollisionWorld, robot_id: str, q0: np.ndarray, goals: list[np.ndarray],
                 target: Pose | tuple[float, ...], t0: tuple[float, float], key: object) -> Trajectory:
        """Plan from `q0` to one of `goals`; `t0` = (thread CPU time, wall time) [s] when this
        query's planning began, `key` the query (its `plan_key`, for its seed)."""
        o = self.options
        cpu0, wall0 = t0
        res = plan_joint_path(self._validator(world), q0, goals, self._robot(robot_id).limits, o.planner,
                              o.timeout - (time.thread_time() - cpu0), o.resolution,
                              try_direct=o.try_direct, simplify=o.simplify, planner_range=o.range,
                              via=[self._robot(robot_id).home], rope_delta=o.rope_delta,
                              batch=self._batch_validator(world), seed=query_seed(o.seed, key),
                              wall_timeout=o.wall_timeout - (time.perf_counter() - wall0))
        if res.path is None:
            raise NoPlan(robot_id, target, time.thread_time() - cpu0,
                         f"{o.planner} found no path within {o.timeout:.3f} s of planning (CPU time)")
        self.last_path = res.path
        return time_parametrize(robot_id, JOINT_NAMES, res.path, o.limits, stop_at_waypoints=True)

    def plan_linear(self, state: CellState, robot_id: str, target: Pose, step: float | None = None) -> Trajectory:
        """A straight-line TCP move (approach, insertion, retreat) from the current TCP pose to
        `target`; see `linear.py`."""
        from abilities.motion_planner.linear import plan_linear

        return plan_linear(self, state, robot_id, target, step if step is not None else self.options.linear_step)

