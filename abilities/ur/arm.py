"""One UR arm as the `ur` backend reaches it: the project's RTDE client (state, and the
digital outputs as RTDE inputs), its dashboard client (remote control, power), URScript
programs over the script port 30003 (motion, stops), and the Robotiq socket (gripper).

Every client is plain Python sockets with timeouts: a controller that is killed, stalls or
is unplugged shows as `rtde.lost` / a growing `rtde.age()` (the supervisor's watchdog,
`abilities.ur.safety`) and as errors from calls, never as a process abort.
"""

from __future__ import annotations

import itertools
import socket
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from abilities.ur.arm_errors import Aborted, ArmError, ArmUnreachable, Cancelled, NotStarted
from abilities.ur.config import DigitalOutput, UrOptions
from abilities.ur.dashboard import DashboardClient, DashboardError
from abilities.ur.robotiq import RobotiqGripper
from abilities.ur.rtde_client import RTDEClient, RTDEError
from abilities.ur.urscript import stop_program, trajectory_program

if TYPE_CHECKING:
    from abilities.ur.safety import Supervisor

SCRIPT_PORT = 30003
RUNNING, NORMAL = 7, 1
"""RTDE robot_mode RUNNING and safety_mode NORMAL."""
POLL = 0.004
"""[s] between state reads while a motion runs."""
STILL = 0.005
"""[rad/s]: an arm whose every joint is slower than this is stopped."""
IO_INPUTS = ["standard_digital_output_mask", "standard_digital_output", "configurable_digital_output_mask",
             "configurable_digital_output", "tool_digital_output_mask", "tool_digital_output"]


_tokens = itertools.count(int(time.time()) % 100_000 * 1000 + 1)


