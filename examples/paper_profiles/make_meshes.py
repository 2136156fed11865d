"""Make the meshes of the paper's example: two 40x40 profiles (A, C) and a cube connector (B).

Run from anywhere: `python examples/paper_profiles/make_meshes.py` writes
`meshes/*.stl` next to this file. Units are millimetres (the designs say `"units": "mm"`).
Each part's local frame is at the centre of its bounding box; a profile's length runs along
its local x.

Solids are built with manifold3d booleans (so they are watertight by construction) and
written with trimesh. Every part carries the holes of both design iterations (the paper
moved the screws "to other holes" of the same parts):

- connector_cube_40 (B), a 40 mm aluminium cube with
  - 2 counterbored M5 clearance holes from the top at (x, y) = (-12, 0), (12, 0): the
    A-B screws of design v2 (driven down into A's top slot),
  - 2 M5 tapped holes (tap drill 4.2) from the top at (0, -12), (0, 12): the B-C screws of v2,
  - 2 M5 tapped holes from the bottom at (-12, -12), (12, 12): the A-B screws of v1,
  - 2 counterbored M5 clearance holes from the bottom at (-12, 12), (12, -12): the B-C
    screws of v1.
- profile_40x40_l200 (A) and profile_40x40_l160 (C): 40x40 section, slot 8 T-slots on
  all four faces (opening 8.2 mm), centre bore 6.8 mm; with the matching holes of the
  screws into or through them (see `PROFILE_HOLES`).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import manifold3d as mf
import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
SEGMENTS = 32
"""Segments per full circle of a bore."""

SECTION = 40.0  # [mm] profile section and cube side
SLOT_OPENING = 8.2  # [mm] slot 8
SLOT_LIP = 4.3  # [mm] depth of the slot neck (lip thickness)
SLOT_CAVITY_W = 16.0  # [mm] width of the T undercut
SLOT_CAVITY_D = 11.0  # [mm] depth from the face to the bottom of the undercut
CORE_BORE = 6.8  # [mm] centre bore (tap drill for M8)
CLEARANCE = 5.5  # [mm] M5 clearance hole (medium fit)
COUNTERBORE = 10.0  # [mm] counterbore diameter for an M5 socket head (DIN 974)
TAP_DRILL = 4.2  # [mm] M5 tap drill


@dataclass(frozen=True)
class Hole:
    """A bore in a part's local frame [mm]: axis vertical (local z) through (x, y).

    `from_top` drills down from z = +20, else up from z = -20. `counterbore_depth` > 0
    makes a counterbored clearance hole through the whole part; otherwise a blind hole of
    `diameter` and `depth`.
    """

    x: float
    y: float
    from_top: bool
    diameter: float
    depth: float
    counterbore_depth: float = 0.0


def _cylinder_z(d: float, z0: float, z1: float, x: float, y: float) -> mf.Manifold:
    lo, hi = min(z0, z1), max(z0, z1)
    return mf.Manifold.cylinder(hi - lo, d / 2, d / 2, SEGMENTS).translate((x, y, lo))


def _hole_solid(h: Hole) -> mf.Manifold:
    top, bottom = SECTION / 2, -SECTION / 2
    eps = 0.5  # poke out of the face so the boolean leaves no skin
    if h.counterbore_depth > 0:
        if h.from_top:
            cb = _cylinder_z(COUNTERBORE, top + eps, top - h.counterbore_depth, h.x, h.y)
            through = _cylinder_z(CLEARANCE, top - h.counterbore_depth + eps, bottom - eps, h.x, h.y)
        else:
            cb = _cylinder_z(COUNTERBORE, bottom - eps, bottom + h.counterbore_depth, h.x, h.y)
            through = _cylinder_z(CLEARANCE, bottom + h.counterbore_depth - eps, top + eps, h.x, h.y)
        return cb + through
    if h.from_top:
        return _cylinder_z(h.diameter, top + eps, top - h.depth, h.x, h.y)
    return _cylinder_z(h.diameter, bottom - eps, bottom + h.depth, h.x, h.y)


def profile_section() -> mf.CrossSection:
    """The 40x40 slot 8 section in the (y, z) plane, centred, with the centre bore."""
    half = SECTION / 2
    outer = mf.CrossSection.square((SECTION, SECTION), center=True)
    neck = mf.CrossSection.square((SLOT_OPENING, SLOT_LIP + 0.5), center=True).translate((0, half - SLOT_LIP / 2 + 0.25))
    cavity_h = SLOT_CAVITY_D - SLOT_LIP
    cavity = mf.CrossSection.square((SLOT_CAVITY_W, cavity_h), center=True).translate((0, half - SLOT_LIP - cavity_h / 2))
    slot = neck + cavity
    slots = slot + slot.rotate(90) + slot.rotate(180) + slot.rotate(270)
    bore = mf.CrossSection.circle(CORE_BORE / 2, SEGMENTS)
    return outer - slots - bore


def profile(length: float, holes: list[Hole]) -> mf.Manifold:
    """A profile of `length` [mm] along local x, centred, with vertical `holes`."""
    # The section is symmetric under 90-degree turns, so only the extrusion axis matters:
    # rotating about y by +90 deg takes the extrusion axis z onto local x.
    bar = profile_section().extrude(length).translate((0, 0, -length / 2)).rotate((0, 90, 0))
    for h in holes:
        bar = bar - _hole_solid(h)
    return bar


def cube(holes: list[Hole]) -> mf.Manifold:
    """The 40 mm cube connector, centred, with vertical `holes`."""
    body = mf.Manifold.cube((SECTION, SECTION, SECTION), center=True)
    for h in holes:
        body = body - _hole_solid(h)
    return body


CUBE_HOLES = [
    # design v2, A-B: counterbored from the top, screws go down into A
    Hole(-12, 0, True, CLEARANCE, SECTION, counterbore_depth=30),
    Hole(12, 0, True, CLEARANCE, SECTION, counterbore_depth=30),
    # design v2, B-C: tapped from the top, screws come down through C
    Hole(0, -12, True, TAP_DRILL, 15),
    Hole(0, 12, True, TAP_DRILL, 15),
    # design v1, A-B: tapped from the bottom, screws come up through A
    Hole(-12, -12, False, TAP_DRILL, 15),
    Hole(12, 12, False, TAP_DRILL, 15),
    # design v1, B-C: counterbored from the bottom, screws go up into C
    Hole(-12, 12, False, CLEARANCE, SECTION, counterbore_depth=30),
    Hole(12, -12, False, CLEARANCE, SECTION, counterbore_depth=30),
]
"""Holes of connector_cube_40 in its local frame [mm]."""

PROFILE_HOLES = {
    # A (200 mm) sits with its centre at the assembly origin + 20 mm up; B's centre is above
    # A's local x = -80.  v2 A-B: tapped down from the top slot; v1 A-B: counterbored up
    # from the bottom.
    "profile_40x40_l200": [
        Hole(-92, 0, True, TAP_DRILL, 12),
        Hole(-68, 0, True, TAP_DRILL, 12),
        Hole(-92, -12, False, CLEARANCE, SECTION, counterbore_depth=30),
        Hole(-68, 12, False, CLEARANCE, SECTION, counterbore_depth=30),
    ],
    # C (160 mm) crosses on top of B, its local x along the assembly y, its centre above B's.
    # v2 B-C: counterbored down from the top slot; v1 B-C: tapped up from the bottom.
    "profile_40x40_l160": [
        Hole(-12, 0, True, CLEARANCE, SECTION, counterbore_depth=30),
        Hole(12, 0, True, CLEARANCE, SECTION, counterbore_depth=30),
        Hole(12, 12, False, TAP_DRILL, 12),
        Hole(-12, -12, False, TAP_DRILL, 12),
    ],
}
"""Holes of the profiles in their local frames [mm]."""


def to_trimesh(solid: mf.Manifold) -> trimesh.Trimesh:
    m = solid.to_mesh()
    verts = np.asarray(m.vert_properties, dtype=float)[:, :3]
    faces = np.asarray(m.tri_verts, dtype=np.int64)
    return trimesh.Trimesh(vertices=verts, faces=faces, process=True)


def build() -> dict[str, trimesh.Trimesh]:
    """Part model name -> mesh [mm]."""
    return {
        "profile_40x40_l200": to_trimesh(profile(200.0, PROFILE_HOLES["profile_40x40_l200"])),
        "profile_40x40_l160": to_trimesh(profile(160.0, PROFILE_HOLES["profile_40x40_l160"])),
        "connector_cube_40": to_trimesh(cube(CUBE_HOLES)),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--out", type=Path, default=HERE / "meshes", help="output folder")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, mesh in build().items():
        if not mesh.is_watertight:
            raise SystemExit(f"{name}: mesh is not watertight")
        path = args.out / f"{name}.stl"
        mesh.export(path)
        lo, hi = mesh.bounds
        print(f"{path.name}: {len(mesh.faces)} triangles, volume {mesh.volume / 1000:.1f} cm^3, "
              f"bounds {np.round(lo, 2).tolist()} .. {np.round(hi, 2).tolist()} mm")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
