"""Sampling the twin on its simulated clock, and the replay recording of a run.

The sim backend advances its clock from one call's end to the next (`SimBackend.wait_next`).
`Samplers` keeps a set of `Sampler`s, each with its own rate [Hz] of *simulated* time, and
when the clock moves from `t0` to `t1` it calls each sampler at every tick `k / rate` in
`(t0, t1]`, with the MuJoCo scene synchronised with the twin at that tick. Samplers:

* `PoseRecorder` (here): the pose of every moving body (robot links, tools, parts, screws)
  per tick, and once the geometry of the scene (meshes decimated), for the HTML report's
  3D replay (`replay()` is a JSON-serialisable dict, see `docs/sim.md`);
* `abilities.sim.video.VideoRecorder`: frames of the framing camera into an MP4;
* `abilities.sim.video.LiveViewer`: MuJoCo's passive viewer following the run.
"""

from __future__ import annotations

import base64
import hashlib
import math
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np
import trimesh

from abilities.sim.failure import PART_COLOURS
from abilities.sim.render import framing_view
from abilities.sim.scene import HIDDEN, CellScene
from fcm.cache import cache_folder, load_arrays, save_arrays

REPLAY_VERSION = 1
"""Version of the dict `PoseRecorder.replay` returns."""
REPLAY_RATE = 20.0
"""Default sampling rate of the replay [Hz of simulated time]."""
REPLAY_MESH_FACES = 1500
"""Meshes of the replay are decimated towards this many triangles each (quadric decimation
stops earlier on meshes of many small pieces: the UR5e upper arm keeps ~8,600 of 40,120)."""

GEOM_KINDS = {0: "plane", 2: "sphere", 3: "capsule", 4: "ellipsoid", 5: "cylinder", 6: "box", 7: "mesh"}


class Sampler(Protocol):
    """Something that looks at the twin at regular ticks of simulated time."""

    rate: float
    """Ticks per second of simulated time [Hz]."""

    def sample(self, t: float, scene: CellScene) -> None:
        """The scene is the twin at simulated time `t` [s] (after `mj_forward`)."""

    def close(self) -> None:
        """The run ended (write files, close windows)."""


class Samplers:
    """Samplers driven by a simulated clock; `sync(scene, t)` puts the twin at `t` into the scene."""

    def __init__(self, scene: Callable[[], CellScene], sync: Callable[[CellScene, float], None]) -> None:
        self._scene, self._sync = scene, sync
        self.samplers: list[Sampler] = []
        self._next: list[int] = []

    def __bool__(self) -> bool:
        return bool(self.samplers)

    def add(self, sampler: Sampler, now: float = 0.0) -> None:
        """Tick `sampler` from `now` [s] on (the tick at `now` included)."""
        self.samplers.append(sampler)
        self._next.append(int(np.ceil(now * sampler.rate - 1e-9)))

    def skip_to(self, t: float) -> None:
        """The clock was set to `t` [s] (a resumed run): tick from `t` on, not from 0."""
        self._next = [max(k, int(np.ceil(t * s.rate - 1e-9))) for s, k in zip(self.samplers, self._next, strict=True)]

    def advance(self, t1: float, inclusive: bool = False) -> None:
        """Every tick before `t1` [s] (and at `t1` if `inclusive`) not ticked yet, in time order.

        The clock has just moved to `t1`: the twin between the previous time and `t1` is as
        the calls started so far make it; what starts at `t1` itself is not known yet, so the
        tick at `t1` waits for the next move (or the end of the run)."""
        if not self.samplers:
            return
        scene = self._scene()
        limit = t1 + 1e-9 if inclusive else t1 - 1e-9
        while True:
            due = [(k / s.rate, i) for i, (s, k) in enumerate(zip(self.samplers, self._next, strict=True))
                   if k / s.rate <= limit]
            if not due:
                return
            t, _ = min(due)
            self._sync(scene, t)
            for tk, i in due:
                if abs(tk - t) <= 1e-9:
                    self.samplers[i].sample(t, scene)
                    self._next[i] += 1

    def close(self, t: float) -> None:
        """The run ended at `t` [s]: the ticks up to `t`, one more at `t` for samplers whose
        last tick was earlier, then `close()`."""
        if not self.samplers:
            return
        self.advance(t, inclusive=True)
        scene = self._scene()
        self._sync(scene, t)
        for s, k in zip(self.samplers, self._next, strict=True):
            if (k - 1) / s.rate < t - 1e-9:
                s.sample(t, scene)
        for s in self.samplers:
            s.close()


