"""Write the bracket assembly as STEP (AP214, mm, with names and colours) and as GLB.

    python examples/cad_bracket/make_cad.py [OUT_DIR]

The assembly (mm; assembly frame at the centre of the base plate's bottom face, z up):
- `base` (`plate_base_160x80x10`): 160 x 80 x 10, two M5 holes (5 mm, through) at
  (-40, -10) and (40, 10), a press-fit bore 8 mm x 8 mm deep at the centre;
- sub-assembly `risers` (placed 10 mm up) with two instances of `standoff_20x40x15`
  (20 x 40 x 15, an M5 clearance hole 5.5 mm at (0, -10) local): `riser_1` at x -40 and
  `riser_2` at x 40 turned 180 degrees about z (its hole at (40, 10));
- `screw_1`, `screw_2`: `ISO4762_M5x20` modelled as solids (head 8.5 x 5, shank 5 x 20),
  heads on the risers' tops, shanks 5 mm into the base;
- `pin` (`dowel_pin_8x30`): 8 x 30, pressed 8 mm into the base's bore (22 mm stand out: a
  2F-85 closed on 8 mm reaches 13.2 mm past its TCP, so the fingers clear the plate only on
  a pin that stands out further than that).

`write_step(...)` and `write_glb(...)` are also used by the tests for their bad inputs.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut, BRepAlgoAPI_Fuse
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
from OCP.gp import gp_Ax1, gp_Ax2, gp_Dir, gp_Pln, gp_Pnt, gp_Trsf, gp_Vec
from OCP.IFSelect import IFSelect_RetDone
from OCP.Interface import Interface_Static
from OCP.Quantity import Quantity_Color, Quantity_TOC_RGB
from OCP.STEPCAFControl import STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_AsIs
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDocStd import TDocStd_Document
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS_Shape
from OCP.XCAFApp import XCAFApp_Application
from OCP.XCAFDoc import XCAFDoc_ColorGen, XCAFDoc_DocumentTool

from planning.cad.brep import quiet, tessellate


def box(x0: float, y0: float, z0: float, dx: float, dy: float, dz: float) -> TopoDS_Shape:
    return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), dx, dy, dz).Shape()


def cyl(x: float, y: float, z0: float, r: float, h: float) -> TopoDS_Shape:
    """A cylinder of radius `r` along +z from (x, y, z0), height `h` [mm]."""
    return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z0), gp_Dir(0, 0, 1)), r, h).Shape()


def cut(a: TopoDS_Shape, *tools: TopoDS_Shape) -> TopoDS_Shape:
    for t in tools:
        a = BRepAlgoAPI_Cut(a, t).Shape()
    return a


def base_plate() -> TopoDS_Shape:
    """Local frame at the box centre (z -5..5)."""
    plate = box(-80, -40, -5, 160, 80, 10)
    return cut(plate, cyl(-40, -10, -6, 2.5, 12), cyl(40, 10, -6, 2.5, 12), cyl(0, 0, -3, 4.0, 9))


def riser() -> TopoDS_Shape:
    """Local frame at the box centre (z -7.5..7.5)."""
    return cut(box(-10, -20, -7.5, 20, 40, 15), cyl(0, -10, -8.5, 2.75, 17))


def screw_m5x20() -> TopoDS_Shape:
    """Local frame at the head's underside on the axis; shank along -z."""
    return BRepAlgoAPI_Fuse(cyl(0, 0, -20, 2.5, 20), cyl(0, 0, 0, 4.25, 5)).Shape()


def dowel_pin() -> TopoDS_Shape:
    """Local frame 8 mm above the pressed end, at the bore's entry when assembled (z -8..22)."""
    return cyl(0, 0, -8, 4.0, 30)


def two_blocks() -> TopoDS_Shape:
    """One product holding two separate solids (a multi-body part)."""
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound

    comp = TopoDS_Compound()
    builder = BRep_Builder()
    builder.MakeCompound(comp)
    builder.Add(comp, box(-30, -5, 0, 10, 10, 10))
    builder.Add(comp, box(20, -5, 0, 10, 10, 10))
    return comp


def flat_square() -> TopoDS_Shape:
    """A face with no volume (a bad input)."""
    return BRepBuilderAPI_MakeFace(gp_Pln(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), -10, 10, -10, 10).Shape()


def placement(x: float, y: float, z: float, yaw_deg: float = 0.0) -> gp_Trsf:
    t = gp_Trsf()
    t.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), math.radians(yaw_deg))
    m = gp_Trsf()
    m.SetTranslation(gp_Vec(x, y, z))
    return m.Multiplied(t)


@dataclass
class Node:
    """An assembly node: a leaf (`shape`, `model`) or a sub-assembly (`children`)."""

    name: str
    place: gp_Trsf
    shape: TopoDS_Shape | None = None
    model: str = ""
    colour: tuple[float, float, float] | None = None
    children: list[Node] = field(default_factory=list)


