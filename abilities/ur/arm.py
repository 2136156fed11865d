"""One UR arm as the `ur` backend reaches it: ur_rtde's `RTDEReceiveInterface` (state),
`RTDEIOInterface` (digital outputs) and `DashboardClient` (robot mode, power), URScript
programs over the script port 30003 (motion), and the Robotiq socket (gripper).

Note: ur_rtde's Python calls hold the GIL while they block (their constructors wait for the
controller), so an emulator serving them must run in another process.
"""

from __future__ import annotations

import itertools
import socket
import threading
import time
from collections.abc import Callable

import numpy as np

from abilities.ur.config import DigitalOutput, UrOptions
from abilities.ur.robotiq import RobotiqGripper
from abilities.ur.urscript import stop_program, trajectory_program

SCRIPT_PORT = 30003
RUNNING, NORMAL = 7, 1
"""RTDE robot_mode RUNNING and safety_mode NORMAL."""
POLL = 0.004
"""[s] between state reads while a motion runs."""


class ArmError(RuntimeError):
    """The arm refused or failed: `robot` and what happened."""

    def __init__(self, robot: str, message: str) -> None:
        super().__init__(f"robot '{robot}': {message}")
        self.robot = robot


class ArmUnreachable(ArmError, ConnectionError):
    """The controller at the arm's address cannot be reached (an OSError: plvm exits 2)."""


class Cancelled(Exception):
    """The motion was cancelled (its branch was); the arm was stopped."""


_tokens = itertools.count(int(time.time()) % 100_000 * 1000 + 1)


