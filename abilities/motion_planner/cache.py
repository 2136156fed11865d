"""A plan cache keyed by the robot, its start, the goal and the collision world's contents."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence

from abilities.motion_planner.trajectory import Trajectory

CacheKey = tuple[object, ...]


def plan_key(kind: str, robot: str, q_start: Sequence[float], goal: Sequence[float], world: str,
             options: object, digits: int = 6) -> CacheKey:
    """A key from the query kind, robot, start [rad], goal (pose or joints), the world digest
    (`CellState.world_key`) and the planner options; floats rounded to `digits`."""
    return (kind, robot, tuple(round(float(v), digits) for v in q_start),
            tuple(round(float(v), digits) for v in goal), world, repr(options))


class PlanCache:
    """Least-recently-used map from `plan_key` to a `Trajectory`; `hits` and `misses` count."""

    def __init__(self, size: int = 256) -> None:
        self.size = size
        self._items: OrderedDict[CacheKey, Trajectory] = OrderedDict()
        self.hits = 0
        self.misses = 0

    def get(self, key: CacheKey) -> Trajectory | None:
        t = self._items.get(key)
        if t is None:
            self.misses += 1
            return None
        self._items.move_to_end(key)
        self.hits += 1
        return t

    def put(self, key: CacheKey, trajectory: Trajectory) -> None:
        if self.size <= 0:
            return
        self._items[key] = trajectory
        self._items.move_to_end(key)
        while len(self._items) > self.size:
            self._items.popitem(last=False)

    def clear(self) -> None:
        self._items.clear()

    def __len__(self) -> int:
        return len(self._items)
