"""Writes the feasibility corpus: one folder per case with `design.json` (FCM design, poses
[m], meshes in mm unless said) and its meshes, deterministic (manifold3d).

    python tests/planning/feas_corpus/make_corpus.py OUT_DIR [CASE ...]

`CASES[name]` gives the builder, the oracle's sweep step [m] (at most a third of the
thinnest feature of that case, named in `thin`) and the overlap threshold [m^3] above the
assembled pose's own overlap from which a pose counts as blocked (see oracle.py). The real
cases (IndustReal pegs, ASAP beam) wrap ../shared/testdata as designs and are skipped when
it is absent.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parents[2]), str(HERE.parent)]

from sequence_fixtures import beam_design, pegs_design  # noqa: E402

from feas_corpus import cone_shapes  # noqa: E402
from feas_corpus.shapes import (  # noqa: E402
    Solid,
    cube_c,
    cyl,
    gear,
    helix,
    hex_prism,
    prism_y,
    write_obj_uv,
    write_stl,
)

Z_DOWN = [0.0, 0.0, -1.0]
"""Joint axis of a part that comes in from above."""


def _pose(x: float = 0.0, y: float = 0.0, z: float = 0.0, yaw: float = 0.0) -> dict[str, Any]:
    """Pose from a position [m] and a rotation about z [rad]."""
    return {"position": [x, y, z], "quaternion": [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]}


def _design(folder: Path, name: str, solids: dict[str, Solid], parts: list[tuple[str, str, dict[str, Any]]],
            joints: list[dict[str, Any]], obj: bool = False) -> Path:
    """Write meshes (mm) and design.json. parts: (id, mesh name, pose); joints: dicts
    without ids (j1, j2, ... are assigned)."""
    folder.mkdir(parents=True, exist_ok=True)
    for mesh_name, solid in solids.items():
        (write_obj_uv if obj else write_stl)(folder / f"{mesh_name}.{'obj' if obj else 'stl'}", solid)
    ext = "obj" if obj else "stl"
    data = {"kind": "design", "name": name, "units": "mm",
            "parts": [{"id": pid, "mesh": f"{mesh}.{ext}", "pose": pose} for pid, mesh, pose in parts],
            "joints": [{"id": f"j{i + 1}", **j} for i, j in enumerate(joints)]}
    path = folder / "design.json"
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    return path


def _j(a: str, b: str, axis: list[float] | None = None, kind: str = "rigid", **extra: Any) -> dict[str, Any]:
    return {"type": kind, "parts": [a, b], **({"axis": axis} if axis is not None else {}), **extra}


def nut_bolt(folder: Path) -> Path:
    """M16 hex bolt (head 10 mm, 25 mm of right-handed 2 mm thread) and nut (13 mm) screwed
    on 6 mm above the head; 0.15 mm uniform thread clearance."""
    p, ecc = 2.0, 0.6
    bolt = hex_prism(24.0, -10.0, 0.0) + helix(7.4, -1.0, 25.0, p, ecc)
    nut = hex_prism(24.0, 6.0, 19.0) - helix(7.55, 5.0, 20.0, p, ecc)
    thread = {"pitch": 0.002, "hand": "right"}
    return _design(folder, "M16 nut on bolt", {"bolt": bolt, "nut": nut},
                   [("bolt", "bolt", _pose()), ("nut", "nut", _pose())],
                   [_j("bolt", "nut", Z_DOWN, "fastened", origin=[0.0, 0.0, 0.0], thread=thread)])


def tslot(folder: Path) -> Path:
    """A T-slot block (slot along x, open at both ends) and a T key resting on the slot floor,
    0.2 mm clearance at the sides and the top of the head: it slides out only along x."""
    block = cube_c((60, 40, 20), 0) - cube_c((62, 8, 7), 14) - cube_c((62, 16, 5), 9)
    key = cube_c((30, 15.6, 4.6), 9) + cube_c((30, 7.6, 10.4), 13.6)
    return _design(folder, "T-slot key", {"block": block, "key": key},
                   [("block", "block", _pose()), ("key", "key", _pose())],
                   [_j("block", "key", [1.0, 0.0, 0.0], "prismatic")])


def spigot_stack(folder: Path) -> Path:
    """Six 40x40x6 mm plates stacked, each with two 3 mm spigots (r 4) on top that locate in
    the holes (r 4.1, 3.2 deep) under the next one."""
    plate = cube_c((40, 40, 6), 0) + cyl(4, 6, 9, (12, 0)) + cyl(4, 6, 9, (-12, 0))
    plate = plate - cyl(4.1, -1, 3.2, (12, 0)) - cyl(4.1, -1, 3.2, (-12, 0))
    ids = [f"P{i + 1}" for i in range(6)]
    return _design(folder, "spigot stack", {"plate": plate}, [(p, "plate", _pose(z=0.006 * i)) for i, p in enumerate(ids)],
                   [_j(ids[i], ids[i + 1], Z_DOWN) for i in range(5)])


def l_bracket(folder: Path) -> Path:
    """An L-bracket (3 mm sheet, 40 mm leg) standing on a 100x60x5 mm plate."""
    plate = cube_c((100, 60, 5), -5)
    bracket = cube_c((40, 30, 3), 0) + cube_c((3, 30, 40), 0, (-18.5, 0))
    return _design(folder, "L-bracket on plate", {"plate": plate, "bracket": bracket},
                   [("plate", "plate", _pose()), ("bracket", "bracket", _pose())], [_j("plate", "bracket", Z_DOWN)])


def peg_hole(folder: Path) -> Path:
    """A 10 mm peg at the bottom of a 20 mm deep blind hole, 0.05 mm radial clearance."""
    block = cube_c((30, 30, 25), 0) - cyl(5.05, 5, 26, seg=64)
    peg = cyl(5.0, 5, 35, seg=64)
    return _design(folder, "peg in hole", {"block": block, "peg": peg},
                   [("block", "block", _pose()), ("peg", "peg", _pose())], [_j("block", "peg", Z_DOWN)])


def closed_box(folder: Path) -> Path:
    """A 20 mm cube on the floor of the closed cavity of a hollow 40 mm box (walls 3 mm)."""
    box = cube_c((40, 40, 40), 0) - cube_c((34, 34, 34), 3)
    return _design(folder, "part in closed box", {"box": box, "inner": cube_c((20, 20, 20), 3)},
                   [("box", "box", _pose()), ("inner", "inner", _pose())], [_j("box", "inner")])


def ring_shaft(folder: Path) -> Path:
    """A ring (bore clearance 0.2 mm) on a 20 mm shaft between two collars fitted on it."""
    def annulus(r0: float, r1: float, zc: float) -> Solid:
        return cyl(r1, zc - 10, zc + 10) - cyl(r0, zc - 11, zc + 11)

    solids = {"shaft": cyl(10, -100, 100), "collar": annulus(10, 20, 0), "ring": annulus(10.2, 30, 0)}
    parts = [("shaft", "shaft", _pose()), ("collar1", "collar", _pose(z=-0.05)), ("ring", "ring", _pose()),
             ("collar2", "collar", _pose(z=0.05))]
    return _design(folder, "ring on shaft", solids, parts,
                   [_j("shaft", c, [0.0, 0.0, 1.0], "cylindrical") for c in ("collar1", "ring", "collar2")])


def thin_walls(folder: Path) -> Path:
    """An 18 mm block in a cup with 0.5 mm walls and floor, closed by a 0.5 mm lid."""
    cup = cube_c((20, 20, 15), 0) - cube_c((19, 19, 15), 0.5)
    return _design(folder, "thin walls", {"cup": cup, "block": cube_c((18, 18, 10), 0.5), "lid": cube_c((20, 20, 0.5), 15)},
                   [("cup", "cup", _pose()), ("block", "block", _pose()), ("lid", "lid", _pose())],
                   [_j("cup", "block", Z_DOWN), _j("cup", "lid", Z_DOWN)])


def _tray() -> Solid:
    return cube_c((60, 40, 15), 0) - cube_c((56, 36, 13), 3)


def sliding_trays(folder: Path) -> Path:
    """Tray B stacked on tray A (flat bottom on A's rim), tray C beside A (side faces
    touching); OBJ with per-face UVs. B slides freely along the shared faces."""
    parts = [("A", "tray", _pose()), ("B", "tray", _pose(z=0.015)), ("C", "tray", _pose(x=0.06))]
    return _design(folder, "sliding trays", {"tray": _tray()}, parts,
                   [_j("A", "B", Z_DOWN), _j("A", "C", [-1.0, 0.0, 0.0])], obj=True)


def tray_stack(folder: Path) -> Path:
    """Four trays stacked (OBJ with per-face UVs)."""
    ids = "ABCD"
    return _design(folder, "tray stack", {"tray": _tray()}, [(p, "tray", _pose(z=0.015 * i)) for i, p in enumerate(ids)],
                   [_j(ids[i], ids[i + 1], Z_DOWN) for i in range(3)], obj=True)


def gears(folder: Path) -> Path:
    """Two spur gears (module 1.05: tooth pitch 3.30 mm; 20 and 30 teeth, 6 mm thick) on pins
    (r 2.5, bore r 2.6) pressed into a 4 mm base plate; 0.2 mm extra centre distance."""
    m, n1, n2 = 1.05, 20, 30
    a = m * (n1 + n2) / 2 + 0.2
    x1, x2 = -a / 2, a / 2
    plate = cube_c((80, 50, 4), -4) - cyl(2.5, -5, 1, (x1, 0), 32) - cyl(2.5, -5, 1, (x2, 0), 32)
    solids = {"plate": plate, "pin": cyl(2.5, -4, 8, seg=32), "gear20": gear(n1, m, 0, 6, 2.6), "gear30": gear(n2, m, 0, 6, 2.6)}
    mm = 0.001
    parts = [("plate", "plate", _pose()), ("pin1", "pin", _pose(x=x1 * mm)), ("pin2", "pin", _pose(x=x2 * mm)),
             ("gear1", "gear20", _pose(x=x1 * mm)), ("gear2", "gear30", _pose(x=x2 * mm, yaw=math.pi / n2))]
    z = [0.0, 0.0, -1.0]
    joints = [_j("plate", "pin1", z), _j("plate", "pin2", z), _j("pin1", "gear1", z, "revolute"),
              _j("pin2", "gear2", z, "revolute"), _j("gear1", "gear2", z, "contact"),
              _j("plate", "gear1", z, "contact"), _j("plate", "gear2", z, "contact")]
    return _design(folder, "gear pair", solids, parts, joints)


def interlock(folder: Path) -> Path:
    """A dovetail tongue B in the slot of block A (slides along y only), locked by a pin C
    (r 3, hole r 3.05) through B into A."""
    a = cube_c((60, 40, 20), 0) - prism_y([(-10, 12), (10, 12), (6, 21), (-6, 21)], -21, 21)
    a = a - cyl(3.05, 2, 13, (0, 8), 32)
    # tongue: the slot's flanks offset inwards by 0.2 mm (0.224 horizontally on a 1:2 slope)
    tongue = prism_y([(-9.676, 12.2), (9.676, 12.2), (5.776, 20.0), (-5.776, 20.0)], -20, 20)
    b = tongue + cube_c((30, 40, 8), 20) - cyl(3.05, 11, 29, (0, 8), 32)
    c = cyl(3.0, 2, 30, (0, 8), 32)
    return _design(folder, "dovetail with lock pin", {"A": a, "B": b, "C": c},
                   [(p, p, _pose()) for p in "ABC"],
                   [_j("A", "B", [0.0, 1.0, 0.0], "prismatic"), _j("B", "C", Z_DOWN), _j("A", "C", Z_DOWN)])


def _cone_case(folder: Path, name: str, make: Callable[[], tuple[Solid, Solid, list[Any]]]) -> Path:
    """A base and a moving part (`feas_corpus.cone_shapes`) joined without a joint axis: the
    candidates are the coordinate axes and what the contacts' free cone proposes."""
    base, moving, _ = make()
    return _design(folder, name, {"base": base, "moving": moving},
                   [("base", "base", _pose()), ("moving", "moving", _pose())], [_j("base", "moving")])


