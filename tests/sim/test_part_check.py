"""Held parts checked along every motion (abilities/sim/part_check.py).

Unit cases move the plate stack's standoff C (20 x 40 x 40 mm block, 4 mm spigots) against
its top plate D (8 mm thick) in the design frame, where the ground truth is the README's
geometry; the end-to-end case forces the stack's impossible sequence ABEDJC (C lowered
through the fastened top plate) through plan, plc and the twin.
"""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import numpy as np
import pytest

import abilities.sim  # noqa: F401  (sets MUJOCO_GL before mujoco is imported)
from abilities.sim.backend import SimBackend
from abilities.sim.part_check import PartCheckOptions, PartGeometry, check_motion, segments
from abilities.sim.services import SimOptions
from fcm.loaders import load_design
from vm.scheduler import RunResult

ROOT = Path(__file__).resolve().parents[2]
STACK = ROOT / "examples" / "plate_stack"
D_POSE = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.054], [0, 0, 0, 1.0]])
"""D in the design frame: its 8 mm plate spans z 0.050 .. 0.058."""


@pytest.fixture(scope="module")
def geo() -> PartGeometry:
    return PartGeometry(load_design(STACK / "design.json"), STACK / "design.json")


def _line(start: tuple[float, float, float], end: tuple[float, float, float], n: int) -> tuple[np.ndarray, np.ndarray]:
    """n poses of a straight translation at identity orientation, 1 s long."""
    poses = np.repeat(np.eye(4)[None], n, axis=0)
    poses[:, :3, 3] = np.linspace(start, end, n)
    return poses, np.linspace(0.0, 1.0, n)


def test_lowering_through_the_plate_is_a_hit_with_its_depth(geo: PartGeometry) -> None:
    # C over its locating hole in D (its 6 mm spigot passes the 6.2 mm hole), from 142 mm above the
    # plate to 158 mm below it: its body (bottom 20 mm below its centre) meets D at centre z 0.078
    poses, times = _line((0.04, 0.0, 0.2), (0.04, 0.0, -0.1), 31)
    hit = check_motion(geo, "C", poses, times, {"D": D_POSE}, None, PartCheckOptions())
    assert hit is not None and (hit.part, hit.other) == ("C", "D")
    assert hit.depth == pytest.approx(0.008, abs=5e-4)  # the plate's thickness
    # at t = (0.2 - 0.078) / 0.3 s = 0.407 s; samples every 1/30 s
    assert 0.40 < hit.after < 0.41 + 1 / 30 and hit.last_free == pytest.approx(hit.after - 1 / 30)


def test_one_long_step_cannot_jump_the_plate(geo: PartGeometry) -> None:
    """Two samples only, 0.3 m apart: neither pose touches D; the swept volume does."""
    poses, times = _line((0.04, 0.0, 0.2), (0.04, 0.0, -0.1), 2)
    hit = check_motion(geo, "C", poses, times, {"D": D_POSE}, None, PartCheckOptions())
    assert hit is not None and hit.other == "D"


def test_passing_beside_or_stopping_above_is_free(geo: PartGeometry) -> None:
    beside, t = _line((0.2, 0.0, 0.2), (0.2, 0.0, -0.1), 31)  # 200 mm to the side of D (120 mm long)
    assert check_motion(geo, "C", beside, t, {"D": D_POSE}, None, PartCheckOptions()) is None
    above, t = _line((0.04, 0.0, 0.2), (0.04, 0.0, 0.084), 31)  # C's spigot tip stops 2 mm above D
    assert check_motion(geo, "C", above, t, {"D": D_POSE}, None, PartCheckOptions()) is None


