"""Liaison graph: which parts of a design are joined.

Nodes are part ids (design order). An edge joins two parts that some design joint connects;
its `joints` attribute lists those joint ids (fasteners make joints, they are not parts).
A design without joints gets its liaisons inferred from contact: two parts are joined where
their placed meshes touch or interlock within `tolerance` (design units), measured with
python-fcl on the real meshes; such edges have `joints == []` and `inferred=True`.
A disconnected graph is bad input (`PlanningInputError` naming the separate groups).
"""

from __future__ import annotations

from pathlib import Path

import fcl
import networkx as nx
import numpy as np
import trimesh

from fcm.design import Design
from fcm.mesh import part_mesh
from planning.errors import PlanningInputError

DEFAULT_CONTACT_RATIO = 0.01
"""Default contact tolerance: this fraction of the smallest part's bounding-box diagonal."""


def fcl_model(mesh: trimesh.Trimesh) -> fcl.BVHModel:
    """An fcl BVH (OBB-RSS) model of a triangle mesh, same units as the mesh."""
    model = fcl.BVHModel()
    model.beginModel(len(mesh.faces), len(mesh.vertices))
    model.addSubModel(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int32))
    model.endModel()
    return model


def _design_file(design: Design, design_file: Path | None) -> Path:
    path = design_file if design_file is not None else design.source
    if path is None:
        raise PlanningInputError(design.name, "the design has no file, so its meshes cannot be found (pass design_file)")
    return Path(path)


def placed_meshes(design: Design, design_file: Path | None = None) -> dict[str, trimesh.Trimesh]:
    """Each part's mesh in the assembly frame [m]."""
    path = _design_file(design, design_file)
    return {p.id: part_mesh(design, path, p, placed=True) for p in design.parts}


def default_tolerance(meshes: dict[str, trimesh.Trimesh], scale: float) -> float:
    """The default contact tolerance [design units]: 1 % of the smallest part's bbox diagonal."""
    diag = min(float(np.linalg.norm(m.bounds[1] - m.bounds[0])) for m in meshes.values())
    return DEFAULT_CONTACT_RATIO * diag / scale


def infer_contacts(meshes: dict[str, trimesh.Trimesh], tolerance_m: float) -> list[tuple[str, str, float]]:
    """Part pairs whose meshes are within `tolerance_m` [m] (touching or interlocking),
    with their distance [m] (0 where the surfaces intersect)."""
    ids = list(meshes)
    objs = {i: fcl.CollisionObject(fcl_model(meshes[i]), fcl.Transform()) for i in ids}
    lo = {i: meshes[i].bounds[0] - tolerance_m for i in ids}
    hi = {i: meshes[i].bounds[1] + tolerance_m for i in ids}
    out: list[tuple[str, str, float]] = []
    for a_i, a in enumerate(ids):
        for b in ids[a_i + 1:]:
            if np.any(lo[a] > hi[b]) or np.any(lo[b] > hi[a]):
                continue
            res = fcl.DistanceResult()
            d = fcl.distance(objs[a], objs[b], fcl.DistanceRequest(), res)
            d = max(float(d), 0.0)
            if d <= tolerance_m:
                out.append((a, b, d))
    return out


def liaison_graph(design: Design, design_file: Path | None = None, tolerance: float | None = None) -> nx.Graph:
    """The liaison graph of a design (see the module docstring).

    `tolerance` [design units] applies to contact inference only (designs without joints);
    by default it is 1 % of the smallest part's bounding-box diagonal. The graph's
    `graph["inferred"]` is True when contacts were inferred, `graph["tolerance"]` the
    tolerance used [design units].
    """
    g = nx.Graph(design=design.name, inferred=not design.joints, tolerance=None)
    for p in design.parts:
        g.add_node(p.id)
    if design.joints:
        for j in design.joints:
            a, b = j.parts
            if g.has_edge(a, b):
                g.edges[a, b]["joints"].append(j.id)
            else:
                g.add_edge(a, b, joints=[j.id], inferred=False)
        return g
    if len(design.parts) < 2:
        return g
    meshes = placed_meshes(design, design_file)
    scale = design.unit_scale
    tol = default_tolerance(meshes, scale) if tolerance is None else float(tolerance)
    if tol < 0:
        raise PlanningInputError(str(_design_file(design, design_file)), f"contact tolerance must be >= 0, got {tol:g}")
    g.graph["tolerance"] = tol
    for a, b, d in infer_contacts(meshes, tol * scale):
        g.add_edge(a, b, joints=[], inferred=True, distance=d / scale)
    return g


class DisconnectedGraph(PlanningInputError):
    """The liaison graph falls apart into `groups` (lists of part ids, design order)."""

    def __init__(self, file: str, groups: list[list[str]], how: str) -> None:
        self.groups = groups
        text = "; ".join("{" + ", ".join(c) + "}" for c in groups)
        super().__init__(file, f"liaison graph is disconnected: no {how} join these {len(groups)} groups of parts: {text}")


def check_connected(graph: nx.Graph, file: str) -> None:
    """Raise `DisconnectedGraph` (a `PlanningInputError`) naming the separate groups of parts if `graph` is disconnected."""
    if graph.number_of_nodes() == 0:
        raise PlanningInputError(file, "the design has no parts")
    if nx.is_connected(graph):
        return
    order = {n: i for i, n in enumerate(graph.nodes)}
    groups = sorted((sorted(c, key=order.__getitem__) for c in nx.connected_components(graph)), key=lambda c: order[c[0]])
    how = "contacts (inferred)" if graph.graph.get("inferred") else "joints"
    raise DisconnectedGraph(file, groups, how)
