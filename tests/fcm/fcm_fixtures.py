"""Helpers for the FCM tests: the paper example, copies of it to break, and the CLI.

(A module with its own name, not `conftest`, so that test modules can import it
whatever other conftest.py files the test run has loaded.)
"""

from __future__ import annotations

import importlib.util
import json
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "paper_profiles"


def copy_example(dest: Path) -> Path:
    """Copy the paper example's FCM files and meshes into `dest` (created); returns `dest`."""
    dest.mkdir(parents=True, exist_ok=True)
    for name in ("design_v1.json", "design_v2.json", "recipes.json", "tooling.json", "cell.json"):
        shutil.copy(EXAMPLE / name, dest / name)
    shutil.copytree(EXAMPLE / "meshes", dest / "meshes")
    return dest


def read(path: Path) -> Any:
    return json.loads(path.read_text(encoding="utf-8"))


def write(path: Path, data: Any) -> Path:
    path.write_text(json.dumps(data, indent=2), encoding="utf-8")
    return path


def edit(path: Path, change: Callable[[Any], None], out: Path | None = None) -> Path:
    """Load JSON from `path`, apply `change` to it in place, write it to `out` (or back)."""
    data = read(path)
    change(data)
    return write(out or path, data)


def run_cli(*args: str | Path, module: str = "fcm", cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """`python -m <module> args...` in a subprocess of this interpreter."""
    return subprocess.run([sys.executable, "-m", module, *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, timeout=120, check=False)


def load_example_module(name: str) -> ModuleType:
    """Import `examples/paper_profiles/<name>.py` (the example's scripts are not a package)."""
    spec = importlib.util.spec_from_file_location(f"paper_profiles_{name}", EXAMPLE / f"{name}.py")
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot import {name} from {EXAMPLE}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module