class Arm:
    """The connections to robot `robot` at `host` (opened in the constructor)."""

    def __init__(self, robot: str, host: str, options: UrOptions) -> None:
        import dashboard_client
        import rtde_io
        import rtde_receive

        self.robot, self.host, self.options = robot, host, options
        self.script_lock = threading.Lock()
        variables = ["timestamp", "actual_q", "actual_qd", "actual_TCP_pose", "robot_mode", "safety_mode",
                     "runtime_state", "actual_digital_output_bits",
                     f"output_int_register_{options.register_started}", f"output_int_register_{options.register_done}"]
        self.gripper = RobotiqGripper(host)
        self._open: list[Callable[[], object]] = [self.gripper.close]
        try:
            self.dashboard = dashboard_client.DashboardClient(host)
            self.dashboard.connect()
            self._open.append(self.dashboard.disconnect)
            if not self.dashboard.isInRemoteControl():
                raise ArmUnreachable(robot, f"the controller at {host} is not in remote control mode: switch it to "
                                            "Remote Control on the teach pendant (it refuses programs otherwise)")
            if options.power_on:
                self._power_on()
            self.receive = rtde_receive.RTDEReceiveInterface(host, options.rtde_frequency, variables)
            self._open.append(self.receive.disconnect)
            self.io = rtde_io.RTDEIOInterface(host)
            self._open.append(self.io.disconnect)
        except RuntimeError as e:
            self.close()
            if isinstance(e, ArmError):
                raise
            raise ArmUnreachable(robot, f"cannot connect to the controller at {host}: {e}") from None

    def _power_on(self, timeout: float = 30.0) -> None:
        """Dashboard `power on`, wait for IDLE, `brake release`, wait for RUNNING (bounded)."""
        for command, want in ((self.dashboard.powerOn, ("IDLE", "RUNNING")), (self.dashboard.brakeRelease, ("RUNNING",))):
            command()
            deadline = time.monotonic() + timeout
            while not self.dashboard.robotmode().endswith(want):
                if time.monotonic() > deadline:
                    raise ArmError(self.robot, f"power on: {self.dashboard.robotmode()} after {timeout} s (want {want[0]})")
                time.sleep(0.1)

    def close(self) -> None:
        """Disconnect every interface that was opened (most recent first)."""
        while self._open:
            try:
                self._open.pop()()
            except RuntimeError:
                pass

    # -- state ---------------------------------------------------------------------------
    def joints(self) -> np.ndarray:
        """Actual joint positions [rad]."""
        return np.asarray(self.receive.getActualQ(), dtype=float)

    def tcp_pose(self) -> list[float]:
        """actual_TCP_pose: `[x, y, z, rx, ry, rz]` in the Base frame [m, rad]."""
        return list(self.receive.getActualTCPPose())

    def check_ready(self) -> None:
        """Raise `ArmError` unless the arm is RUNNING in NORMAL safety mode."""
        mode, safety = self.receive.getRobotMode(), self.receive.getSafetyMode()
        if mode != RUNNING or safety != NORMAL:
            raise ArmError(self.robot, f"not ready: robot_mode {mode} (want {RUNNING} RUNNING), "
                                       f"safety_mode {safety} (want {NORMAL} NORMAL); dashboard: "
                                       f"{self.dashboard.robotmode()}, {self.dashboard.safetystatus()}")

    # -- programs ------------------------------------------------------------------------
    def send_script(self, program: str) -> None:
        """Send URScript text to the script port (a new program replaces the running one)."""
        with self.script_lock:
            try:
                with socket.create_connection((self.host, SCRIPT_PORT), timeout=2.0) as s:
                    s.sendall(program.encode())
            except OSError as e:
                raise ArmError(self.robot, f"cannot send a program to {self.host}:{SCRIPT_PORT}: {e}") from None

    def follow(self, times: np.ndarray, positions: np.ndarray, cancel: threading.Event) -> None:
        """Run the trajectory and return once the arm reached its last sample; raises
        `ArmError` (not ready, did not start, stopped early, off target, timeout) or
        `Cancelled` (after stopping the arm)."""
        o = self.options
        self.check_ready()
        gap = float(np.max(np.abs(self.joints() - positions[0])))
        if gap > o.start_tolerance:
            raise ArmError(self.robot, f"trajectory starts {gap:.4f} rad from the arm's joints "
                                       f"{np.round(self.joints(), 4).tolist()} (tolerance {o.start_tolerance} rad)")
        token = next(_tokens)
        self.send_script(trajectory_program(f"aa_move_{token}", times, positions, token, servo_dt=o.servo_dt,
                                            lookahead=o.lookahead, gain=o.gain, settle=o.settle_time,
                                            register_started=o.register_started, register_done=o.register_done))
        t0 = time.monotonic()
        deadline = t0 + float(times[-1] - times[0]) + o.settle_time + o.motion_margin
        r = self.receive
        while r.getOutputIntRegister(o.register_started) != token:
            self._poll(cancel, t0 + o.start_timeout, "did not start the motion program (is it in remote control?)")
        while r.getOutputIntRegister(o.register_done) != token:
            if r.getRuntimeState() == 1 and r.getOutputIntRegister(o.register_done) != token:
                raise ArmError(self.robot, "the motion program stopped before its end")
            self._poll(cancel, deadline, "motion did not finish in time")
        gap = float(np.max(np.abs(self.joints() - positions[-1])))
        if gap > o.end_tolerance:
            raise ArmError(self.robot, f"motion ended {gap:.4f} rad from the trajectory's end (tolerance {o.end_tolerance} rad)")

    def _poll(self, cancel: threading.Event, deadline: float, what: str) -> None:
        if cancel.wait(POLL):
            self.send_script(stop_program())
            raise Cancelled()
        if time.monotonic() > deadline:
            self.send_script(stop_program())
            raise ArmError(self.robot, what)
        mode, safety = self.receive.getRobotMode(), self.receive.getSafetyMode()
        if mode != RUNNING or safety != NORMAL:
            raise ArmError(self.robot, f"stopped during the motion: robot_mode {mode}, safety_mode {safety}")

    # -- I/O -----------------------------------------------------------------------------
    def set_output(self, out: DigitalOutput, value: bool) -> None:
        """Set a digital output through RTDE and wait (1 s) until the controller reports it."""
        setter = {"tool": self.io.setToolDigitalOut, "standard": self.io.setStandardDigitalOut,
                  "configurable": self.io.setConfigurableDigitalOut}[out.kind]
        setter(out.index, value)
        deadline = time.monotonic() + 1.0
        while bool(self.receive.getActualDigitalOutputBits() >> out.bit & 1) != value:
            if time.monotonic() > deadline:
                raise ArmError(self.robot, f"digital output {out.kind}{out.index} did not become {value}")
            time.sleep(POLL)
