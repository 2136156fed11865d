"""Compiled MuJoCo models of the twin's scene, and the replay's layout, kept between runs,
keyed by the content of their inputs (`docs/sim.md`, "Caches between runs").

Compiling the cell's scene (`scene.build_scene`) costs ~0.5 s, most of it MuJoCo decoding the
UR5e's visual OBJ meshes and building their bounding-volume trees; loading the compiled model
from MuJoCo's binary format (`mujoco.mj_saveModel`, `MjModel.from_binary_path`) ~0.1-0.2 s
(~51 MB for the paper cell; its poses-only twin ~0.1 MB). So the compiled model is kept in the
user's cache folder (`fcm.cache`, `scene-models`) under a SHA-256 of everything it is built
from (`scene_key`): the cell and the design as parsed (every field), the bytes of every mesh
file they name (the bytes, not the paths: a copy of the same files shares the entry), the UR5e
and 2F-85 URDFs with the bytes of every file they name, the `SceneOptions`, the source of the
modules that build the scene, and the versions of MuJoCo, trimesh, numpy and pinocchio.
Changing any of them is a new key, so an entry is never reused for other inputs.

An entry (`<key>.mjb`) is written atomically (`fcm.files.write_atomic`: a reader sees the
whole file or none, so concurrent runs do not see each other's half-written files); an entry
that MuJoCo does not load, or warns about while loading (a truncated or foreign file), is
removed and the model compiled again. The most recently used entries are kept, up to
`MAX_BYTES` in all. `replay_layout` keeps the replay's layout (JSON, `replay-layouts`) the same way.
`AUTO_ASSEMBLY_MESH_CACHE=0` turns these caches off, with the others of `fcm.cache`.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from fcm.cache import cache_folder, prune, touch
from fcm.cell import Cell
from fcm.design import Design
from fcm.files import write_atomic

if TYPE_CHECKING:
    from abilities.sim.scene import CellScene

CACHE_VERSION = 1
"""Part of every key: raise it when the cached content's meaning changes."""
MAX_BYTES = 256 * 2**20
"""Compiled models kept in the cache folder, in all (least recently used removed first; the
paper cell's full scene is ~51 MB, its poses-only one ~0.1 MB)."""
MAX_LAYOUT_BYTES = 64 * 2**20
"""Replay layouts kept (~2.3 MB each for the paper cell)."""
FOLDER = "scene-models"
"""The cache folder's name."""


class Key:
    """A SHA-256 of a scene's inputs, fed in order (each item length-prefixed)."""

    def __init__(self) -> None:
        self._h = hashlib.sha256(f"scene-model|{CACHE_VERSION}".encode())

    def add(self, label: str, data: bytes | str) -> None:
        raw = data.encode("utf-8") if isinstance(data, str) else data
        self._h.update(f"|{label}:{len(raw)}|".encode())
        self._h.update(raw)

    def add_file(self, label: str, path: Path) -> None:
        """The file's bytes, under `label` (OSError if it cannot be read). Not its path: the
        model depends on the content only, so a copy of the same inputs elsewhere (a test's
        temporary folder, another checkout) finds the same entry."""
        self.add(label, path.read_bytes())

    def hexdigest(self) -> str:
        return self._h.hexdigest()[:40]


URDF_FILE = re.compile(r'filename="([^"]+)"')


def add_urdf(key: Key, urdf: Path) -> None:
    """A URDF's text and every file it names (relative to its folder or `package://`-free absolute)."""
    text = urdf.read_text(encoding="utf-8")
    key.add(f"urdf {urdf.name}", text)
    for name in sorted(set(URDF_FILE.findall(text))):
        key.add_file(f"urdf file {name}", (urdf.parent / name.removeprefix("file://")).resolve())


def add_sources(key: Key, modules: Iterable[object]) -> None:
    """The source text of each module (`__file__`)."""
    for m in modules:
        f = getattr(m, "__file__", None)
        if f is None:
            raise OSError(f"module {m!r} has no source file")
        key.add_file(f"module {getattr(m, '__name__', '')}", Path(f))


def derived_key(key: str, what: str) -> str:
    """The key of something else computed from the same inputs as `key` (`what` names it)."""
    k = Key()
    k.add("derived from", key)
    k.add("what", what)
    return k.hexdigest()


