"""Errors of the twin: abilities it refuses, motions that hit something."""

from __future__ import annotations

from abilities.sim.motion_check import Contact


class SimError(RuntimeError):
    """An ability the twin refuses: `ability` and a message saying what is wrong."""

    def __init__(self, ability: str, message: str) -> None:
        super().__init__(message)
        self.ability = ability


class MotionCollision(SimError):
    """`robot` hit something `after` [s] into its trajectory (at simulated `time` [s]):
    `pairs` are the objects in contact. The robot stopped at its last free sample."""

    def __init__(self, robot: str, contact: Contact) -> None:
        pairs = ", ".join(f"{a}-{b}" for a, b in contact.pairs)
        super().__init__("execute_trajectory", f"robot '{robot}' collides {contact.after:.3f} s into its trajectory "
                         f"(t = {contact.time:.3f} s): {pairs}; it stopped there (another robot moved after "
                         "this trajectory was planned?)")
        self.robot = robot
        self.after = contact.last_free
        self.time = contact.time
        self.pairs = contact.pairs
