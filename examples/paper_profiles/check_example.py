"""Check the paper example's geometry and print the figures quoted in README.md.

`python examples/paper_profiles/check_example.py` prints, for both designs:
- the pairwise intersection volume of the assembled parts (touching faces only: ~0),
- the smallest distance between A and C (they must not touch),
- for each split of the chain A-B-C that the 8 sequences use (A|B, B|C, AB|C, A|BC), the
  axis directions along which one side can be translated away from the other until their
  bounding boxes separate without an intersection of positive volume (the paper's test),
- for each fastener, where the screwdriver robot's flange has to be to drive it: its
  distance from ur_left's shoulder [m] and its height over the table top [m].

The functions are also used by tests/fcm/test_examples.py.
"""

from __future__ import annotations

import itertools
import sys
from dataclasses import dataclass
from pathlib import Path

import fcl
import manifold3d as mf
import numpy as np
import trimesh

import fcm
from fcm.mesh import part_mesh

HERE = Path(__file__).resolve().parent
UR5E_SHOULDER_HEIGHT = 0.1625
"""UR5e DH d1 [m]: shoulder joint axis height over the base flange."""
UR5E_REACH = 0.85
"""UR5e reach [m] (Universal Robots specification)."""
DIRECTIONS = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0), "+z": (0, 0, 1), "-z": (0, 0, -1)}
VOLUME_TOLERANCE = 1e-9
"""Intersection volume [m^3] (1 mm^3) below which two solids only touch."""
SPLITS = (("A", "B"), ("B", "C"), ("AB", "C"), ("A", "BC"))
"""The sub-assembly pairs joined by the 8 sequences of the chain A-B-C."""


def placed_meshes(design: fcm.Design) -> dict[str, trimesh.Trimesh]:
    """Part id -> mesh in the assembly frame [m]."""
    if design.source is None:
        raise ValueError("design was not loaded from a file")
    return {p.id: part_mesh(design, design.source, p, placed=True) for p in design.parts}


def _manifold(mesh: trimesh.Trimesh) -> mf.Manifold:
    return mf.Manifold(mf.Mesh(vert_properties=np.asarray(mesh.vertices, dtype=np.float32),
                               tri_verts=np.asarray(mesh.faces, dtype=np.uint32)))