def dovetail_30(folder: Path) -> Path:
    return _cone_case(folder, "dovetail slide at 30 deg", cone_shapes.dovetail_30)


def slanted_bore(folder: Path) -> Path:
    return _cone_case(folder, "block in a 45 deg slanted bore", cone_shapes.slanted_bore)


def wedge_pocket(folder: Path) -> Path:
    return _cone_case(folder, "wedge in a V pocket", cone_shapes.wedge_pocket)


def _real(make: Callable[[Path], Path]) -> Callable[[Path], Path]:
    def build(folder: Path) -> Path:
        folder.mkdir(parents=True, exist_ok=True)
        return make(folder)
    return build


@dataclass(frozen=True)
class Case:
    """One corpus case: its builder, the oracle's step [m] and overlap threshold [m^3]."""

    build: Callable[[Path], Path]
    step: float
    thin: str
    threshold: float = 1e-11


CASES: dict[str, Case] = {
    "nut_bolt": Case(nut_bolt, 0.0003, "thread flank about 1 mm"),
    "tslot": Case(tslot, 0.0005, "slot lips 2 mm, key neck 7.6 mm"),
    "spigot_stack": Case(spigot_stack, 0.0005, "spigot engagement 3 mm"),
    "l_bracket": Case(l_bracket, 0.0005, "bracket sheet 3 mm"),
    "peg_hole": Case(peg_hole, 0.0005, "hole floor 5 mm, peg 10 mm"),
    "closed_box": Case(closed_box, 0.0005, "box walls 3 mm"),
    "ring_shaft": Case(ring_shaft, 0.001, "collar and ring 20 mm long, 10 mm radial"),
    "thin_walls": Case(thin_walls, 0.00015, "walls, floor and lid 0.5 mm"),
    "sliding_trays": Case(sliding_trays, 0.0005, "tray walls 2 mm"),
    "tray_stack": Case(tray_stack, 0.0005, "tray walls 2 mm"),
    "gears": Case(gears, 0.0003, "tooth tips about 1 mm, plate 4 mm"),
    "interlock": Case(interlock, 0.0005, "dovetail lips about 4 mm, pin 6 mm"),
    "industreal_round": Case(_real(lambda f: pegs_design(f, "round")), 0.0005, "peg 8 mm, tray walls about 3 mm"),
    "industreal_rectangular": Case(_real(lambda f: pegs_design(f, "rectangular")), 0.0005, "peg 7 mm, tray walls about 3 mm"),
    "asap_beam": Case(_real(beam_design), 0.002, "beams 12.7 mm thick", 1e-9),
    "dovetail_30": Case(dovetail_30, 0.0005, "dovetail lips 4 mm (free only along 30 deg)"),
    "slanted_bore": Case(slanted_bore, 0.0005, "bore walls about 5 mm (free only along 45 deg)"),
    "wedge_pocket": Case(wedge_pocket, 0.0005, "wedge tip and pocket ends (free only between 20 and 70 deg)"),
}


def build(out: Path, names: list[str] | None = None) -> dict[str, Path]:
    """Write the named cases (default all) under `out`; returns case -> design file."""
    return {n: CASES[n].build(out / n) for n in (names or list(CASES))}


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print("usage: make_corpus.py OUT_DIR [CASE ...]", file=sys.stderr)
        sys.exit(2)
    for name, path in build(Path(sys.argv[1]), sys.argv[2:] or None).items():
        print(name, path)
