"""Make the meshes of the plate stack: a base plate, a standoff block (used twice), a top plate.

Run from anywhere: `python examples/plate_stack/make_meshes.py` writes `meshes/*.stl` next
to this file. Units are millimetres (the design says `"units": "mm"`). Each part's local
frame is at the centre of its bounding box, z up as assembled.

Solids are manifold3d booleans (watertight by construction), written with trimesh. All
screws are M5, driven from above (local -z):

- plate_base_160x80x10 (A): 160 x 80 x 10 mm, two M5 tapped blind holes (tap drill 4.2,
  8 mm deep) from the top at (x, y) = (-40, -10) and (40, -10): the standoff screws; two
  locating bores 6.2 x 5 mm from the top at (-40, 0) and (40, 0) for the standoffs' spigots.
- standoff_20x40x40 (B and C): 20 x 40 x 40 mm (x, y, z) block, a counterbored M5 clearance
  hole from the top at (0, -10) (counterbore 10 x 30 mm, then 5.5 through: its screw goes
  down into the base plate) and an M5 tapped hole from the top at (0, 10), 15 mm deep (the
  top plate's screw); a locating spigot 6 x 4 mm on the bottom and one on the top at (0, 0),
  so a standoff can only come onto a plate along z (not slide in between the plates).
  Its bounding box is 20 x 40 x 48 mm (the spigots are symmetric, so the frame stays at the
  block's centre).
- plate_top_120x40x8 (D): 120 x 40 x 8 mm, two M5 clearance holes (5.5, through) at
  (-40, 10) and (40, 10), two locating holes 6.2 through at (-40, 0) and (40, 0). It covers the standoffs' counterbores, so their screws must be
  in before it comes.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import manifold3d as mf
import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
SEGMENTS = 32
"""Segments per full circle of a bore."""

CLEARANCE = 5.5  # [mm] M5 clearance hole (medium fit)
COUNTERBORE = 10.0  # [mm] counterbore for an M5 socket head (DIN 974)
COUNTERBORE_DEPTH = 30.0  # [mm]
TAP_DRILL = 4.2  # [mm] M5 tap drill
SPIGOT = 6.0  # [mm] locating spigot diameter
SPIGOT_HEIGHT = 4.0  # [mm]
LOCATING = 6.2  # [mm] locating bore for a spigot (0.1 mm radial clearance)
EPS = 0.5  # [mm] a bore pokes out of the face so the boolean leaves no skin

BASE = (160.0, 80.0, 10.0)  # [mm] x, y, z
STANDOFF = (20.0, 40.0, 40.0)
TOP = (120.0, 40.0, 8.0)


def _bore_down(d: float, depth: float, x: float, y: float, top: float) -> mf.Manifold:
    """A vertical cylinder of diameter `d` from `EPS` above `top` down `depth` [mm]."""
    return mf.Manifold.cylinder(depth + EPS, d / 2, d / 2, SEGMENTS).translate((x, y, top - depth))


def base_plate() -> mf.Manifold:
    body = mf.Manifold.cube(BASE, center=True)
    top = BASE[2] / 2
    for x in (-40.0, 40.0):
        body = body - _bore_down(TAP_DRILL, 8.0, x, -10.0, top)
        body = body - _bore_down(LOCATING, 5.0, x, 0.0, top)
    return body


def standoff() -> mf.Manifold:
    body = mf.Manifold.cube(STANDOFF, center=True)
    top, height = STANDOFF[2] / 2, STANDOFF[2]
    body = body - _bore_down(COUNTERBORE, COUNTERBORE_DEPTH, 0.0, -10.0, top)
    body = body - _bore_down(CLEARANCE, height + EPS, 0.0, -10.0, top)
    body = body - _bore_down(TAP_DRILL, 15.0, 0.0, 10.0, top)
    spigot = mf.Manifold.cylinder(SPIGOT_HEIGHT + EPS, SPIGOT / 2, SPIGOT / 2, SEGMENTS)
    body = body + spigot.translate((0.0, 0.0, top - EPS))
    return body + spigot.translate((0.0, 0.0, -top - SPIGOT_HEIGHT))


def top_plate() -> mf.Manifold:
    body = mf.Manifold.cube(TOP, center=True)
    top, height = TOP[2] / 2, TOP[2]
    for x in (-40.0, 40.0):
        body = body - _bore_down(CLEARANCE, height + EPS, x, 10.0, top)
        body = body - _bore_down(LOCATING, height + EPS, x, 0.0, top)
    return body


def to_trimesh(solid: mf.Manifold) -> trimesh.Trimesh:
    m = solid.to_mesh()
    verts = np.asarray(m.vert_properties, dtype=float)[:, :3]
    faces = np.asarray(m.tri_verts, dtype=np.int64)
    return trimesh.Trimesh(vertices=verts, faces=faces, process=True)


def build() -> dict[str, trimesh.Trimesh]:
    """Part model name -> mesh [mm]."""
    return {
        "plate_base_160x80x10": to_trimesh(base_plate()),
        "standoff_20x40x40": to_trimesh(standoff()),
        "plate_top_120x40x8": to_trimesh(top_plate()),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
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
