"""Physics at insertions (abilities/sim/insertion.py, approach.py).

Unit cases: a round peg lowered into a through hole of a 10 mm plate. Both are 64-sided prisms
(manifold3d), the hole's radius 5.2 mm to its corners, the peg's 5.0 mm: the radial clearance
is at least 5.2 cos(pi/64) - 5.0 = 0.194 mm (the hole's flats against the peg's corners). The
ground truth is that geometry: an offset within the clearance goes home; one beyond it, or a
peg wider than the hole, stops with its flat end on the plate's top face, i.e. the plate's
thickness (10 mm) short of the pose where its end is flush with the plate's bottom.
End to end: the paper's v2 and v1 with the insertion physics on (the default).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import trimesh
from sim_fixtures import CELL, DESIGN, EXAMPLE, TOOLING

import abilities.sim.services as services_module
from abilities.sim.approach import ApproachOptions, approach_axis
from abilities.sim.backend import create_backend
from abilities.sim.context import SimSetupError
from abilities.sim.errors import InsertionFailed
from abilities.sim.insertion import Insertion, InsertionOptions, Solid, simulate
from vm.error_codes import ability_error_code

PLATE_T, HOLE_R, PEG_R, PEG_L, SECTIONS = 0.010, 0.0052, 0.005, 0.030, 64
CLEARANCE = HOLE_R * math.cos(math.pi / SECTIONS) - PEG_R
DOWN = np.array([0.0, 0.0, -1.0])


def _plate() -> trimesh.Trimesh:
    """60 x 60 x 10 mm, top face at z = +5 mm, hole along z at the origin."""
    return trimesh.creation.box(extents=(0.06, 0.06, PLATE_T)).difference(
        trimesh.creation.cylinder(radius=HOLE_R, height=3 * PLATE_T, sections=SECTIONS))


def _peg(radius: float) -> trimesh.Trimesh:
    return trimesh.creation.cylinder(radius=radius, height=PEG_L, sections=SECTIONS)


def _insert(radius: float = PEG_R, offset: float = 0.0, approach: float = 0.06) -> Insertion:
    """The peg lowered `approach` [m] at 0.1 m/s onto the target where its end is flush with
    the plate's bottom, the commanded path `offset` [m] off the hole's axis along x."""
    target = np.eye(4)
    target[2, 3] = PEG_L / 2 - PLATE_T / 2
    n = 200
    poses = np.repeat(target[None], n, axis=0)
    poses[:, 0, 3] += offset
    poses[:, 2, 3] = np.linspace(target[2, 3] + approach, target[2, 3], n)
    times = np.linspace(0.0, approach / 0.1, n)
    return simulate("peg", Solid(_peg(radius), np.eye(4)), poses, times, target, DOWN,
                    {"plate": Solid(_plate(), np.eye(4))}, {}, 5e-4, InsertionOptions())


def test_the_clearance_is_what_the_geometry_says() -> None:
    assert 0.19e-3 < CLEARANCE < 0.2e-3


def test_a_clearance_fit_goes_home() -> None:
    r = _insert()
    assert r.reached and not r.limited and r.error < 1e-4
    assert r.depth == pytest.approx(0.06, abs=1e-4) and r.needed == pytest.approx(0.06, abs=1e-9)


def test_an_offset_within_the_clearance_goes_home() -> None:
    r = _insert(offset=0.5 * CLEARANCE)
    assert r.reached and r.force < 1.0


@pytest.mark.parametrize("offset", [0.3e-3, 1.0e-3])
def test_an_offset_beyond_the_clearance_jams_on_the_top_face(offset: float) -> None:
    r = _insert(offset=offset)
    assert not r.reached and r.contacts == ("plate",)
    assert r.needed - r.depth == pytest.approx(PLATE_T, abs=3e-4)  # its end on the top face
    assert r.limited and r.force >= InsertionOptions().max_force  # the robot pressed until the force limit
    assert r.stop < 0.6  # it stopped following the robot before the end of the move (0.6 s)


def test_a_jam_is_an_error_with_its_code_and_pairs() -> None:
    err = InsertionFailed("ur_right", _insert(offset=1e-3), 12.5, InsertionOptions().max_force)
    code, data = ability_error_code(err)
    assert code == "jammed" and data["pairs"] == [["peg", "plate"]] and data["robot"] == "ur_right"
    assert re.match(r"part 'peg' held by robot 'ur_right' jammed on 'plate': it went [0-9.]+ of the 60.0 mm to its "
                    r"assembled pose \((9\.[7-9]|10\.[0-3]) mm short, .* contact force [0-9]+ N \(over the allowed 50 N\); "
                    r"the robot stopped at t = 12.500 s", str(err)), str(err)


def test_an_oversized_peg_jams() -> None:
    r = _insert(radius=HOLE_R + 2e-4)
    assert not r.reached and r.contacts == ("plate",)
    assert r.needed - r.depth == pytest.approx(PLATE_T, abs=3e-4)


def test_pressing_past_the_seat_is_over_the_force_limit() -> None:
    """A 20 mm cube lowered onto a plate, its target resting on the plate's top face, the
    robot commanded 3 mm past it: the compliant tool (20 kN/m along the axis) would press
    60 N; the part is home but the robot stops at the 50 N limit (2.5 mm past)."""
    o = InsertionOptions()
    block = trimesh.creation.box(extents=(0.02, 0.02, 0.02))
    target = np.eye(4)
    target[2, 3] = PLATE_T / 2 + 0.01  # resting on the top face (z = 5 mm)
    n = 200
    poses = np.repeat(target[None], n, axis=0)
    poses[:, 2, 3] = np.linspace(target[2, 3] + 0.03, target[2, 3] - 0.003, n)
    plate = trimesh.creation.box(extents=(0.06, 0.06, PLATE_T))
    r = simulate("block", Solid(block, np.eye(4)), poses, np.linspace(0.0, 0.33, n), target, DOWN,
                 {"plate": Solid(plate, np.eye(4))}, {}, 5e-4, o)
    assert r.reached and r.limited and r.contacts == ("plate",)
    assert o.max_force <= r.force < 0.003 * o.stiffness  # at the limit, short of what 3 mm would press
    err = InsertionFailed("ur_right", r, 1.0, o.max_force)
    assert err.code == "force_limit" and "reached its assembled pose but pressed 'plate' too hard" in str(err)


def test_a_final_approach_is_straight_along_the_axis_to_the_target() -> None:
    target = np.eye(4)
    line = np.repeat(target[None], 50, axis=0)
    line[:, 2, 3] = np.linspace(0.06, 0.0, 50)
    o = ApproachOptions()
    assert approach_axis(line, target, [DOWN, -DOWN], 0.035, o) is not None
    assert approach_axis(line, target, [np.array([1.0, 0, 0])], 0.035, o) is None  # not along the joint's axis
    far = line.copy()
    far[:, 0, 3] += 0.02  # ends 20 mm beside the target
    assert approach_axis(far, target, [DOWN], 0.035, o) is None
    off = line.copy()
    off[:, 0, 3] += 0.002  # 2 mm beside it: still the approach (and it jams)
    assert approach_axis(off, target, [DOWN], 0.035, o) is not None
    bent = line.copy()
    bent[25:, 1, 3] += 0.003  # a kink: not one straight move
    assert approach_axis(bent, target, [DOWN], 0.035, o) is None


def test_the_option_and_its_bad_value() -> None:
    opts = {"cell": str(CELL), "design": str(DESIGN)}
    assert create_backend(opts).services.options.check_insertion  # on by default
    assert not create_backend(opts | {"insertion": "kinematic"}).services.options.check_insertion
    assert not create_backend(opts | {"checks": "kinematic"}).services.options.check_insertion
    with pytest.raises(SimSetupError, match=r"insertion=soft: expected 'physics' or 'kinematic'"):
        create_backend(opts | {"insertion": "soft"})


def _paper(design: str, tmp: Path, *extra: str) -> Path:
    from compiler.cli import main as plc
    from planning.cli import main as aaplan

    bop, program = tmp / "bop.json", tmp / "assembly.pl"
    assert aaplan(["plan", str(EXAMPLE / design), "--cell", str(CELL), "--tooling", str(TOOLING), "-o", str(bop), *extra]) == 0
    assert plc([str(bop), "-o", str(program)]) == 0
    return program


def _run(program: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[object, object, list[Insertion]]:
    from pl_lang.loader import load_file
    from vm.machine import Machine
    from vm.run import build

    seen: list[Insertion] = []
    real = services_module.final_approach_check

    def spy(*a: object) -> Insertion | None:
        out = real(*a)  # type: ignore[arg-type]
        if out is not None:
            seen.append(out)
        return out

    monkeypatch.setattr(services_module, "final_approach_check", spy)
    backend = create_backend({"program": str(program)})
    return Machine(build(load_file(program)), backend).run(), backend, seen


def test_the_papers_v2_completes_with_its_insertions_simulated(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    result, backend, seen = _run(_paper("design_v2.json", tmp_path), monkeypatch)
    assert result.status == "completed"  # type: ignore[attr-defined]
    assert sorted(i.part for i in seen) == ["A", "B", "C"] and all(i.reached for i in seen)
    ctx = backend.ctx  # type: ignore[attr-defined]
    for pid, pose in backend.part_poses().items():  # type: ignore[attr-defined]
        dist, angle = pose.distance(ctx.part_assembly_pose(pid))
        assert dist <= 1e-3 and angle <= math.radians(1.0), pid


def test_the_papers_v1_still_fails_at_the_screw(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    result, _, seen = _run(_paper("design_v1.json", tmp_path, "--no-reachability"), monkeypatch)
    failed = [s for s in result.steps if s.status == "failed"]  # type: ignore[attr-defined]
    assert [s.name for s in failed] == ["op10 fasten s_ab1"]
    assert seen and all(i.reached for i in seen)
