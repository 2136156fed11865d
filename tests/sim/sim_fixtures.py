"""Shared paths and the `Caller` helper of the sim tests."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import manifold3d as mf
import numpy as np
import trimesh

import abilities.sim  # noqa: F401  (sets MUJOCO_GL before mujoco is imported)
from abilities.sim.backend import SimBackend
from vm.backend import AbilityCall, Completion

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper_profiles"
CELL = EXAMPLE / "cell.json"
DESIGN = EXAMPLE / "design_v2.json"
TOOLING = EXAMPLE / "tooling.json"


class Caller:
    """Starts ability calls on a backend with fresh ids and waits for them."""

    def __init__(self, backend: SimBackend) -> None:
        self.backend = backend
        self.next_id = 1

    def start(self, name: str, branch: str = "", **args: Any) -> int:
        cid = self.next_id
        self.next_id += 1
        self.backend.start(AbilityCall(cid, name, self.backend.registry[name].service, args, branch=branch))
        return cid

    def wait(self) -> Completion:
        return self.backend.wait_next()

    def __call__(self, name: str, **args: Any) -> Any:
        cid = self.start(name, **args)
        c = self.wait()
        if c.call_id != cid:
            raise RuntimeError(f"expected completion of call {cid}, got {c.call_id}")
        if c.error is not None:
            raise c.error
        return c.value


def common_thickness(a: trimesh.Trimesh, b: trimesh.Trimesh, none: float = -1.0) -> float:
    """Thickness [m] of the solid two meshes share (the smallest side of its box, manifold3d:
    the tests' ground truth, independent of the checks' FCL and sweeps), `none` if none."""
    def solid(m: trimesh.Trimesh) -> mf.Manifold:
        return mf.Manifold(mf.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                   tri_verts=np.asarray(m.faces, dtype=np.uint32)))
    common = solid(a) ^ solid(b)
    if common.is_empty():
        return none
    lo, hi = np.asarray(common.bounding_box()).reshape(2, 3)
    return float(np.min(hi - lo))