def intersection_volume(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """Volume [m^3] of the intersection of two closed meshes (manifold3d boolean)."""
    # work in mm so that float32 vertices keep their precision
    am, bm = a.copy(), b.copy()
    am.apply_scale(1000.0)
    bm.apply_scale(1000.0)
    return (_manifold(am) ^ _manifold(bm)).volume() * 1e-9


def min_distance(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """Smallest distance [m] between two meshes (python-fcl)."""
    def obj(m: trimesh.Trimesh) -> fcl.CollisionObject:
        bvh = fcl.BVHModel()
        bvh.beginModel(len(m.faces), len(m.vertices))
        bvh.addSubModel(np.asarray(m.vertices), np.asarray(m.faces, dtype=np.int32))
        bvh.endModel()
        return fcl.CollisionObject(bvh, fcl.Transform())
    result = fcl.DistanceResult()
    return float(fcl.distance(obj(a), obj(b), fcl.DistanceRequest(), result))


def _boxes_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.all(a[0] < b[1]) and np.all(b[0] < a[1]))


def free_directions(base: list[trimesh.Trimesh], moving: list[trimesh.Trimesh], step: float) -> list[str]:
    """Axis directions along which `moving` separates from `base` (the paper's test).

    `moving` is translated by `step` [m] at a time until the bounding boxes separate; a
    direction is blocked as soon as any intersection has positive volume.
    """
    fixed = trimesh.util.concatenate(base)
    free = []
    for name, d in DIRECTIONS.items():
        blocked = False
        for k in itertools.count(1):
            offset = np.asarray(d, dtype=float) * step * k
            moved = [m.copy() for m in moving]
            for m in moved:
                m.apply_translation(offset)
            if not _boxes_overlap(fixed.bounds, trimesh.util.concatenate(moved).bounds):
                break
            if any(intersection_volume(f, m) > VOLUME_TOLERANCE for f in base for m in moved):
                blocked = True
                break
        if not blocked:
            free.append(name)
    return free


def paper_step(meshes: list[trimesh.Trimesh]) -> float:
    """0.75 x the diagonal of the smallest part bounding box [m] (the paper's step)."""
    return 0.75 * min(float(np.linalg.norm(m.bounds[1] - m.bounds[0])) for m in meshes)


@dataclass(frozen=True)
class FastenerReach:
    """Where the screwdriver flange is when the screwdriver TCP is at a fastener pose."""

    fastener: str
    approach: tuple[float, float, float]
    shoulder_distance: float  # [m] flange origin to the robot's shoulder joint centre
    height_over_table: float  # [m] flange origin above the table's top face


def assembly_frame(cell: fcm.Cell, tooling: fcm.ToolingDatabase, design: fcm.Design) -> fcm.Pose:
    """The assembly frame in the cell frame: assembly jig pose * part pose of A * A.pose^-1."""
    jig = next(j for j in cell.jigs if j.role == "assembly")
    model = next(m for m in tooling.jigs if m.model == jig.model)
    base = design.part("A")
    return jig.pose * model.part_poses[base.model_name] * base.pose.inverse()


def fastener_reach(design: fcm.Design, cell: fcm.Cell, tooling: fcm.ToolingDatabase,
                   robot_id: str = "ur_left") -> list[FastenerReach]:
    robot = cell.robot(robot_id)
    if robot.tool is None:
        raise ValueError(f"robot '{robot_id}' carries no tool")
    tcp = cell.tool(robot.tool).tcp
    frame = assembly_frame(cell, tooling, design)
    shoulder = robot.base * fcm.Pose.translation(z=UR5E_SHOULDER_HEIGHT)
    out = []
    for f in design.fasteners:
        target = frame * f.pose  # the screwdriver TCP pose that drives the screw
        flange = target * tcp.inverse()
        r = target.rotation()
        out.append(FastenerReach(
            fastener=f.id,
            approach=(float(r[0, 2]), float(r[1, 2]), float(r[2, 2])),
            shoulder_distance=flange.distance(shoulder)[0],
            height_over_table=flange.position[2] - cell.table.pose.position[2],
        ))
    return out


def main() -> int:
    cell = fcm.load_cell(HERE / "cell.json")
    tooling = fcm.load_tooling(HERE / "tooling.json")
    for name in ("design_v1.json", "design_v2.json"):
        design = fcm.load_design(HERE / name)
        meshes = placed_meshes(design)
        print(f"== {name}")
        for a, b in itertools.combinations(sorted(meshes), 2):
            vol = intersection_volume(meshes[a], meshes[b])
            dist = min_distance(meshes[a], meshes[b])
            print(f"  {a}-{b}: intersection {vol * 1e9:.3f} mm^3, distance {dist * 1000:.1f} mm")
        step = paper_step(list(meshes.values()))
        print(f"  step {step * 1000:.1f} mm")
        for base, moving in SPLITS:
            free = free_directions([meshes[p] for p in base], [meshes[p] for p in moving], step)
            print(f"  {base}|{moving}: free directions {', '.join(free) or 'none'}")
        print(f"  assembly frame in the cell: {assembly_frame(cell, tooling, design).position}")
        for r in fastener_reach(design, cell, tooling):
            ok = r.shoulder_distance <= UR5E_REACH and r.height_over_table > 0
            print(f"  {r.fastener}: approach {tuple(round(c, 3) for c in r.approach)}, flange "
                  f"{r.shoulder_distance:.3f} m from the shoulder, {r.height_over_table:+.3f} m over the table "
                  f"({'reachable' if ok else 'NOT reachable'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