def test_segments_keep_a_rotation_within_the_deviation() -> None:
    """A quarter turn about z at a fixed position: every kept segment turns by at most
    deviation / radius."""
    n, radius, dev = 200, 0.05, 5e-4
    poses = np.repeat(np.eye(4)[None], n, axis=0)
    for i, a in enumerate(np.linspace(0, np.pi / 2, n)):
        poses[i, :2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
    keep = segments(poses, radius, dev)
    assert keep[0] == 0 and keep[-1] == n - 1
    step = (np.pi / 2) / (n - 1)
    assert all((b - a) * step * radius <= dev + 1e-12 for a, b in itertools.pairwise(keep))
    assert len(keep) - 1 >= (np.pi / 2) * radius / dev  # not fewer segments than the bound needs
    straight, _ = _line((0, 0, 0), (0.3, 0.1, 0.0), 500)
    assert segments(straight, radius, dev, window=1000) == [0, 499]  # a straight move is one exact segment
    assert segments(straight, radius, dev) == [0, 400, 499]  # in windows of 400 samples


def _run(argv: list[str]) -> int:
    import subprocess
    import sys

    return subprocess.run([str(Path(sys.executable).parent / argv[0]), *argv[1:]], cwd=ROOT, capture_output=True,
                          text=True, check=False, timeout=300).returncode


@pytest.fixture(scope="module")
def abedjc(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """ABEDJC planned at the paper's step (it passes there) and compiled: its BOP places D on
    the standoff B alone, then lowers C through D."""
    from planning.cli import main as aaplan

    d = tmp_path_factory.mktemp("abedjc")
    bop, program = d / "bop.json", d / "assembly.pl"
    assert aaplan(["plan", str(STACK / "design.json"), "--cell", str(STACK / "cell.json"), "--tooling",
                   str(STACK / "tooling.json"), "--method", "paper", "--sequence", "ABEDJC", "-o", str(bop)]) == 0
    assert _run(["plc", str(bop), "-o", str(program)]) == 0
    return program


def _twin_run(program: Path, options: SimOptions) -> tuple[RunResult, SimBackend]:
    from abilities.motion_planner import MotionPlanner
    from abilities.sim.context import load_context, planner_options
    from pl_lang.loader import load_file
    from vm.machine import Machine
    from vm.run import build

    ctx = load_context({"program": str(program)})
    backend = SimBackend(ctx, MotionPlanner(ctx.cell, planner_options({}, ctx)), options=options)
    return Machine(build(load_file(program)), backend).run(), backend


def test_forced_abedjc_fails_where_c_goes_through_d(abedjc: Path) -> None:
    """With the held-part check alone (the support settle and the insertion physics off), the
    step that places C fails, naming D and the depth."""
    result, backend = _twin_run(abedjc, SimOptions(check_support=False, check_insertion=False))
    assert result.status == "failed"
    failed = [s for s in result.steps if s.status == "failed"]
    assert len(failed) == 1 and failed[0].name.endswith("place C")
    assert "part 'C' held by robot 'ur_right' penetrates part 'D'" in (failed[0].error or "")
    found = backend.failure()
    assert found is not None
    failure = found[0]
    assert failure["kind"] == "PartCollision" and [list(p) for p in failure["pairs"]] == [["C", "D"]]
    depth = re.search(r"by ([0-9.]+) mm", failure["message"])
    assert depth is not None and float(depth.group(1)) == pytest.approx(8.0, abs=0.5)  # D is 8 mm thick


def test_forced_abedjc_with_insertion_physics_jams_c_on_d(abedjc: Path) -> None:
    """With the insertion physics (the support settle off), C's final approach jams: its lower
    spigot passes D's 6.2 mm hole and its body (40 mm + two 4 mm spigots) lands on D's top
    face, 40 + 8 = 48 mm above where its body's bottom belongs (on A)."""
    result, _ = _twin_run(abedjc, SimOptions(check_support=False))
    failed = [s for s in result.steps if s.status == "failed"]
    assert len(failed) == 1 and failed[0].name.endswith("place C")
    m = re.search(r"part 'C' held by robot 'ur_right' jammed on 'D': it went [0-9.]+ of the [0-9.]+ mm to its assembled "
                  r"pose \(([0-9.]+) mm short", failed[0].error or "")
    assert m is not None, failed[0].error
    assert float(m.group(1)) == pytest.approx(48.0, abs=0.5)


def test_forced_abedjc_with_all_checks_fails_earlier_at_d_on_one_standoff(abedjc: Path) -> None:
    """With every check, the run stops before C: D let go on the standoff B alone (its centre
    of mass 40 mm beside B's 20 mm footprint) tips in the settle."""
    result, _ = _twin_run(abedjc, SimOptions())
    failed = [s for s in result.steps if s.status == "failed"]
    assert result.status == "failed" and len(failed) == 1 and failed[0].name.endswith("place D")
    assert "part 'D' is unsupported" in (failed[0].error or "")


def test_vectorised_fk_is_the_planners() -> None:
    from abilities.motion_planner.kinematics import dh_fk
    from abilities.sim.part_check import dh_fk_many

    q = np.random.default_rng(7).uniform(-np.pi, np.pi, (20, 6))
    np.testing.assert_allclose(dh_fk_many(q), np.stack([dh_fk(v) for v in q]), atol=1e-12)
