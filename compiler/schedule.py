"""The schedule rule: which BOP operations run one after another and which in parallel.

Operations are grouped by `level` (ascending). Every dependency of an operation must be on
an earlier level (else `ScheduleError`), so finishing a level before starting the next
means no operation starts before its dependencies have finished. Within a level:

* operations without a robot (unload) run first, one after another, in BOP order;
* if the remaining operations use one robot, they run one after another in BOP order;
* if they use several robots, they run in a `parallel` block with one branch per robot
  (branches in order of each robot's first operation in the BOP), each branch running
  that robot's operations of the level in BOP order.

Two operations on one level never depend on each other (that would put them on different
levels), so the order inside a branch is only the BOP's order.
"""

from __future__ import annotations

from dataclasses import dataclass

from compiler.errors import ScheduleError
from fcm.bop import BOP, Operation


@dataclass(frozen=True)
class Branch:
    """The operations of one robot on one level, in order."""

    robot: str
    operations: tuple[Operation, ...]


@dataclass(frozen=True)
class Level:
    """One level: `serial` operations run first, then `branches` (parallel if > 1)."""

    level: int
    serial: tuple[Operation, ...]
    branches: tuple[Branch, ...]

    @property
    def parallel(self) -> bool:
        return len(self.branches) > 1


def robot_of(op: Operation) -> str | None:
    """The robot an operation uses (resource role `robot`), or None."""
    return op.resources.get("robot") or (op.parameters.get("robot") if isinstance(op.parameters.get("robot"), str) else None)


def schedule(bop: BOP, file: str = "bop.json") -> list[Level]:
    """Group the operations of `bop` by the schedule rule (see the module doc)."""
    index = {op.id: i for i, op in enumerate(bop.operations)}
    for i, op in enumerate(bop.operations):
        for k, dep in enumerate(op.depends_on):
            j = index.get(dep)
            if j is not None and bop.operations[j].level >= op.level:
                raise ScheduleError(file, f"operations[{i}].depends_on[{k}]", op.id, op.level, dep,
                                    bop.operations[j].level)
    by_level: dict[int, list[Operation]] = {}
    for op in bop.operations:
        by_level.setdefault(op.level, []).append(op)
    levels: list[Level] = []
    for lv in sorted(by_level):
        ops = by_level[lv]
        serial = tuple(o for o in ops if robot_of(o) is None)
        per_robot: dict[str, list[Operation]] = {}
        for o in ops:
            r = robot_of(o)
            if r is not None:
                per_robot.setdefault(r, []).append(o)
        levels.append(Level(lv, serial, tuple(Branch(r, tuple(os)) for r, os in per_robot.items())))
    return levels
