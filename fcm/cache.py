"""The user's cache of derived geometry, kept between runs (compiled scenes, decimated and loaded meshes).

Each kind of entry has its own folder `$XDG_CACHE_HOME/auto-assembly/<name>` (else
`~/.cache/auto-assembly/<name>`), created with mode 0700 and used only if it is the user's and
nobody else may write to it. Entries are named by a hash of everything they are computed from,
so an entry is never served for other inputs; they are written atomically
(`fcm.files.write_atomic`), so a concurrent reader sees a whole entry or none, and an entry that
cannot be read is computed again. `AUTO_ASSEMBLY_MESH_CACHE=0` turns every such cache off.
"""

from __future__ import annotations

import io
import os
import re
import zipfile
from pathlib import Path

import numpy as np

from fcm.files import write_atomic

SWITCH = "AUTO_ASSEMBLY_MESH_CACHE"
"""Environment variable: "0" turns the caches of derived geometry off."""


def enabled() -> bool:
    """False when `AUTO_ASSEMBLY_MESH_CACHE=0`."""
    return os.environ.get(SWITCH) != "0"


def cache_folder(name: str) -> Path | None:
    """`name` in the user's own cache folder (created with mode 0700), or None if the cache is
    off, there is no such folder, it is not the user's, or others may write to it."""
    if not enabled():
        return None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = Path(base) / "auto-assembly" / name
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = folder.stat()
        if st.st_uid != os.getuid() or st.st_mode & 0o022:
            return None
    except OSError:
        return None
    return folder


def load_arrays(folder: Path | None, key: str, names: tuple[str, ...]) -> tuple[np.ndarray, ...] | None:
    """The arrays `names` of entry `key.npz` in `folder`, or None if there is none or it cannot
    be read (not an npz, a name missing)."""
    if folder is None:
        return None
    try:
        with np.load(folder / f"{key}.npz", allow_pickle=False) as z:
            return tuple(z[n] for n in names)
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        return None


def save_arrays(folder: Path | None, key: str, **arrays: np.ndarray) -> None:
    """Write entry `key.npz` in `folder` atomically (errors are ignored: the cache is optional)."""
    if folder is None:
        return
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    try:
        write_atomic(folder / f"{key}.npz", buf.getvalue())
    except OSError:
        pass


def mesh_file_key(path: Path, kind: str) -> str | None:
    """A SHA-256 naming what a mesh file loads to: `kind` (the loader and its options), the
    trimesh version, the file's suffix (its format) and bytes, and for an OBJ the bytes of the
    material files it names (`mtllib`) and of the images those name (`map_*`), which trimesh
    reads with it. Not the file's folder: a copy loads the same. None if the file cannot be
    read (the loader then reports it)."""
    import hashlib

    import trimesh

    h = hashlib.sha256(f"{kind}|{trimesh.__version__}|{path.suffix.lower()}|".encode())
    try:
        data = path.read_bytes()
    except OSError:
        return None
    h.update(data)
    if path.suffix.lower() == ".obj":
        for mtl in _named(path.parent, data, (b"mtllib",)):
            h.update(f"|{mtl.name}|".encode())
            try:
                text = mtl.read_bytes()
            except OSError:
                continue  # a missing material file: trimesh loads without it, as keyed
            h.update(text)
            for image in _named(mtl.parent, text, (b"map_",)):
                h.update(f"|{image.name}|".encode())
                try:
                    h.update(image.read_bytes())
                except OSError:
                    pass
    return h.hexdigest()[:40]


def _named(folder: Path, text: bytes, prefixes: tuple[bytes, ...]) -> list[Path]:
    """Files named on the lines of `text` starting with one of `prefixes` (the last word)."""
    words = b"|".join(re.escape(p) + (rb"\S*" if p.endswith(b"_") else b"") for p in prefixes)
    out = []
    for line in re.findall(rb"^[ \t]*(?:" + words + rb")[ \t]+(.*)$", text, re.M):
        if line.split():
            out.append(folder / line.split()[-1].decode("utf-8", errors="replace"))
    return out


def prune(folder: Path, pattern: str, max_bytes: int) -> None:
    """Remove the least recently used (modified) entries matching `pattern` in `folder` beyond
    `max_bytes` in all (the most recent one is always kept); errors are ignored."""
    entries = []
    for p in folder.glob(pattern):
        try:
            st = p.stat()
        except OSError:
            continue
        entries.append((st.st_mtime, st.st_size, p))
    total = 0
    for k, (_t, size, p) in enumerate(sorted(entries, key=lambda e: e[0], reverse=True)):
        total += size
        if k > 0 and total > max_bytes:
            p.unlink(missing_ok=True)


def touch(path: Path) -> None:
    """Mark an entry as just used (its modification time), for `prune`."""
    try:
        os.utime(path)
    except OSError:
        pass
