"""How long a lost controller takes to be noticed while the plvm process is busy, with the
watchdog as a thread of that process (`watchdog=thread`) or in a child process of its own
(`watchdog=process`, `abilities.ur.guard`).

    python bench/ur_watchdog.py [--runs N] [--json]

Per load and watchdog: an emulator on a random loopback address, a `ur` backend connected to
it (RTDE 500 Hz, `stale_after` 50 ms, `reconnect_timeout=0`), then the main thread starts the
load and a separate process SIGKILLs the emulator 0.3 s into it, printing its
`time.monotonic()`. Detection = the backend's first fault's time minus the kill's (one
monotonic clock per machine) [ms]. Loads: none (sleep), a pure-Python loop (the interpreter
switches threads every 5 ms), and C calls that hold the interpreter lock: a python-fcl BVH
build of an 82 k-triangle sphere (what the twin does when it builds a collision world) and a
regular expression that backtracks for seconds. A run whose first fault came before the kill
(a false alarm: the emulator paused for more than 50 ms) is run again and counted. Goal:
detection <= 100 ms.
"""

from __future__ import annotations

import argparse
import json
import random
import re
import select
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]
sys.path.insert(0, str(ROOT))

KILL_AFTER = 0.3
"""[s] into the load the emulator is killed."""


def loads() -> dict[str, Callable[[], None]]:
    import fcl
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=6)

    def bvh() -> None:
        for _ in range(2):
            m = fcl.BVHModel()
            m.beginModel(len(sphere.faces), len(sphere.vertices))
            m.addSubModel(sphere.vertices, sphere.faces)
            m.endModel()

    def python_loop() -> None:
        deadline = time.monotonic() + 1.5
        while time.monotonic() < deadline:
            sum(range(1000))

    return {"sleep": lambda: time.sleep(1.5), "python_loop": python_loop, "fcl_bvh_build": bvh,
            "regex_backtracking": lambda: re.match(r"(a+)+b", "a" * 24) and None}


def run_once(load: Callable[[], None], watchdog: str) -> float | str | None:
    """Detection [ms]; "false alarm" when the first fault came before the kill (an emulator
    paused for more than 50 ms on this loaded machine); None when nothing was detected."""
    from abilities.ur.backend import create_backend

    host = f"127.{random.randint(64, 127)}.{random.randint(0, 255)}.{random.randint(2, 254)}"
    emu = subprocess.Popen([sys.executable, "-m", "abilities.ur.emulator", "--host", host, "--robot", "ur_left"],
                           cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    assert emu.stdout is not None
    try:
        if not select.select([emu.stdout], [], [], 30)[0] or not emu.stdout.readline().startswith("ur emulator"):
            return None
        b = create_backend({"hosts": f"ur_left@{host}", "watchdog": watchdog, "reconnect_timeout": "0"})
        try:
            killer = subprocess.Popen([sys.executable, "-c", "import os, sys, time; time.sleep(float(sys.argv[2])); "
                                       "t = time.monotonic(); os.kill(int(sys.argv[1]), 9); print(t)",
                                       str(emu.pid), str(KILL_AFTER)], stdout=subprocess.PIPE, text=True)
            load()
            killed = float(killer.communicate(timeout=30)[0])
            deadline = time.monotonic() + 5.0
            while not b.supervisor.faults and time.monotonic() < deadline:
                time.sleep(0.01)
            if "-v" in sys.argv and b.supervisor.faults:
                print("   ", b.supervisor.faults[0].kind, b.supervisor.faults[0].cause[:60], file=sys.stderr)
            if not b.supervisor.faults:
                return None
            at = b.supervisor.faults[0].at
            return "false alarm" if at < killed else (at - killed) * 1000
        finally:
            b.close()
    finally:
        emu.kill()
        emu.wait()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("-v", action="store_true", help="print each first fault")
    args = ap.parse_args()
    rows = []
    for name, load in loads().items():
        for watchdog in ("thread", "process"):
            times: list[float | None] = []
            alarms = 0
            while len(times) < args.runs and alarms < 3 * args.runs:
                t = run_once(load, watchdog)
                if t == "false alarm":  # the run says nothing about detection: again
                    alarms += 1
                else:
                    times.append(None if t is None else float(t))
            ok = [t for t in times if t is not None]
            rows.append({"load": name, "watchdog": watchdog, "runs": len(times), "false_alarms": alarms,
                         "detected": len(ok),
                         "median_ms": sorted(ok)[len(ok) // 2] if ok else None, "max_ms": max(ok) if ok else None})
            r = rows[-1]
            if not args.json:
                print(f"{name:20s} {watchdog:8s} detected {r['detected']}/{r['runs']}  median "
                      f"{r['median_ms'] or float('nan'):8.1f} ms  max {r['max_ms'] or float('nan'):8.1f} ms  "
                      f"(false alarms {alarms})", flush=True)
    if args.json:
        print(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