def load(key: str) -> mujoco.MjModel | None:
    """The cached model of `key`, or None (no cache, no entry, or an entry MuJoCo refuses or
    warns about while loading: then it is removed, to be written again)."""
    folder = cache_folder(FOLDER)
    if folder is None:
        return None
    path = folder / f"{key}.mjb"
    if not path.is_file():
        return None
    warned: list[str] = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(warned.append)  # a truncated file warns (and fails); keep stderr clean
    try:
        model = mujoco.MjModel.from_binary_path(str(path))
    except ValueError:
        model = None
    except OSError:  # removed meanwhile (another process pruned it)
        return None
    finally:
        mujoco.set_mju_user_warning(previous)
    if model is None or warned:
        path.unlink(missing_ok=True)
        return None
    touch(path)  # most recently used
    return model


def save(key: str, model: mujoco.MjModel) -> None:
    """Keep `model` under `key` (atomic write; errors writing are ignored: the cache is optional)."""
    folder = cache_folder(FOLDER)
    if folder is None:
        return
    buf = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    try:
        write_atomic(folder / f"{key}.mjb", buf.tobytes())
        prune(folder, "*.mjb", MAX_BYTES)
    except OSError:
        pass


def scene_key(cell: Cell, design: Design | None, design_file: Path | None, options: object) -> str | None:
    """The key of `scene.build_scene(cell, design, design_file, options)`'s model, or None
    if an input cannot be read (then the scene is built, and reports the error itself)."""
    import airo_models
    import pinocchio
    import trimesh

    from abilities.motion_planner import collision, world
    from abilities.sim import fingers, scene
    from fcm import mesh, pose
    from fcm.limits import LimitConfigError, limits

    try:
        k = Key()
        k.add("versions", f"{mujoco.__version__}|{trimesh.__version__}|{np.__version__}|{pinocchio.__version__}")
        add_sources(k, (scene, fingers, collision, world, mesh, pose))
        k.add("options", repr(options))
        k.add("limits", repr(limits()))
        k.add("cell", cell.model_dump_json())
        base = cell.source.parent if cell.source else Path.cwd()
        for tool in cell.tools:
            if tool.mesh:
                k.add_file(f"tool mesh {tool.id}", (base / tool.mesh).resolve())
        add_urdf(k, Path(airo_models.get_urdf_path("ur5e")))
        add_urdf(k, Path(airo_models.get_urdf_path("robotiq_2f_85")))
        if design is not None:
            dfile = design_file or design.source
            if dfile is None:
                return None
            k.add("design", design.model_dump_json())
            for p in design.parts:
                k.add_file(f"part mesh {p.id}", mesh.mesh_path(Path(dfile), p))
    except (OSError, ValueError, LimitConfigError):
        return None
    return k.hexdigest()


LAYOUTS = "replay-layouts"
"""The cache folder of the replay's layouts (`recording.replay_layout`, JSON)."""
LAYOUT_FIELDS = ("meshes", "geoms", "bodies", "camera", "body_ids", "moving_ids")


def replay_layout(scene_key: str | None, full: Callable[[], CellScene], mesh_faces: int) -> dict[str, Any]:
    """`recording.replay_layout(full(), mesh_faces)`, kept between runs under a key derived
    from `scene_key` (the full scene's inputs, `CellScene.inputs_key`), the face count and the
    source of the modules that make the layout; `full` is called only when it is not there
    (or unreadable: then computed and written again). `scene_key` None: no cache."""
    import fast_simplification
    import trimesh

    from abilities.sim import failure, recording, render

    folder = None if scene_key is None else cache_folder(LAYOUTS)
    path = None
    if folder is not None:
        k = Key()
        k.add("scene", scene_key or "")
        k.add("layout", f"{recording.REPLAY_VERSION}|{mesh_faces}|{trimesh.__version__}|"
                        f"{getattr(fast_simplification, '__version__', '')}")
        try:
            add_sources(k, (recording, render, failure))
        except OSError:
            folder = None
        path = None if folder is None else folder / f"{k.hexdigest()}.json"
    if path is not None:
        try:
            lay = json.loads(path.read_text(encoding="utf-8"))
            if isinstance(lay, dict) and all(f in lay for f in LAYOUT_FIELDS):
                touch(path)
                return lay
        except (OSError, ValueError):
            pass  # not there, or not readable: computed (and written) again
    lay = recording.replay_layout(full(), mesh_faces)
    if path is not None:
        try:
            write_atomic(path, json.dumps(lay))
            prune(path.parent, "*.json", MAX_LAYOUT_BYTES)
        except OSError:
            pass
    return lay
