"""The validity check in one C++ call per state: the collision world mirrored into coal
(the FCL fork shipped with pinocchio) as a pinocchio `GeometryModel`.

`CollisionWorld` builds its objects with python-fcl; python-fcl runs every narrow-phase test
of a broad-phase query through a Python callback, which dominated the planner's time. Here
the same shapes (the same triangles, boxes, spheres and cylinders, placed identically) are
coal objects: static ones on pinocchio's universe joint, moving ones on the arm's joints of a
model rooted in the cell frame, and one collision pair per (moving, other) pair that is not
an allowed contact. `pin.computeCollisionsInParallel(1, broad_phase_pool, states, True, True)` then
does, for a batch of states in order, forward kinematics, the placements, coal's broad phase
(dynamic AABB tree) and the narrow phase of the listed pairs whose boxes overlap (the first
colliding state stops it) without returning to Python: ~14-19 us per valid state on the paper
cell against ~40 us with python-fcl's broad phase (~260 us for its all-pairs loop). It gives the same answer as python-fcl's
all-pairs test (tests/motion_planner/test_world.py, 300 random states).

The pool deep-copies the models (~4 ms on the paper cell), so a checker starts with a
broad-phase manager over its own models (`pin.computeCollisions(model, data, manager, q,
True)`, the same broad and narrow phase, ~0.2 ms to build, ~10 us more per state from
Python) and builds the pool once it has checked `POOL_AFTER` states: the twin's motion check
builds a world per trajectory and checks a few dozen states in it; a planning query checks
thousands. Static objects can be moved in place (`place_static`): the manager reads the
placements at every query; the pool, a copy, is dropped and rebuilt after `POOL_AFTER` more.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Sequence

import coal
import fcl
import numpy as np
import pinocchio as pin

from abilities.motion_planner.collision import bvh_mesh

_COAL: dict[int, tuple[fcl.CollisionGeometry, coal.CollisionGeometry]] = {}

POOL_AFTER = 200
"""States checked by one `CoalChecker` after which it builds its pool: the pool's deep copy
of the models costs about as much as ~200 states checked through the manager from Python
instead of in the pool's one C++ call."""


def _libgomp() -> ctypes.CDLL | None:
    name = ctypes.util.find_library("gomp")
    try:
        return ctypes.CDLL(name) if name else None
    except OSError:
        return None


_GOMP = _libgomp()
"""pinocchio's batch collision sets OpenMP's process-wide thread count to the one it is given;
`_batch` puts the previous value back so that other OpenMP users in the process keep theirs."""


def _batch(pool: object, states_t: np.ndarray) -> np.ndarray:
    """pinocchio's batch collision with one thread, stopping at the first colliding column."""
    if _GOMP is None:
        return pin.computeCollisionsInParallel(1, pool, states_t, True, True)
    before = _GOMP.omp_get_max_threads()
    try:
        return pin.computeCollisionsInParallel(1, pool, states_t, True, True)
    finally:
        if before != 1:
            _GOMP.omp_set_num_threads(before)


def coal_geometry(g: fcl.CollisionGeometry) -> coal.CollisionGeometry:
    """The coal twin of a python-fcl geometry (same dimensions [m], same triangles); cached
    per geometry object (the fcl meshes are cached per file, so are these)."""
    hit = _COAL.get(id(g))
    if hit is not None and hit[0] is g:
        return hit[1]
    out: coal.CollisionGeometry
    if isinstance(g, fcl.Box):
        out = coal.Box(*(float(s) for s in g.side))
    elif isinstance(g, fcl.Sphere):
        out = coal.Sphere(float(g.radius))
    elif isinstance(g, fcl.Cylinder):
        out = coal.Cylinder(float(g.radius), float(g.lz))
    elif isinstance(g, fcl.BVHModel):
        mesh = bvh_mesh(g)
        m = coal.BVHModelOBBRSS()
        m.beginModel(len(mesh.faces), len(mesh.vertices))
        m.addVertices(np.ascontiguousarray(mesh.vertices, dtype=float))
        m.addTriangles(np.ascontiguousarray(mesh.faces, dtype=np.int64))
        m.endModel()
        out = m
    else:
        raise TypeError(f"no coal twin for the fcl geometry {type(g).__name__}")
    _COAL[id(g)] = (g, out)
    return out