def b64(a: np.ndarray, dtype: type) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode("ascii")


def _mesh(scene: CellScene, k: int, faces: int, done: dict[bytes, tuple[str, str]] | None = None) -> dict[str, Any]:
    """Mesh `k` of the scene, decimated towards `faces` triangles; `done`: the meshes already
    exported in this replay by content (both robots carry the same link meshes: decimated once)."""
    m = scene.model
    v = m.mesh_vert[m.mesh_vertadr[k]:m.mesh_vertadr[k] + m.mesh_vertnum[k]]
    f = m.mesh_face[m.mesh_faceadr[k]:m.mesh_faceadr[k] + m.mesh_facenum[k]]
    key = hashlib.sha256(np.ascontiguousarray(v).tobytes() + b"|" + np.ascontiguousarray(f).tobytes()).digest()
    if done is not None and key in done:
        verts, tris = done[key]
    else:
        if len(f) > faces:
            v, f = decimated(v, f, faces)
        verts, tris = b64(v, np.float32), b64(f, np.uint32)
        if done is not None:
            done[key] = (verts, tris)
    return {"name": m.mesh(k).name, "vertices": verts, "faces": tris}


def decimated(v: np.ndarray, f: np.ndarray, faces: int) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of the mesh (`v`, `f`) decimated towards `faces` triangles
    (trimesh's quadric decimation, ~0.1-0.2 s for a UR5e link). The result depends only on
    the input, so it is kept between runs in the user's cache folder, keyed by a SHA-256
    of the input, the face count and the versions of trimesh and fast_simplification (an
    unreadable or missing entry is computed again; `AUTO_ASSEMBLY_MESH_CACHE=0`: no cache)."""
    folder = cache_folder("replay-meshes")
    key = ""
    if folder is not None:
        import fast_simplification

        h = hashlib.sha256(np.ascontiguousarray(v).tobytes() + b"|" + np.ascontiguousarray(f).tobytes())
        h.update(f"|{faces}|{trimesh.__version__}|{getattr(fast_simplification, '__version__', '')}".encode())
        key = h.hexdigest()[:32]
        hit = load_arrays(folder, key, ("v", "f"))
        if hit is not None:
            return hit[0], hit[1]
    tm = trimesh.Trimesh(v, f, process=True).simplify_quadric_decimation(face_count=faces)
    out_v, out_f = np.asarray(tm.vertices), np.asarray(tm.faces)
    save_arrays(folder, key, v=out_v, f=out_f)  # (folder None: no cache)
    return out_v, out_f


class PoseRecorder:
    """The poses of the scene's moving bodies at `rate` [Hz] of simulated time.

    `layout`: `replay_layout` of the full scene, computed before (`cached_layout`); then
    `scene` may be the poses-only scene of the same inputs (`build_scene(poses_only=True)`:
    the same bodies, so the same poses), and is what the recorder is then sampled on."""

    def __init__(self, scene: CellScene, rate: float = REPLAY_RATE, mesh_faces: int = REPLAY_MESH_FACES,
                 layout: dict[str, Any] | None = None) -> None:
        self.rate, self.mesh_faces = rate, mesh_faces
        lay = replay_layout(scene, mesh_faces) if layout is None else layout
        self.moving: list[int] = list(lay["moving_ids"])
        self.times: list[float] = []
        self._poses: list[np.ndarray] = []
        scene.forward()
        d = scene.data
        bodies = [{"name": b["name"], "moving": b["moving"], "pose": _r([*d.xpos[i], *d.xquat[i]])}
                  for i, b in zip(lay["body_ids"], lay["bodies"], strict=True)]
        self._geometry = {"meshes": lay["meshes"], "geoms": lay["geoms"], "bodies": bodies, "camera": lay["camera"]}

    def sample(self, t: float, scene: CellScene) -> None:
        d = scene.data
        self.times.append(t)
        self._poses.append(np.concatenate([d.xpos[self.moving], d.xquat[self.moving]], axis=1))

    def close(self) -> None:
        pass

    def replay(self) -> dict[str, Any]:
        """`version`, `rate` [Hz], `times` [s] (T ticks), `meshes` (float32 vertices [m] and
        uint32 triangles, base64), `geoms` (body index, kind, MuJoCo size, local pose, rgba,
        mesh index), `bodies` (name, whether it moves, pose at the start) and `tracks`:
        base64 float32 of T x B x 7 (x, y, z [m], qw, qx, qy, qz) for the B moving bodies
        in the order of `moving` (indices into `bodies`). A body parked at z < `hidden_z` is hidden.
        `camera`: the framing view as the player's orbit camera (`target` [m], `dist` [m],
        `az`, `el` [rad] of the eye around the target). Parts have the failure picture's colours."""
        g = self._geometry
        poses = np.stack(self._poses) if self._poses else np.zeros((0, len(self.moving), 7))
        names = [b["name"] for b in g["bodies"]]
        moving = [names.index(n) for n in (b["name"] for b in g["bodies"] if b["moving"])]
        return {"version": REPLAY_VERSION, "rate": self.rate, "times": _r(self.times, 4), **g,
                "moving": moving, "tracks": b64(poses, np.float32), "hidden_z": float(HIDDEN.position[2]) + 1.0}


