"""What an arm's calls raise (`abilities.ur.arm`): refused or failed (`ArmError` and its
kinds), cancelled with its branch, or aborted by a fault that halted the cell."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from abilities.ur.safety import Fault


class ArmError(RuntimeError):
    """The arm refused or failed: `robot` and what happened."""

    def __init__(self, robot: str, message: str) -> None:
        super().__init__(f"robot '{robot}': {message}")
        self.robot = robot


class ArmUnreachable(ArmError, ConnectionError):
    """The controller at the arm's address cannot be reached (an OSError: plvm exits 2)."""


class NotStarted(ArmError):
    """The motion was refused before anything was sent to the arm (it did not move)."""


class Cancelled(Exception):
    """The motion was cancelled (its branch was); the arm was stopped."""


class Aborted(Exception):
    """The cell was halted by `fault` while this arm's motion ran."""

    def __init__(self, fault: Fault) -> None:
        super().__init__(str(fault))
        self.fault = fault


__all__ = ["Aborted", "ArmError", "ArmUnreachable", "Cancelled", "NotStarted"]
