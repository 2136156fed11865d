"""A lost controller: the watchdog process (`abilities.ur.guard`) stops every arm while this
process cannot run, and an arm lost while no arm moves is reconnected (`abilities.ur.reconnect`)
once its emulator is restarted, only where it stood. The emulators are real processes on
loopback, killed with SIGKILL and started again."""

from __future__ import annotations

import ctypes
import itertools
import os
import subprocess
import sys
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
from ur_fixtures import STALE, Arms, EmulatorProcess, hosts_option, ready, spawn_emulator, wait_for

from abilities.ur.backend import UrBackend, create_backend
from abilities.ur.fault import inject
from abilities.ur.safety import CellHalted
from vm.backend import AbilityCall

_ids = itertools.count(1)


@pytest.fixture
def backends() -> Iterator[list[UrBackend]]:
    made: list[UrBackend] = []
    yield made
    for b in made:
        b.close()


def connect(made: list[UrBackend], emus: dict[str, EmulatorProcess], **options: str) -> UrBackend:
    b = create_backend({"hosts": hosts_option(emus), "rtde_frequency": "125", "stale_after": STALE.split("=")[1],
                        **options})
    made.append(b)
    return b


def start(b: UrBackend, name: str, **args: Any) -> int:
    cid = next(_ids)
    b.start(AbilityCall(cid, name, "robot_controller", args))
    return cid


def call(b: UrBackend, name: str, **args: Any) -> Any:
    cid = start(b, name, **args)
    c = b.wait_next()
    assert c.call_id == cid
    if c.error is not None:
        raise c.error
    return c.value


def nudge(b: UrBackend, robot: str, delta: float) -> None:
    """Move `robot`'s first joint by `delta` [rad] (time-parametrized at the UR5e's limits)."""
    q = b.arms[robot].last_joints()
    call(b, "execute_trajectory", robot=robot, trajectory=[q.tolist(), (q + np.array([delta, 0, 0, 0, 0, 0])).tolist()])


def start_moving(b: UrBackend, robot: str, delta: float, seconds: float) -> int:
    """Start `robot`'s first joint moving by `delta` [rad] over `seconds` [s] and wait until it
    is under way (0.02 rad); returns the call id."""
    arm = b.arms[robot]
    q = arm.joints()
    cid = start(b, "execute_trajectory", robot=robot, trajectory={"times": [0.0, seconds], "positions": [
        q.tolist(), (q + np.array([delta, 0, 0, 0, 0, 0])).tolist()]})
    assert wait_for(lambda: arm.joints()[0] > q[0] + 0.02)  # under way
    return cid


def wait(b: UrBackend, what: Any, timeout: float = 30.0) -> bool:
    """Wait on the supervisor's condition until `what()` holds."""
    with b.supervisor.changed:
        return bool(b.supervisor.changed.wait_for(what, timeout=timeout))


def restart(emus: dict[str, EmulatorProcess], robot: str, q: np.ndarray) -> None:
    """Start `robot`'s emulator again on its address, the arm at joints `q` [rad]."""
    emus[robot] = spawn_emulator(robot, emus[robot].host, "--joints=" + ",".join(f"{v:.9f}" for v in q))
    ready(emus[robot])


HELPER = """
import os, sys, time
from abilities.ur.fault import inject
os.kill(int(sys.argv[1]), 9)
deadline = time.monotonic() + 5.0
while max(abs(v) for v in inject(sys.argv[2], 'state')['qd']) > 0 and time.monotonic() < deadline:
    time.sleep(0.01)
still = max(abs(v) for v in inject(sys.argv[2], 'state')['qd']) == 0
os.write(int(sys.argv[3]), b'stopped' if still else b'moving')
"""
"""Kills ur_left, waits until ur_right stands (at most 5 s), writes what it found to the pipe."""