class Arm:
    """The connections to robot `robot` at `host` (opened in the constructor)."""

    def __init__(self, robot: str, host: str, options: UrOptions) -> None:
        self.robot, self.host, self.options = robot, host, options
        self.script_lock = threading.Lock()
        self.moving = False
        """True from sending a motion program until the arm is measured stopped after it."""
        self.following = False
        """True while a motion program the backend sent runs (it wrote its start token)."""
        variables = ["timestamp", "actual_q", "actual_qd", "actual_TCP_pose", "robot_mode", "safety_mode",
                     "runtime_state", "actual_digital_output_bits", "actual_digital_input_bits", "speed_scaling",
                     "target_speed_fraction", f"output_int_register_{options.register_started}",
                     f"output_int_register_{options.register_done}"]
        self.gripper = RobotiqGripper(host)
        self._open: list[Callable[[], object]] = [self.gripper.close]
        try:
            self.dashboard = DashboardClient(host)
            self._open.append(self.dashboard.close)
            if not self.dashboard.is_in_remote_control():
                raise ArmUnreachable(robot, f"the controller at {host} is not in remote control mode: switch it to "
                                            "Remote Control on the teach pendant (it refuses programs otherwise)")
            if options.power_on:
                self._power_on()
            self.rtde = RTDEClient(host, options.rtde_frequency, variables, {"io": IO_INPUTS})
            self._open.append(self.rtde.close)
            self.rtde.wait_first()
        except (DashboardError, RTDEError) as e:
            self.close()
            raise ArmUnreachable(robot, f"cannot connect to the controller at {host}: {e}") from None
        except BaseException:
            self.close()
            raise

    def reconnect(self) -> None:
        """Open new dashboard and RTDE sessions with the controller (after it was lost) and
        wait for fresh data; the old ones are closed. Raises `ArmUnreachable`."""
        self.rtde.close()
        self.dashboard.close()
        try:
            self.dashboard = DashboardClient(self.host, timeout=1.0)
            self._open.append(self.dashboard.close)
            if not self.dashboard.is_in_remote_control():
                raise ArmUnreachable(self.robot, f"the controller at {self.host} is not in remote control mode")
            self.rtde = RTDEClient(self.host, self.options.rtde_frequency, self.rtde.names, {"io": IO_INPUTS},
                                   timeout=1.0)
            self._open.append(self.rtde.close)
            self.rtde.wait_first()
        except (DashboardError, RTDEError) as e:
            raise ArmUnreachable(self.robot, f"cannot reconnect to the controller at {self.host}: {e}") from None

    def _power_on(self, timeout: float = 30.0) -> None:
        """Dashboard `power on`, wait for IDLE, `brake release`, wait for RUNNING (bounded)."""
        for command, want in (("power on", ("IDLE", "RUNNING")), ("brake release", ("RUNNING",))):
            self.dashboard.command(command)
            deadline = time.monotonic() + timeout
            while not self.dashboard.robotmode().endswith(want):
                if time.monotonic() > deadline:
                    raise ArmError(self.robot, f"power on: {self.dashboard.robotmode()} after {timeout} s (want {want[0]})")
                time.sleep(0.1)

    def close(self) -> None:
        """Disconnect every interface that was opened (most recent first); never raises."""
        while self._open:
            try:
                self._open.pop()()
            except (RuntimeError, OSError):
                pass

    # -- state ---------------------------------------------------------------------------
    def value(self, name: str) -> object:
        """The latest RTDE output `name` (raises `ArmError` once the session is lost)."""
        try:
            return self.rtde.value(name)
        except RTDEError as e:
            raise ArmError(self.robot, f"{e}: the controller at {self.host} is gone (killed, rebooted or "
                                       "unplugged?)") from None

    def joints(self) -> np.ndarray:
        """Actual joint positions [rad]."""
        return np.asarray(self.value("actual_q"), dtype=float)

    def last_joints(self) -> np.ndarray:
        """The last measured joint positions [rad], also after the session ended (never raises)."""
        return np.asarray(self.rtde.snapshot().get("actual_q", [np.nan] * 6), dtype=float)

    def velocities(self) -> np.ndarray:
        """Actual joint velocities [rad/s]."""
        return np.asarray(self.value("actual_qd"), dtype=float)

    def tcp_pose(self) -> list[float]:
        """actual_TCP_pose: `[x, y, z, rx, ry, rz]` in the Base frame [m, rad]."""
        return list(self.value("actual_TCP_pose"))  # type: ignore[call-overload]

    def digital_output_bits(self) -> int:
        """actual_digital_output_bits (0-7 standard, 8-15 configurable, 16-17 tool)."""
        return int(self.value("actual_digital_output_bits"))  # type: ignore[call-overload]

    def digital_input_bits(self) -> int:
        """actual_digital_input_bits (0-7 standard, 8-15 configurable, 16-17 tool)."""
        return int(self.value("actual_digital_input_bits"))  # type: ignore[call-overload]

    def check_ready(self) -> None:
        """Raise `NotStarted` unless the arm is RUNNING in NORMAL safety mode (REDUCED too
        with `reduced_mode=allow`), its data fresh, and at full speed unless `speed_scaling=stretch`."""
        o = self.options
        if self.rtde.lost is not None or self.rtde.age() > o.stale_after:
            raise NotStarted(self.robot, f"no fresh RTDE data ({self.rtde.lost or f'{self.rtde.age():.3f} s old'})")
        mode, safety = self.value("robot_mode"), self.value("safety_mode")
        if mode != RUNNING or not (safety == NORMAL or (safety == 2 and o.reduced_mode == "allow")):
            try:
                said = f"; dashboard: {self.dashboard.robotmode()}, {self.dashboard.safetystatus()}"
            except DashboardError:
                said = ""
            raise NotStarted(self.robot, f"not ready: robot_mode {mode} (want {RUNNING} RUNNING), safety_mode {safety} "
                                         f"(want {NORMAL} NORMAL){said}")
        scaling = float(self.value("target_speed_fraction"))  # type: ignore[arg-type]
        if o.speed_scaling == "abort" and scaling < 0.99:
            raise NotStarted(self.robot, f"the speed slider is at {scaling * 100:.0f} %: servoj would lag the checked "
                                         "path; set it to 100 % or pass --backend-option speed_scaling=stretch")

    # -- programs ------------------------------------------------------------------------
    def send_script(self, program: str, timeout: float = 2.0) -> None:
        """Send URScript text to the script port (a new program replaces the running one)."""
        with self.script_lock:
            try:
                with socket.create_connection((self.host, SCRIPT_PORT), timeout=timeout) as s:
                    s.sendall(program.encode())
            except OSError as e:
                raise ArmError(self.robot, f"cannot send a program to {self.host}:{SCRIPT_PORT}: {e}") from None

    def send_stop(self) -> None:
        """Stop the arm: a `stopj` program (it replaces the running one), then the dashboard's
        `stop` (a program paused by a safeguard stop would otherwise resume when the safeguard
        closes, and a controller outside NORMAL refuses new programs). 0.5 s timeouts; never
        raises (the arm may be gone)."""
        try:
            self.send_script(stop_program(self.options.stop_deceleration), timeout=0.5)
        except ArmError:
            pass
        try:
            self.dashboard.command("stop")
        except DashboardError:
            pass

    def follow(self, times: np.ndarray, positions: np.ndarray, cancel: threading.Event, supervisor: Supervisor) -> None:
        """Run the trajectory and return once the arm reached its last sample. Raises
        `NotStarted` (nothing sent), `ArmError` (did not start, stopped early, off target,
        timeout), `Cancelled` or `Aborted` (the cell was halted); after any of the last three
        the caller stops every arm (`Supervisor.halt`) and waits for this one (`wait_stopped`)."""
        o = self.options
        gen = supervisor.generation
        supervisor.check(self.robot)
        self.check_ready()
        gap = float(np.max(np.abs(self.joints() - positions[0])))
        if gap > o.start_tolerance:
            raise NotStarted(self.robot, f"trajectory starts {gap:.4f} rad from the arm's joints "
                                         f"{np.round(self.joints(), 4).tolist()} (tolerance {o.start_tolerance} rad)")
        token = next(_tokens)
        program = trajectory_program(f"aa_move_{token}", times, positions, token, servo_dt=o.servo_dt,
                                     lookahead=o.lookahead, gain=o.gain, settle=o.settle_time,
                                     register_started=o.register_started, register_done=o.register_done,
                                     deceleration=o.stop_deceleration)
        self.moving = True
        self.send_script(program)
        t0 = time.monotonic()
        started = f"output_int_register_{o.register_started}"
        while self.value(started) != token:
            self._poll(cancel, supervisor, gen, t0 + o.start_timeout, "did not start the motion program "
                                                                      "(is it in remote control?)")
        self.following = True
        try:
            # program time to run [s] at speed scaling 1
            self._follow(token, cancel, supervisor, gen, t0, o.settle_time + float(times[-1] - times[0]))
        finally:
            self.following = False
        gap = float(np.max(np.abs(self.joints() - positions[-1])))
        self.moving = False
        if gap > o.end_tolerance:
            raise ArmError(self.robot, f"motion ended {gap:.4f} rad from the trajectory's end (tolerance {o.end_tolerance} rad)")

    def _follow(self, token: int, cancel: threading.Event, supervisor: Supervisor, gen: int, t0: float,
                budget: float) -> None:
        """Poll until the program writes its done token (see `follow`)."""
        o = self.options
        last = t0
        progress, due = 0.0, t0 + budget
        done = f"output_int_register_{o.register_done}"
        while self.value(done) != token:
            if self.value("runtime_state") == 1 and self.value(done) != token:
                problem = supervisor.inspect(self.robot, self)  # a safety stop ends the program first
                if problem is not None:
                    raise Aborted(supervisor.halt(self.robot, *problem))
                fault = supervisor.wait_since(gen, 0.25)  # or the guard's stop, reported through its pipe
                if fault is not None:
                    raise Aborted(fault)
                raise ArmError(self.robot, "the motion program stopped before its end")
            now = time.monotonic()
            if o.speed_scaling == "stretch":  # the controller runs the program slower: so does its deadline
                scale = max(float(self.value("speed_scaling")), 0.0)  # type: ignore[arg-type]
                progress += (now - last) * scale
                if progress < budget:
                    due = now + (budget - progress) / max(scale, 0.05)
            last = now
            self._poll(cancel, supervisor, gen, due + o.motion_margin, "motion did not finish in time")

    def _poll(self, cancel: threading.Event, supervisor: Supervisor, gen: int, deadline: float, what: str) -> None:
        if cancel.wait(POLL):
            raise Cancelled()
        fault = supervisor.since(gen)
        if fault is not None:
            raise Aborted(fault)
        if time.monotonic() > deadline:
            raise ArmError(self.robot, what)

    def wait_stopped(self, timeout: float) -> bool:
        """Wait until RTDE shows every joint slower than `STILL` (then `moving` is False);
        False if the data is lost or stale or `timeout` [s] passes first."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.rtde.lost is None and self.rtde.age() <= self.options.stale_after:
                if float(np.max(np.abs(self.velocities()))) < STILL:
                    self.moving = False
                    return True
            time.sleep(POLL)
        return False

    # -- I/O -----------------------------------------------------------------------------
    def set_output(self, out: DigitalOutput, value: bool, supervisor: Supervisor | None = None) -> None:
        """Set a digital output through RTDE and wait (1 s) until the controller reports it."""
        values = [0] * len(IO_INPUTS)
        k = {"standard": 0, "configurable": 2, "tool": 4}[out.kind]
        values[k], values[k + 1] = 1 << out.index, (1 << out.index) if value else 0
        try:
            self.rtde.send("io", values)
        except RTDEError as e:
            raise ArmError(self.robot, f"cannot set {out.kind}{out.index}: {e}") from None
        deadline = time.monotonic() + 1.0
        while bool(self.digital_output_bits() >> out.bit & 1) != value:
            if supervisor is not None:
                supervisor.check(self.robot)
            if time.monotonic() > deadline:
                raise ArmError(self.robot, f"digital output {out.kind}{out.index} did not become {value}")
            time.sleep(POLL)


__all__ = ["Aborted", "Arm", "ArmError", "ArmUnreachable", "Cancelled", "NotStarted"]