class CoalChecker:
    """Static objects (name, geometry, 4x4 cell pose), moving objects (name, geometry,
    pinocchio joint of `model`, 4x4 placement in that joint's frame) and the pairs to test
    (indices: moving i against static j, moving i against moving j)."""

    def __init__(self, model: pin.Model,
                 static: Sequence[tuple[str, fcl.CollisionGeometry, np.ndarray]],
                 moving: Sequence[tuple[str, fcl.CollisionGeometry, int, np.ndarray]],
                 world_pairs: Sequence[tuple[int, int]], self_pairs: Sequence[tuple[int, int]]) -> None:
        self.model = model
        gm = pin.GeometryModel()
        sid = [gm.addGeometryObject(pin.GeometryObject(f"static:{i}:{n}", 0, pin.SE3(m), coal_geometry(g)))
               for i, (n, g, m) in enumerate(static)]
        mid = [gm.addGeometryObject(pin.GeometryObject(f"moving:{i}:{n}", j, pin.SE3(m), coal_geometry(g)))
               for i, (n, g, j, m) in enumerate(moving)]
        for a, b in world_pairs:
            gm.addCollisionPair(pin.CollisionPair(mid[a], sid[b]))
        for a, b in self_pairs:
            gm.addCollisionPair(pin.CollisionPair(mid[a], mid[b]))
        self.geom_model = gm
        self._sid = sid
        self.pairs = len(gm.collisionPairs)
        # a broad-phase manager over these models (no copy: ~0.2 ms to build) for the first
        # POOL_AFTER states; then a pool (its own deep copy of the models, ~4 ms to build,
        # but ~10 us less per state, and batches in one call) for the rest
        self._data, self._gdata = model.createData(), pin.GeometryData(gm)
        self._manager = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(model, gm, self._gdata)
        self._pool: object | None = None
        self._checked = 0

    def place_static(self, i: int, pose: np.ndarray) -> None:
        """Move static object `i` to `pose` (4x4, cell frame): its placement changes in
        place; the broad phase reads it at the next query (a pool, a copy, is dropped)."""
        self.geom_model.geometryObjects[self._sid[i]].placement = pin.SE3(pose)
        self._pool = None
        self._checked = 0

    def valid(self, q: np.ndarray) -> bool:
        """True when no pair collides at `q` [rad]: broad phase (dynamic AABB tree), then
        the narrow phase of the listed pairs whose boxes overlap; the first collision stops."""
        self._checked += 1
        if self._pool is None and self._checked >= POOL_AFTER:
            self._pool = pin.BroadPhaseManagerPool_DynamicAABBTreeCollisionManager(self.model, self.geom_model, 1)
        if self._pool is not None:
            return not _batch(self._pool, np.asarray(q, dtype=float).reshape(-1, 1))[0]
        return not pin.computeCollisions(self.model, self._data, self._manager, np.asarray(q, dtype=float), True)

    def first_invalid(self, states: np.ndarray) -> int | None:
        """The index of the first row of `states` (N x 6) [rad] in collision, or None: the
        same test as `valid` on every row, in row order, stopping at the first colliding row
        (pinocchio's batch collision with one thread once the pool exists, else row by row
        through the manager)."""
        self._checked += len(states)
        if self._pool is None and self._checked >= POOL_AFTER:
            self._pool = pin.BroadPhaseManagerPool_DynamicAABBTreeCollisionManager(self.model, self.geom_model, 1)
        if self._pool is None:
            for i, q in enumerate(states):
                if pin.computeCollisions(self.model, self._data, self._manager, np.asarray(q, dtype=float), True):
                    return i
            return None
        hits = _batch(self._pool, np.asfortranarray(states.T))
        return int(np.argmax(hits)) if hits.any() else None