def test_the_guard_stops_every_arm_while_this_process_holds_the_interpreter(arms: Arms,
                                                                          backends: list[UrBackend]) -> None:
    """This process blocks in a C call that keeps the interpreter lock (libc `read` through
    ctypes.PyDLL) while ur_left is killed: no thread here can run, yet ur_right, moving, is
    stopped by the watchdog process. A helper process kills ur_left, waits (at most 5 s) for
    ur_right to stand, and only then writes to the pipe the call is blocked on."""
    emus = arms()
    b = connect(backends, emus)
    cid = start_moving(b, "ur_right", 0.8, 8.0)
    r, w = os.pipe()
    helper = subprocess.Popen([sys.executable, "-c", HELPER, str(emus["ur_left"].process.pid), emus["ur_right"].host,
                               str(w)], pass_fds=(w,), env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    os.close(w)
    libc = ctypes.PyDLL(None)  # PyDLL: the interpreter lock is held during the call
    buf = ctypes.create_string_buffer(16)
    n = libc.read(r, buf, 16)
    os.close(r)
    helper.wait(10)
    assert buf.raw[:n] == b"stopped"
    done = b.wait_next()
    assert done.call_id == cid and isinstance(done.error, CellHalted) and "ur_left" in str(done.error)
    assert b.supervisor.faults[0].robot == "ur_left" and b.supervisor.faults[0].kind in ("lost", "stale")


def test_an_arm_lost_while_no_arm_moves_is_reconnected_and_the_run_goes_on(arms: Arms,
                                                                          backends: list[UrBackend]) -> None:
    emus = arms()
    b = connect(backends, emus)
    nudge(b, "ur_left", 0.1)
    q = b.arms["ur_left"].joints()
    emus["ur_left"].process.kill()
    assert wait(b, lambda: "ur_left" in b.supervisor.reconnecting)  # the cell pauses
    assert b.supervisor.fault is None and b.supervisor.faults[0].kind in ("lost", "stale")
    assert not b.supervisor.faults[0].latched and "reconnecting" in b.supervisor.faults[0].cause
    q_right = b.arms["ur_right"].joints()
    pending = start(b, "execute_trajectory", robot="ur_right", trajectory=[q_right.tolist(), (q_right + 0.05).tolist()])
    restart(emus, "ur_left", q)  # the controller is back, the arm where it stood
    assert wait(b, lambda: b.supervisor.reconnects or b.supervisor.fault is not None)
    assert b.supervisor.fault is None, b.supervisor.fault
    done = b.wait_next()
    assert done.call_id == pending and done.error is None  # the call waited, and ran once ur_left was back
    np.testing.assert_allclose(b.arms["ur_right"].joints(), q_right + 0.05, atol=0.01)
    nudge(b, "ur_left", -0.1)  # the reconnected arm moves again
    np.testing.assert_allclose(inject(emus["ur_left"].host, "state")["q"], q - [0.1, 0, 0, 0, 0, 0], atol=0.01)
    (rec,) = b.kpis()["reconnects"]
    assert rec["robot"] == "ur_left" and float(rec["deviation"]) < 1e-6 and int(rec["attempts"]) >= 1


def test_a_reconnected_arm_that_moved_meanwhile_is_not_trusted(arms: Arms, backends: list[UrBackend]) -> None:
    emus = arms()
    b = connect(backends, emus)
    q = b.arms["ur_left"].joints()
    emus["ur_left"].process.kill()
    assert wait(b, lambda: "ur_left" in b.supervisor.reconnecting)
    restart(emus, "ur_left", q + np.array([0.05, 0, 0, 0, 0, 0]))  # moved by hand while out of sight
    assert wait(b, lambda: b.supervisor.fault is not None)
    assert "moved while out of sight" in b.supervisor.fault.cause and not b.supervisor.reconnects
    with pytest.raises(CellHalted, match=r"0\.0500 rad from where it was lost"):
        nudge(b, "ur_right", 0.05)


def test_an_arm_lost_while_an_arm_moves_is_not_reconnected(arms: Arms, backends: list[UrBackend]) -> None:
    emus = arms()
    b = connect(backends, emus)
    cid = start_moving(b, "ur_right", 0.3, 3.0)
    q_left = b.arms["ur_left"].joints()
    emus["ur_left"].process.kill()
    done = b.wait_next()
    assert done.call_id == cid and isinstance(done.error, CellHalted)
    assert b.supervisor.fault is not None and b.supervisor.fault.robot == "ur_left" and b.supervisor.fault.latched
    restart(emus, "ur_left", q_left)
    assert not b.supervisor.reconnecting and not b.supervisor.reconnects
    with pytest.raises(CellHalted, match="ur_left"):
        nudge(b, "ur_left", 0.05)


def test_reconnect_gives_up_after_reconnect_timeout(arms: Arms, backends: list[UrBackend]) -> None:
    emus = arms()
    b = connect(backends, emus, reconnect_timeout="1")
    emus["ur_left"].process.kill()  # and not started again
    assert wait(b, lambda: b.supervisor.fault is not None)
    assert "not back within reconnect_timeout 1.0 s" in b.supervisor.fault.cause and b.supervisor.fault.latched
    with pytest.raises(CellHalted, match="not back within"):
        nudge(b, "ur_right", 0.05)


def test_the_dashboard_connection_is_opened_again_when_the_server_drops_it(arms: Arms) -> None:
    from abilities.ur.dashboard import DashboardClient

    d = DashboardClient(arms()["ur_left"].host)
    try:
        assert d.command("quit") == "Disconnected"  # the server closes the connection
        assert d.robotmode() == "Robotmode: RUNNING" and d.reconnects == 1
    finally:
        d.close()


DRIVER = """
import sys, numpy as np
from abilities.ur.backend import create_backend
from vm.backend import AbilityCall
b = create_backend({"hosts": sys.argv[1], "rtde_frequency": "125", "stale_after": "0.5"})
q = b.arms["ur_left"].joints()
b.start(AbilityCall(1, "execute_trajectory", "robot_controller", {"robot": "ur_left", "trajectory": {
    "times": [0.0, 8.0], "positions": [q.tolist(), (q + np.array([0.8, 0, 0, 0, 0, 0])).tolist()]}}))
print("started", flush=True)
b.wait_next()
"""
"""A plvm stand-in: a backend on the arms that starts an 8 s motion of ur_left."""


def test_killing_the_plvm_process_stops_every_arm(arms: Arms) -> None:
    """The watchdog process outlives a killed plvm (SIGKILL: no handler runs) and stops
    every arm when its pipe from plvm ends without a `quit`."""
    emus = arms()
    driver = subprocess.Popen([sys.executable, "-c", DRIVER, hosts_option(emus)], stdout=subprocess.PIPE, text=True,
                              env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    try:
        assert driver.stdout is not None and driver.stdout.readline().strip() == "started"
        left = emus["ur_left"].host
        assert wait_for(lambda: max(abs(v) for v in inject(left, "state")["qd"]) > 0.05, timeout=30)
        driver.kill()
        q_kill = inject(left, "state")["q"][0]
        driver.wait(10)
        assert wait_for(lambda: max(abs(v) for v in inject(left, "state")["qd"]) == 0, timeout=5), inject(left, "state")
        q_end = inject(left, "state")["q"][0]
        assert q_end < min(q_kill + 0.1, 0.79), (q_kill, q_end)  # stopped soon after, short of the end (0.8 rad)
    finally:
        if driver.poll() is None:
            driver.kill()