def replay_layout(scene: CellScene, mesh_faces: int = REPLAY_MESH_FACES) -> dict[str, Any]:
    """What the replay keeps of the (full) scene besides poses: `meshes` (decimated towards
    `mesh_faces` triangles each), `geoms`, `bodies` (name, moving) and `camera` as `replay()`
    gives them, and `body_ids`, `moving_ids` (the model's body indices of `bodies` and of the
    moving ones). JSON-serialisable; depends only on the scene's inputs."""
    m = scene.model
    geoms = [g for g in range(m.ngeom) if _shown(scene, g)]
    with_geoms = sorted({int(m.geom_bodyid[g]) for g in geoms})
    moving = [b for b in with_geoms if m.body_weldid[b] != 0 or m.body_mocapid[b] >= 0]
    meshes: dict[int, int] = {}
    exported: dict[bytes, tuple[str, str]] = {}
    out_meshes: list[dict[str, Any]] = []
    out_geoms: list[dict[str, Any]] = []
    colours = {} if scene.design is None else \
        {f"part/{p.id}": PART_COLOURS[i % len(PART_COLOURS)] for i, p in enumerate(scene.design.parts)}
    for g in geoms:
        kind = GEOM_KINDS[int(m.geom_type[g])]
        body_name = m.body(int(m.geom_bodyid[g])).name
        rgba = (*colours[body_name], 1.0) if body_name in colours else scene.rgba.get(g, m.geom_rgba[g])
        entry: dict[str, Any] = {"body": with_geoms.index(int(m.geom_bodyid[g])), "kind": kind,
                                 "name": m.geom(g).name, "size": _r(m.geom_size[g]),
                                 "pos": _r(m.geom_pos[g]), "quat": _r(m.geom_quat[g]),
                                 "rgba": _r(rgba, 3)}
        if kind == "mesh":
            k = int(m.geom_dataid[g])
            if k not in meshes:
                meshes[k] = len(out_meshes)
                out_meshes.append(_mesh(scene, k, mesh_faces, exported))
            entry["mesh"] = meshes[k]
        out_geoms.append(entry)
    view = framing_view(scene)
    camera = {"target": list(view.lookat or (0.0, 0.0, 0.0)), "dist": view.distance,
              "az": math.radians(view.azimuth + 180.0), "el": math.radians(-view.elevation)}
    return {"meshes": out_meshes, "geoms": out_geoms, "bodies": [{"name": m.body(b).name, "moving": b in moving}
                                                                 for b in with_geoms],
            "camera": camera, "body_ids": with_geoms, "moving_ids": moving}


def _shown(scene: CellScene, g: int) -> bool:
    """Geoms that are drawn: visible groups, not fully transparent (hidden mocap geoms count)."""
    m = scene.model
    alpha = scene.rgba[g][3] if g in scene.rgba else m.geom_rgba[g][3]
    return bool(m.geom_group[g] <= 2 and alpha > 0.0 and int(m.geom_type[g]) in GEOM_KINDS)


def _r(v: Any, digits: int = 6) -> list[float]:
    return [round(float(x), digits) for x in v]
