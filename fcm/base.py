"""Common base for FCM models: strict (unknown fields are errors), JSON-friendly."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr

Identifier = Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.:\-+]+$")]
"""An id: letters, digits and `_ . : - +` (no spaces)."""

Vector3 = tuple[float, float, float]


class FCMModel(BaseModel):
    """Base of every Factory Control Model object."""

    model_config = ConfigDict(extra="forbid", frozen=False, validate_assignment=True)

    _source: Path | None = PrivateAttr(default=None)

    @property
    def source(self) -> Path | None:
        """The file this object was loaded from, if any (relative paths resolve against it)."""
        return self._source
