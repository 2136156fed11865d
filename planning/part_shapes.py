"""Parts of one shape prepared once, for the exact feasibility test (`planning.feasibility`).

A design often uses one shape for several parts (screws, beams, a grid of identical cubes),
from one mesh file or from several that hold the same mesh. What the exact test prepares for
a part depends only on its shape: the welded and cleaned mesh (`planning.mesh_prep.prepare`),
its edge structure (`Topology`), its inward offset (`shrink`) and the BVH of that offset. So
each is made once per shape (meshes equal in vertices [m, own frame] and faces, compared by a
digest), in the mesh's own frame, and every part of that shape gets it placed at its pose: a
rigid motion, which offsets along normals and BVHs follow exactly (up to rounding).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

from fcm.design import Design
from fcm.mesh import part_mesh
from planning.liaison import _design_file
from planning.mesh_prep import MeshIssue, Topology, prepare_topology, shrink
from planning.sweep import SharedModel


def _digest(mesh: trimesh.Trimesh) -> bytes:
    """A digest of a mesh's vertices [m] and faces: equal for equal meshes."""
    h = hashlib.blake2b(digest_size=20)
    for a in (np.ascontiguousarray(mesh.vertices, dtype=float), np.ascontiguousarray(mesh.faces, dtype=np.int64)):
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.digest()


def placed(mesh: trimesh.Trimesh, pose: np.ndarray) -> trimesh.Trimesh:
    """`mesh` moved by the rigid 4 x 4 `pose` (a new mesh, same faces)."""
    v = np.asarray(mesh.vertices, dtype=float) @ pose[:3, :3].T + pose[:3, 3]
    return trimesh.Trimesh(v, np.asarray(mesh.faces), process=False)


@dataclass
class Shape:
    """One mesh file's prepared mesh [m, its own frame], its topology and the issues found."""

    mesh: trimesh.Trimesh
    topo: Topology
    issues: list[MeshIssue]
    shrunk: dict[float, tuple[trimesh.Trimesh, SharedModel]] = field(default_factory=dict)


class PartShapes:
    """Every part's prepared mesh in the assembly frame (`meshes`), its `Topology` (`topo`)
    and the mesh issues found (`issues`, one entry per part that has them), each shape
    prepared once (see the module docstring)."""

    def __init__(self, design: Design, design_file: Path | None) -> None:
        path = _design_file(design, design_file)
        self._pose = {p.id: p.pose.matrix() for p in design.parts}
        self._shape: dict[str, Shape] = {}
        shapes: dict[bytes, Shape] = {}  # by content: two files holding the same mesh are one shape
        self.issues: list[MeshIssue] = []
        for p in design.parts:
            local = part_mesh(design, path, p)
            key = _digest(local)
            if key not in shapes:
                mesh, found, topo = prepare_topology(local, p.id, p.mesh)
                shapes[key] = Shape(mesh, topo, found)
            shape = shapes[key]
            self._shape[p.id] = shape
            self.issues += [MeshIssue(p.id, p.mesh, i.what) for i in shape.issues]
        self.meshes = {pid: placed(s.mesh, self._pose[pid]) for pid, s in self._shape.items()}
        self.topo = {pid: s.topo for pid, s in self._shape.items()}

    def shrunk(self, part: str, offset: float) -> tuple[trimesh.Trimesh, tuple[SharedModel, np.ndarray]]:
        """`part`'s mesh offset inward by `offset` [m], in the assembly frame, and the shared
        BVH of its shape's offset with the part's pose (`SweptPart.frame`)."""
        shape, pose = self._shape[part], self._pose[part]
        if offset not in shape.shrunk:
            local = shrink(shape.mesh, offset, own_normals=True)  # a prepared mesh has no loaded normals
            shape.shrunk[offset] = (local, SharedModel(np.asarray(local.vertices, dtype=float), np.asarray(local.faces)))
        local, model = shape.shrunk[offset]
        return placed(local, pose), (model, pose)
