"""`--backend-option checks=all|kinematic` of the sim backend."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from sim_fixtures import CELL, DESIGN

from abilities.sim.backend import create_backend
from abilities.sim.context import SimSetupError


def test_kinematic_turns_the_new_checks_off() -> None:
    on = create_backend({"cell": str(CELL), "design": str(DESIGN)}).services.options
    off = create_backend({"cell": str(CELL), "design": str(DESIGN), "checks": "kinematic"}).services.options
    assert on.check_parts and on.check_support and on.check_width
    assert not (off.check_parts or off.check_support or off.check_width)
    assert off.check_motion  # the robot-robot check stays


@pytest.mark.parametrize(("option", "expected"), [("checks=physics", "expected 'all' or 'kinematic'"),
                                                 ("insertion=soft", "expected 'physics' or 'kinematic'")])
def test_a_bad_value_is_one_line_and_exit_2(tmp_path: Path, option: str, expected: str) -> None:
    key, value = option.split("=")
    with pytest.raises(SimSetupError, match=f"{option}: {expected}"):
        create_backend({"cell": str(CELL), "design": str(DESIGN), key: value})
    program = tmp_path / "p.pl"
    program.write_text('program "p" {\n    step "s" { print("x") }\n}\n')
    done = subprocess.run([str(Path(sys.executable).parent / "plvm"), str(program), "--backend", "sim",
                           "--backend-option", f"cell={CELL}", "--backend-option", f"design={DESIGN}",
                           "--backend-option", option], capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip().count("\n") == 0 and option in done.stderr
