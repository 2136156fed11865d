"""`--backend-option` keys are declared per backend (vm/backend_options.py): an unknown key is
bad input (exit 2) with the known keys and a did-you-mean, before the backend is built."""

from __future__ import annotations

from pathlib import Path

import pytest

from vm import backend_options
from vm.backend_options import UnknownOption, check_options, known_options
from vm.cli import main as plvm_main

PROGRAM = Path(__file__).resolve().parent / "programs" / "pick_place_a.pl"


@pytest.mark.parametrize(("backend", "key", "hint"), [
    ("sim", "snapshto", "did you mean 'snapshot'?"),
    ("sim", "timout", "did you mean 'timeout'?"),
    ("ur", "host", "did you mean 'hosts'?"),
    ("ur", "gripper_sped", "did you mean 'gripper_speed'?"),
    ("null", "bop", "known: none"),
])
def test_unknown_key_is_exit_2_with_known_keys(backend: str, key: str, hint: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert plvm_main([str(PROGRAM), "--backend", backend, "--backend-option", f"{key}=x"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert err.startswith(f"plvm: --backend-option {key}: unknown option of backend '{backend}'") and hint in err
    if backend != "null":
        assert "known: " in err and all(k in err for k in known_options(backend) or [])


def test_declared_keys() -> None:
    assert known_options("sim") == ["bop", "cell", "checks", "design", "insertion", "seed", "snapshot", "timeout", "tooling", "video"]
    ur = known_options("ur") or []
    assert {"hosts", "tools", "servo_dt", "bop", "cell", "design", "tooling", "timeout"} <= set(ur) and "program" not in ur
    assert known_options("some_user_backend") is None  # undeclared: any key goes
    check_options("some_user_backend", {"anything": "1"})
    check_options("sim", {"program": "a.pl", "output_dir": ".", "bop": "b.json"})  # plvm's own keys are always allowed
    with pytest.raises(UnknownOption) as e:
        check_options("sim", {"bpo": "b.json"})
    assert e.value.key == "bpo" and e.value.known == known_options("sim")


def test_adding_a_key_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(backend_options.BACKEND_OPTIONS["sim"], "video", "MP4 of the run")
    check_options("sim", {"video": "run.mp4"})
    with pytest.raises(UnknownOption, match="did you mean 'video'"):
        check_options("sim", {"vidoe": "run.mp4"})
