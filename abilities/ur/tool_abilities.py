"""The tool abilities on real hardware, mixed into `abilities.ur.controller.Controller`:
the Robotiq gripper over its socket (`gripper_close`, `gripper_open`) and the screwdriver's
digital I/O (`screwdriver_pick`, `screwdriver_drive`), each checked and booked in the twin
first and un-booked when the hardware fails (`Controller._booked`)."""

from __future__ import annotations

import threading
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from abilities.ur import screwdriver
from abilities.ur.refusal import UrError
from abilities.ur.robotiq import OBJ_AT_POSITION, GripperError

if TYPE_CHECKING:
    from abilities.sim.services import SimServices
    from abilities.ur.arm import Arm
    from abilities.ur.config import UrOptions
    from abilities.ur.safety import Supervisor


class ToolAbilities:
    """Gripper and screwdriver handlers `(args, cancel) -> None` (needs the controller's
    `options`, `services`, `supervisor`, `clock`, `arm`, `robot_of` and `_booked`)."""

    options: UrOptions
    services: SimServices | None
    supervisor: Supervisor
    clock: Callable[[], float]

    def arm(self, robot: str) -> Arm: ...  # pragma: no cover - provided by Controller

    def robot_of(self, name: str, args: Mapping[str, Any]) -> str | None: ...  # pragma: no cover

    def _booked(self, name: str, args: Mapping[str, Any], act: Callable[[], None],
                undo: Callable[[], None]) -> None: ...  # pragma: no cover

    def _gripper(self, name: str, args: Mapping[str, Any], close: bool) -> None:
        o, robot = self.options, self.robot_of(name, args) or ""
        g = self.arm(robot).gripper

        def act() -> None:
            def check() -> None:
                self.supervisor.check(robot)

            try:
                g.activate(o.gripper_timeout, check)
                pos, obj = g.move(o.gripper_closed if close else o.gripper_open, o.gripper_speed, o.gripper_force,
                                  o.gripper_timeout, check)
            except GripperError as e:
                raise UrError(name, f"robot '{robot}', gripper '{args['gripper']}': {e}") from None
            if close and obj == OBJ_AT_POSITION and o.require_object:
                raise UrError(name, f"gripper '{args['gripper']}' closed fully (position {pos}) without detecting "
                                    f"part '{args['part']}'")
            if not close and obj != OBJ_AT_POSITION:
                raise UrError(name, f"gripper '{args['gripper']}' stopped at {pos} while opening (OBJ {obj})")

        def undo() -> None:
            if self.services is None:
                return
            twin, t = self.services.twin, self.clock()
            if close:
                twin.detach(str(args["part"]), t)
            else:
                twin.attach(str(args["part"]), robot, str(args["gripper"]), t)

        self._booked(name, args, act, undo)

    def gripper_close(self, args: Mapping[str, Any], cancel: threading.Event) -> None:
        self._gripper("gripper_close", args, True)

    def gripper_open(self, args: Mapping[str, Any], cancel: threading.Event) -> None:
        self._gripper("gripper_open", args, False)

    def screwdriver_pick(self, args: Mapping[str, Any], cancel: threading.Event) -> None:
        o, arm = self.options, self.arm(self.robot_of("screwdriver_pick", args) or "")

        def act() -> None:
            arm.set_output(o.screw_pick_output, True, self.supervisor)
            self.supervisor.sleep(o.screw_pick_time, arm.robot)

        def undo() -> None:
            if self.services is not None:
                self.services.twin.screw_on_bit.pop(str(args["screwdriver"]), None)

        self._booked("screwdriver_pick", args, act, undo)

    def screwdriver_drive(self, args: Mapping[str, Any], cancel: threading.Event) -> None:
        o, arm = self.options, self.arm(self.robot_of("screwdriver_drive", args) or "")
        if float(args["torque"]) <= 0:
            raise UrError("screwdriver_drive", f"torque must be > 0 N*m, got {args['torque']}")
        screw = self.services.twin.screw_on_bit.get(str(args["screwdriver"])) if self.services else None
        try:
            program = screwdriver.program_for(o, float(args["torque"]), str(args["fastener"]))
        except screwdriver.ScrewError as e:
            raise UrError("screwdriver_drive", str(e)) from None

        def act() -> None:
            screwdriver.drive(arm, o, self.supervisor, program, str(args["fastener"]))

        def undo() -> None:
            if self.services is not None and screw is not None:
                self.services.twin.screw_on_bit[str(args["screwdriver"])] = screw
                self.services.twin.screws.pop(str(args["fastener"]), None)

        self._booked("screwdriver_drive", args, act, undo)


__all__ = ["ToolAbilities"]
