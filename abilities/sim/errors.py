"""Errors of the twin: abilities it refuses, motions that hit something."""

from __future__ import annotations

import math

from abilities.sim.fingers import FingerHit
from abilities.sim.insertion import Insertion
from abilities.sim.motion_check import Contact
from abilities.sim.part_check import PartHit
from abilities.sim.settle import Unsettled
from abilities.sim.tool_check import BODY, ToolHit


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


class PartCollision(SimError):
    """The part `robot` holds would penetrate another part `after` [s] into its trajectory
    (at simulated `time` [s]) by about `depth` [m] (`abilities.sim.part_check`); `pairs` is
    ((part, other),). The robot stopped at the last instant found free."""

    code = "collision"

    def __init__(self, robot: str, hit: PartHit, time: float) -> None:
        super().__init__("execute_trajectory", f"part '{hit.part}' held by robot '{robot}' penetrates part '{hit.other}' "
                         f"by {hit.depth * 1000:.1f} mm {hit.after:.3f} s into its trajectory (t = {time:.3f} s); "
                         "it stopped there")
        self.robot = robot
        self.part, self.other, self.depth = hit.part, hit.other, hit.depth
        self.after = hit.last_free
        self.time = time
        self.pairs = ((hit.part, hit.other),)


class ToolCollision(SimError):
    """The tool of `robot` (a finger link or its body) would penetrate `other` (a part id or
    `jig <id>`) `after` [s] into its trajectory (at simulated `time` [s]) by about `depth` [m]
    (`abilities.sim.tool_check`); `pairs` is ((tool, other),). The robot stopped at the last
    instant found free. From `gripper_close` / `gripper_open` (`abilities.sim.finger_motion`):
    `ability` names it, `part` is the part grasped or released, `opening` [m] the pad gap
    at the first contact (the fingers stopped there; None for a trajectory) and `depth` how
    deep the link would go over the rest of the motion."""

    code = "collision"

    def __init__(self, robot: str, hit: ToolHit, time: float, ability: str = "execute_trajectory",
                 part: str | None = None, opening: float | None = None) -> None:
        link = f"tool '{hit.tool}'" if hit.link == BODY else f"finger '{hit.link}' of tool '{hit.tool}'"
        other = hit.other if hit.other.startswith("jig ") else f"part '{hit.other}'"
        if opening is None:
            text = (f"{link} on robot '{robot}' penetrates {other} by {hit.depth * 1000:.1f} mm "
                    f"{hit.after:.3f} s into its trajectory (t = {time:.3f} s); it stopped there")
        else:
            verb = "closing" if ability == "gripper_close" else "opening"
            text = (f"{verb} gripper '{hit.tool}' on part '{part}': finger '{hit.link}' meets {other} at an opening "
                    f"of {opening * 1000:.1f} mm ({hit.after:.3f} s into {ability}, t = {time:.3f} s) and would "
                    f"penetrate it by {hit.depth * 1000:.1f} mm; the fingers stopped there")
        super().__init__(ability, text)
        self.robot, self.tool, self.link, self.other, self.depth = robot, hit.tool, hit.link, hit.other, hit.depth
        self.part, self.opening = part, opening
        self.after = hit.last_free
        self.time = time
        self.pairs = ((hit.tool, hit.other.removeprefix("jig ")),)


class Unsupported(SimError):
    """After `released` was let go, part `part` fell or moved `distance` [m] (turned
    `angle` [rad]) in the physics settle: nothing holds it there (`abilities.sim.settle`)."""

    code = "unsupported"

    def __init__(self, released: str, loose: Unsettled, duration: float) -> None:
        what = f"part '{loose.part}'" + ("" if loose.part == released else f" (after releasing '{released}')")
        super().__init__("gripper_open", f"{what} is unsupported: it moved {loose.distance * 1000:.1f} mm and turned "
                         f"{math.degrees(loose.angle):.1f} deg in {duration:g} s under gravity (it falls or tips)")
        self.part, self.distance, self.angle = loose.part, loose.distance, loose.angle


class FingerCollision(SimError):
    """Closing gripper `gripper` on `part`, its finger link `finger` penetrates `other` (a
    part id or `jig <id>`) by `depth` [m] (`abilities.sim.fingers`); the part is not picked."""

    code = "collision"

    def __init__(self, gripper: str, part: str, hit: FingerHit) -> None:
        other = hit.other if hit.other.startswith("jig ") else f"part '{hit.other}'"
        super().__init__("gripper_close", f"closing gripper '{gripper}' on part '{part}': finger '{hit.finger}' "
                         f"penetrates {other} by {hit.depth * 1000:.1f} mm")
        self.gripper, self.part, self.finger, self.other, self.depth = gripper, part, hit.finger, hit.other, hit.depth
        self.pairs = ((gripper, hit.other.removeprefix("jig ")),)


class InsertionFailed(SimError):
    """The final approach of `part` held by `robot`, simulated with contacts and a compliant
    tool (`abilities.sim.insertion`), jammed (code `jammed`: it stopped `needed - depth` [m]
    short of its assembled pose) or pressed harder than the allowed force (code
    `force_limit`); `force` [N] the contact force, `others` the parts (jigs) it touched,
    `time` [s] when the robot stopped."""

    def __init__(self, robot: str, ins: Insertion, time: float, limit: float) -> None:
        others = ", ".join(f"'{o}'" for o in ins.contacts) or "nothing"
        force = f"contact force {ins.force:.0f} N" + (f" (over the allowed {limit:g} N)" if ins.limited else "")
        if ins.reached:
            text = f"part '{ins.part}' held by robot '{robot}' reached its assembled pose but pressed {others} too hard: {force}"
        else:
            text = (f"part '{ins.part}' held by robot '{robot}' jammed on {others}: it went {ins.depth * 1000:.1f} of the "
                    f"{ins.needed * 1000:.1f} mm to its assembled pose ({(ins.needed - ins.depth) * 1000:.1f} mm short, "
                    f"{ins.error * 1000:.1f} mm off), {force}")
        super().__init__("execute_trajectory", f"{text}; the robot stopped at t = {time:.3f} s")
        self.code = "force_limit" if ins.reached else "jammed"
        self.robot, self.part, self.others, self.force = robot, ins.part, ins.contacts, ins.force
        self.depth, self.needed, self.time = ins.depth, ins.needed, time
        self.pairs = tuple((ins.part, o.removeprefix("jig ")) for o in ins.contacts)
