"""Solids [mm] of the corpus cases whose only way out is not a coordinate axis (issue 10's
free cone): a dovetail slide at 30 deg to x in the xy plane, a block at the bottom of a
45 deg slanted blind bore, a wedge in a closed-ended V pocket opening at 20-70 deg in xz.

Each function returns the base, the moving part and the removal directions (unit) known
free by construction; every coordinate axis is blocked (the tests check both with the
oracle's exact overlap volumes, tests/planning/test_free_cone.py).
"""

from __future__ import annotations

import math

import manifold3d as mf

from feas_corpus.shapes import Solid, cube_c, prism_y

Vec = tuple[float, float, float]


def dovetail_30(square_block: bool = False) -> tuple[Solid, Solid, list[Vec]]:
    """A 50x80x20 rail block at 30 deg to x (its long side along u = (cos 30, sin 30, 0))
    with a dovetail groove along u through it (floor 20 mm wide at z = 8, mouth 12 mm at the
    top face, flanks at 71.6 deg), and a 30 mm long slider of the groove's own section
    filling it (coincident faces) and standing 5 mm proud: it slides out along +-u.

    `square_block`: the same groove cut through an axis-aligned 80x80x20 block instead, whose
    side faces meet the groove's flanks and floor at vertices whose normal is more than 90 deg
    from the flank (where `planning.mesh_prep.shrink` moved the flank's plane outward until it
    used the mitre point there, and the exact test blocked the slide)."""
    groove = [(-10.0, 8.0), (10.0, 8.0), (6.0, 20.0), (6.0, 21.0), (-6.0, 21.0), (-6.0, 20.0)]
    slider = [(-10.0, 8.0), (10.0, 8.0), (6.0, 20.0), (6.0, 25.0), (-6.0, 25.0), (-6.0, 20.0)]
    yaw = -60.0  # the prisms run along y; -60 deg about z turns y to (cos 30, sin 30, 0)
    block = cube_c((80, 80, 20), 0) if square_block else cube_c((50, 80, 20), 0).rotate((0.0, 0.0, yaw))
    base = block - prism_y(groove, -70, 70).rotate((0.0, 0.0, yaw))
    moving = prism_y(slider, -15, 15).rotate((0.0, 0.0, yaw))
    u = (math.cos(math.radians(30)), math.sin(math.radians(30)), 0.0)
    return base, moving, [u, (-u[0], -u[1], 0.0)]


def slanted_bore() -> tuple[Solid, Solid, list[Vec]]:
    """A 60x30x40 block with a 10.2 mm square blind bore along a = (sin 45, 0, cos 45) from
    its top face, and a 10x10x25 block resting on the bore's floor (0.1 mm clearance at the
    sides): it comes out along +a only."""
    a = (math.sin(math.radians(45)), 0.0, math.cos(math.radians(45)))
    floor = (-10.0, 0.0, 12.0)

    def along(size: tuple[float, float, float]) -> Solid:
        box = mf.Manifold.cube(size).translate((-size[0] / 2, -size[1] / 2, 0.0))
        return box.rotate((0.0, 45.0, 0.0)).translate(floor)

    base = cube_c((60, 30, 40), 0) - along((10.2, 10.2, 60.0))
    return base, along((10.0, 10.0, 25.0)), [a]


def wedge_pocket() -> tuple[Solid, Solid, list[Vec]]:
    """A 40x40x30 block with a V notch (apex line along y at x = -15, z = 5; flanks along
    (cos 20, 0, sin 20) and (cos 70, 0, sin 70)) 20 mm long in y, closed at both ends, and a
    wedge of the notch's section (flanks 20 mm) filling it, 0.1 mm short at each end: it
    comes out along any direction between the flanks in xz, e.g. the bisector (cos 45, 0,
    sin 45) and the flanks themselves."""
    apex = (-15.0, 5.0)

    def tri(length: float) -> list[tuple[float, float]]:
        f1 = (math.cos(math.radians(20)), math.sin(math.radians(20)))
        f2 = (math.cos(math.radians(70)), math.sin(math.radians(70)))
        return [apex, (apex[0] + length * f1[0], apex[1] + length * f1[1]),
                (apex[0] + length * f2[0], apex[1] + length * f2[1])]

    base = cube_c((40, 40, 30), 0) - prism_y(tri(60.0), -10, 10)
    moving = prism_y(tri(20.0), -9.9, 9.9)
    c45, c20, c70 = (math.cos(math.radians(x)) for x in (45, 20, 70))
    s45, s20, s70 = (math.sin(math.radians(x)) for x in (45, 20, 70))
    return base, moving, [(c45, 0.0, s45), (c20, 0.0, s20), (c70, 0.0, s70)]
