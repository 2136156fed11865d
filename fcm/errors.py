"""Typed errors for bad FCM input; each names the file, the place and what was expected."""

from __future__ import annotations

from pathlib import Path


class FCMError(Exception):
    """Bad input in an FCM file. `str()` is the one-line message users see."""

    def __init__(self, file: str | Path, place: str, message: str) -> None:
        self.file = str(file)
        self.place = place
        self.message = message
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = f"{self.file}: {self.place}: " if self.place else f"{self.file}: "
        return where + self.message


def json_path(loc: tuple[int | str, ...]) -> str:
    """('parts', 2, 'mesh') -> 'parts[2].mesh'."""
    out = ""
    for item in loc:
        if isinstance(item, int):
            out += f"[{item}]"
        else:
            out += ("." if out else "") + str(item)
    return out or "(top level)"