GREY, BLUE, BLACK, STEEL = (0.7, 0.7, 0.72), (0.2, 0.35, 0.8), (0.1, 0.1, 0.1), (0.55, 0.55, 0.6)


def bracket() -> Node:
    """The bracket assembly (see the module docstring), mm."""
    base, rs, sc, pin = base_plate(), riser(), screw_m5x20(), dowel_pin()
    risers = Node("risers", placement(0, 0, 10), children=[
        Node("riser_1", placement(-40, 0, 7.5), rs, "standoff_20x40x15", BLUE),
        Node("riser_2", placement(40, 0, 7.5, 180.0), rs, "standoff_20x40x15", BLUE),
    ])
    return Node("bracket", gp_Trsf(), children=[
        Node("base", placement(0, 0, 5), base, "plate_base_160x80x10", GREY),
        risers,
        Node("screw_1", placement(-40, -10, 25), sc, "ISO4762_M5x20", BLACK),
        Node("screw_2", placement(40, 10, 25), sc, "ISO4762_M5x20", BLACK),
        Node("pin", placement(0, 0, 10), pin, "dowel_pin_8x30", STEEL),
    ])


def write_step(root: Node, path: Path, unit: str = "MM", schema: str = "AP214IS") -> None:
    """Write `root` as a STEP assembly (`schema`: AP203, AP214IS, AP242DIS) in `unit` (MM, M,
    INCH): one product per distinct shape, names on products and instances, colours on
    products."""
    quiet()
    app = XCAFApp_Application.GetApplication_s()
    doc = TDocStd_Document(TCollection_ExtendedString("XmlXCAF"))
    app.InitDocument(doc)
    shapes = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    colours = XCAFDoc_DocumentTool.ColorTool_s(doc.Main())
    labels: dict[int, object] = {}

    def add(node: Node) -> object:
        if node.shape is None:
            lbl = shapes.NewShape()
            TDataStd_Name.Set_s(lbl, TCollection_ExtendedString(node.name))
            for child in node.children:
                comp = shapes.AddComponent(lbl, add(child), TopLoc_Location(child.place))
                TDataStd_Name.Set_s(comp, TCollection_ExtendedString(child.name))
            return lbl
        key = id(node.shape)
        if key not in labels:
            lbl = shapes.AddShape(node.shape, False)
            TDataStd_Name.Set_s(lbl, TCollection_ExtendedString(node.model))
            if node.colour is not None:
                colours.SetColor(lbl, Quantity_Color(*node.colour, Quantity_TOC_RGB), XCAFDoc_ColorGen)
            labels[key] = lbl
        return labels[key]

    add(root)
    shapes.UpdateAssemblies()
    Interface_Static.SetCVal_s("write.step.unit", unit)
    Interface_Static.SetCVal_s("write.step.schema", schema)
    writer = STEPCAFControl_Writer()
    writer.SetNameMode(True)
    writer.SetColorMode(True)
    writer.Transfer(doc, STEPControl_AsIs)
    path.parent.mkdir(parents=True, exist_ok=True)
    if writer.Write(str(path)) != IFSelect_RetDone:
        raise OSError(f"cannot write {path}")


def _trsf_matrix(t: gp_Trsf) -> np.ndarray:
    m = np.eye(4)
    for i in range(3):
        for j in range(4):
            m[i, j] = t.Value(i + 1, j + 1)
    return m


def write_glb(root: Node, path: Path) -> None:
    """Write `root` as a glTF binary scene in metres (the glTF unit): nested nodes, one mesh
    per distinct shape shared by its instances, base colours as materials."""
    import trimesh
    from trimesh.visual.material import PBRMaterial

    scene = trimesh.Scene()
    meshes: dict[int, str] = {}

    def add(node: Node, parent: str) -> None:
        m = _trsf_matrix(node.place)
        m[:3, 3] *= 0.001
        if node.shape is None:
            scene.graph.update(frame_from=parent, frame_to=node.name, matrix=m)
            for child in node.children:
                add(child, node.name)
            return
        key = id(node.shape)
        if key not in meshes:
            mesh = tessellate(node.shape, 0.05, 0.001)
            if node.colour is not None:
                rgba = [*node.colour, 1.0]
                mesh.visual = trimesh.visual.TextureVisuals(material=PBRMaterial(baseColorFactor=rgba))
            scene.add_geometry(mesh, geom_name=node.model, node_name=f"{node.name}", parent_node_name=parent, transform=m)
            meshes[key] = node.model
        else:
            scene.graph.update(frame_from=parent, frame_to=node.name, matrix=m, geometry=meshes[key])

    add(root, str(scene.graph.base_frame))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(scene.export(file_type="glb"))


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).parent
    root = bracket()
    write_step(root, out / "bracket.step")
    write_glb(root, out / "bracket.glb")
    print(f"wrote {out / 'bracket.step'} and {out / 'bracket.glb'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
