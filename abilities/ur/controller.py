"""The robot-controller abilities on real arms, and the delegation of every other ability to
the twin's shared services (`abilities.sim.services.SimServices`), kept in step with the
arms: before each delegated call the twin's joints are set to the arms' actual joints.

Hardware abilities and what they do on the arm:

* `execute_trajectory(robot, trajectory)`: with a cell, first checked in the twin against the
  other arms' running trajectories (refused, `MotionRefused`, before the arm moves); then a
  URScript servoj program (see `abilities.ur.urscript`);
* `gripper_close` / `gripper_open`: Robotiq socket (activate, `SET POS/SPE/FOR`, `GTO 1`,
  wait for OBJ); closing on nothing (OBJ 3) fails when `require_object`;
* `screwdriver_pick`: `screw_pick_output` on (held while the bit holds the screw), wait
  `screw_pick_time`; `screwdriver_drive`: the torque's driver program selected, started, its
  OK/NOK read back (`abilities.ur.screwdriver`), then `screw_pick_output` off;
* `get_robot_pose`: actual_TCP_pose (the controller's TCP must be the flange), in the cell
  frame with the cell's robot base and tool TCP, else in the robot's Base frame;
* `get_cell_state`: the twin's state with the arms' joints, or only the joints without a cell.

With a cell the twin also checks and books each hardware action (a gripper closes on a part
the twin places between its fingers; the part then moves with the arm in the twin).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from abilities.motion_planner import CellState, Trajectory
from abilities.motion_planner.kinematics import JOINT_NAMES
from abilities.motion_planner.trajectory import TrajectoryLimits, time_parametrize
from abilities.sim.motion_check import first_contact
from abilities.sim.services import SimServices
from abilities.sim.twin import Motion
from abilities.ur.arm import Aborted, Arm, ArmError, Cancelled, NotStarted
from abilities.ur.config import UrOptions
from abilities.ur.refusal import MotionRefused, UrError
from abilities.ur.safety import CellHalted, Supervisor
from abilities.ur.tool_abilities import ToolAbilities
from abilities.ur.validate import check_trajectory, stopping_path
from fcm.pose import Pose

HARDWARE = ("execute_trajectory", "get_robot_pose", "gripper_close", "gripper_open", "screwdriver_pick",
            "screwdriver_drive", "get_cell_state")


def as_trajectory(robot: str, value: Any, services: SimServices | None) -> tuple[np.ndarray, np.ndarray]:
    """`(times [s], positions N x 6 [rad])` of a trajectory value: a motion planner
    `Trajectory`, a dict `{"times": [...], "positions": [[...]*6, ...]}`, or a list of joint
    vectors (the planner's times when the sim services planned it, else time-parametrized
    with ruckig at the UR5e limits)."""
    if isinstance(value, Trajectory):
        return np.asarray(value.times, float), value.array()
    if isinstance(value, dict) and "positions" in value and "times" in value:
        t, q = np.asarray(value["times"], float), np.asarray(value["positions"], float)
        if q.ndim != 2 or q.shape[1] != 6 or t.shape != (q.shape[0],) or q.shape[0] == 0 or np.any(np.diff(t) < 0):
            raise UrError("execute_trajectory", f"trajectory dict must have N increasing times [s] and N x 6 positions "
                                                f"[rad], got times {list(t.shape)} and positions {list(q.shape)}")
        return t, q
    if services is not None:
        traj = services._as_trajectory(robot, value)
        return np.asarray(traj.times, float), traj.array()
    try:
        q = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        q = np.zeros((0,))
    if q.ndim != 2 or q.shape[0] == 0 or q.shape[1] != 6:
        raise UrError("execute_trajectory", f"trajectory must be a non-empty list of 6 joint values [rad], got shape {list(q.shape)}")
    traj = time_parametrize(robot, JOINT_NAMES, q, TrajectoryLimits(), stop_at_waypoints=False)
    return np.asarray(traj.times, float), traj.array()


def stopping_motion(t: float, q: np.ndarray, qd: np.ndarray, deceleration: float) -> Motion:
    """Where `stopj(deceleration)` takes an arm at `q` [rad] moving at `qd` [rad/s] from time
    `t` [s]: every joint slows down together along its current direction, the fastest one at
    `deceleration` [rad/s^2], until it stands still (`T = max|qd| / a`)."""
    peak = float(np.max(np.abs(qd)))
    duration = peak / deceleration if deceleration > 0 else 0.0
    if duration <= 1e-6:
        return Motion(t, np.array([0.0]), np.asarray(q, float)[None, :])
    ts = np.linspace(0.0, duration, 11)
    return Motion(t, ts, np.array([q + qd * (u - u * u / (2 * duration)) for u in ts]))


def base_pose(tcp: list[float]) -> Pose:
    """A UR pose `[x, y, z, rx, ry, rz]` [m, rad] as an FCM `Pose`."""
    return Pose.from_matrix(np.block([[Rotation.from_rotvec(tcp[3:]).as_matrix(), np.reshape(tcp[:3], (3, 1))],
                                      [np.zeros((1, 3)), np.ones((1, 1))]]))


class Controller(ToolAbilities):
    """Handlers `(args, cancel) -> value` of the hardware abilities; `lock` guards the
    twin (`services`), which every worker thread shares."""

    def __init__(self, arms: Mapping[str, Arm], options: UrOptions, services: SimServices | None,
                 clock: Callable[[], float]) -> None:
        self.arms, self.options, self.services, self.clock = arms, options, services, clock
        self.lock = threading.RLock()
        """Guards the twin and the motion planner (planning queries, the motion check, bookings)."""
        self._motions = threading.Lock()
        """Guards `running` and `moving_time` (taken after `lock` when both are)."""
        self.running: dict[str, Motion] = {}
        """robot -> the trajectory it follows now, on the backend clock (for the motion check)."""
        self.moving_time: dict[str, float] = {r: 0.0 for r in arms}
        """robot -> wall-clock time [s] spent in motion programs so far."""
        self.supervisor = Supervisor(arms, options)
        """Watches every arm and stops them all on any fault (`abilities.ur.safety`)."""
        self.tools = dict(options.tools)
        if services is not None:
            self.tools |= {r.tool: r.id for r in services.ctx.cell.robots if r.tool}

    # -- routing -------------------------------------------------------------------------
    def arm(self, robot: str) -> Arm:
        if robot not in self.arms:
            raise UrError("", f"no arm is configured for robot '{robot}'; configured: {', '.join(self.arms)} (hosts=...)")
        return self.arms[robot]

    def robot_of(self, name: str, args: Mapping[str, Any]) -> str | None:
        """The robot a hardware call runs on (None: not tied to one arm)."""
        if name in ("execute_trajectory", "get_robot_pose"):
            return str(args["robot"])
        for key in ("gripper", "screwdriver"):
            if key in args and name.startswith(key):
                tool = str(args[key])
                if tool not in self.tools:
                    raise UrError(name, f"{key} '{tool}' is mounted on no configured robot; known tools: "
                                        f"{', '.join(self.tools) or 'none'} (give a cell, or tools=...)")
                return self.tools[tool]
        return None

    def sync(self) -> None:
        """The twin's joints := the arms' actual joints (caller holds `lock`)."""
        if self.services is None:
            return
        twin = self.services.twin
        for robot, arm in self.arms.items():
            if robot in twin.rest:
                twin.motion.pop(robot, None)
                twin.rest[robot] = arm.last_joints()  # the last measured ones if the arm is gone

    def delegate(self, name: str, args: Mapping[str, Any]) -> Any:
        """A non-hardware ability answered by the twin's services."""
        if self.services is None or name not in self.services.handlers:
            raise UrError(name, f"ability '{name}' is not provided by the ur backend "
                                + ("without a cell: give --backend-option bop=FILE (or cell= and design=)"
                                   if self.services is None else "(nor by the sim services)"))
        with self.lock:
            self.sync()
            return self.services.handlers[name](args, self.clock())[0]

    def _booked(self, name: str, args: Mapping[str, Any], act: Callable[[], None],
                undo: Callable[[], None]) -> None:
        """Check and book `name` in the twin, then `act` on the hardware; `undo` the
        booking when the hardware fails."""
        robot = self.robot_of(name, args) or ""
        self.supervisor.ready(robot)
        if self.services is not None:
            with self.lock:
                self.sync()
                self.services.handlers[name](args, self.clock())
        try:
            act()
        except BaseException as e:
            if self.services is not None:
                with self.lock:
                    undo()
            if not isinstance(e, CellHalted):  # any hardware failure stops every arm
                self.supervisor.halt(robot, "hardware", f"{name} failed: {e}")
            raise

    # -- handlers ------------------------------------------------------------------------
    def check_motion(self, robot: str, times: np.ndarray, positions: np.ndarray) -> None:
        """With a cell: check the trajectory in the twin against the other arms' running
        trajectories (`abilities.sim.motion_check`) and book it; raises `MotionRefused`."""
        s = self.services
        if s is None:  # no twin to check in: the motion is only booked
            with self._motions:
                self.running[robot] = Motion(self.clock(), times - times[0], positions)
            return
        with self.lock:
            t = self.clock()
            self.sync()
            if s.options.check_motion:
                traj = Trajectory(robot=robot, joint_names=JOINT_NAMES, times=(times - times[0]).tolist(),
                                  positions=positions.tolist())
                with self._motions:
                    others = {r: m for r, m in self.running.items() if r != robot and t < m.end}
                stop = traj.model_copy(update={"positions": stopping_path(
                    times, positions, self.options.stop_deceleration).tolist()})
                try:
                    s.twin.motion.update(others)
                    hit = first_contact(s, robot, traj, t, s.options.check_step)
                    hit_stop = (first_contact(s, robot, stop, t, s.options.check_step)
                                if hit is None and self.options.check_stopping else None)
                finally:
                    self.sync()
                if hit is not None:
                    raise MotionRefused(robot, hit)
                if hit_stop is not None:
                    raise MotionRefused(robot, hit_stop, stopping=True)
            with self._motions:  # booked before the lock is released: the next check sees it
                self.running[robot] = Motion(t, times - times[0], positions)

    def execute_trajectory(self, args: Mapping[str, Any], cancel: threading.Event) -> None:
        robot = str(args["robot"])
        arm = self.arm(robot)
        times, positions = as_trajectory(robot, args["trajectory"], self.services)
        self.supervisor.ready(robot)  # waits while an arm is being reconnected
        times, _ = check_trajectory(robot, times, positions, self.options, self._tcp(robot))
        self.check_motion(robot, times, positions)
        t0 = time.monotonic()
        stopped = True
        try:
            arm.follow(times, positions, cancel, self.supervisor)
        except NotStarted:
            raise
        except BaseException as e:
            stopped = self._stop(robot, arm, e)
            if isinstance(e, Aborted):
                raise CellHalted(e.fault, robot) from None
            raise
        finally:  # the twin takes the arm's joints at its next use (`sync`)
            with self._motions:
                self.moving_time[robot] = self.moving_time.get(robot, 0.0) + time.monotonic() - t0
                if stopped:
                    self.running.pop(robot, None)

    def _tcp(self, robot: str) -> np.ndarray | None:
        """The mounted tool's TCP in the flange frame (4 x 4), with a cell; else None."""
        if self.services is None:
            return None
        r = self.services.ctx.cell.robot(robot)
        return self.services.ctx.cell.tool(r.tool).tcp.matrix() if r.tool else None

    def _stop(self, robot: str, arm: Arm, error: BaseException) -> bool:
        """After a motion ended abnormally: stop every arm (unless the cell was halted
        already), keep `robot` in the running set on its predicted `stopj` path until RTDE
        shows it stopped; True once it is measured stopped."""
        if isinstance(error, Cancelled):
            self.supervisor.halt(robot, "cancel", "its motion was cancelled", latch=False)
        elif not isinstance(error, Aborted):
            self.supervisor.halt(robot, "motion", str(error))
        try:
            q, qd = arm.joints(), arm.velocities()
        except ArmError:
            return False  # no data: it stays booked on its planned trajectory
        stop = stopping_motion(self.clock(), q, qd, self.options.stop_deceleration)
        with self._motions:
            self.running[robot] = stop
        return arm.wait_stopped(self.options.stop_timeout)

    def measured_moving_time(self) -> dict[str, float]:
        """robot -> wall-clock time [s] spent in motion programs so far."""
        with self._motions:
            return dict(self.moving_time)

    def get_robot_pose(self, args: Mapping[str, Any], cancel: threading.Event) -> Pose:
        robot = str(args["robot"])
        self.supervisor.ready(robot)
        pose = base_pose(self.arm(robot).tcp_pose())
        if self.services is None:
            return pose
        cell = self.services.ctx.cell
        r = cell.robot(robot)
        tcp = cell.tool(r.tool).tcp if r.tool else Pose()
        return r.base * pose * tcp

    def get_cell_state(self, args: Mapping[str, Any], cancel: threading.Event) -> Any:
        self.supervisor.ready()
        if self.services is None:
            return CellState(robots={r: a.joints().tolist() for r, a in self.arms.items()}).model_dump(mode="json")
        return self.delegate("get_cell_state", args)


__all__ = ["HARDWARE", "ArmError", "Controller", "MotionRefused", "UrError", "as_trajectory", "base_pose"]
