"""Errors of the ur backend's abilities: a call refused (`UrError`), a motion the twin
found in collision before the arm moved (`MotionRefused`)."""

from __future__ import annotations

from abilities.sim.motion_check import Contact


class UrError(RuntimeError):
    """An ability the ur backend refuses: `ability` and why."""

    def __init__(self, ability: str, message: str) -> None:
        super().__init__(message)
        self.ability = ability


class MotionRefused(UrError):
    """The twin found `robot`'s trajectory in collision `after` [s] into it (with the other
    arms moving along their running trajectories): `pairs` in contact. The arm did not move."""

    def __init__(self, robot: str, contact: Contact, stopping: bool = False) -> None:
        pairs = ", ".join(f"{a}-{b}" for a, b in contact.pairs)
        what = (f"would collide if stopped {contact.after:.3f} s into its trajectory (stopj stopping distance)"
                if stopping else f"would collide {contact.after:.3f} s into its trajectory")
        super().__init__("execute_trajectory", f"robot '{robot}' {what}: {pairs}; it did not move (did another robot "
                         "move after this trajectory was planned?)")
        self.robot, self.after, self.pairs, self.stopping = robot, contact.after, contact.pairs, stopping


__all__ = ["MotionRefused", "UrError"]
