"""Stable codes of ability errors, for `recover` blocks and `retry ... on`.

A backend's exception becomes a PL error whose record has `kind: "ability"`, a `code`
and `data` (PL values). An exception may name its own code in a `code` attribute (str);
otherwise the code comes from its class (by name, so the VM imports no backend):

| code | raised for | data |
|---|---|---|
| `collision` | a motion hit something (`MotionCollision`; the twin's `PartCollision`: a held part penetrates another) | `robot`, `pairs` ([[a, b], ...]), `time` [s] |
| `unsupported` | the twin's settle after a release: a part falls or tips (`Unsupported`) | |
| `jammed` | the twin's insertion physics: a held part stopped short of its assembled pose (`InsertionFailed`) | `robot`, `pairs`, `time` [s] |
| `force_limit` | the twin's insertion physics: the part went home but the contact force passed the allowed force (`InsertionFailed`) | `robot`, `pairs`, `time` [s] |
| `unreachable` | no IK solution (`Unreachable`) | `robot`, `reason`, `pairs` |
| `in_collision` | start or goal in collision (`StartInCollision`, `GoalInCollision`) | `robot`, `pairs` |
| `no_plan` | no path found (`NoPlan`) | `robot`, `reason` |
| `no_object` | a gripper closed on nothing (ur backend: "closed fully ... without detecting"; twin: "closed N mm away from part") | |
| `nok` | a screwdriver reported NOK (torque not reached) | |
| `cancelled` | the call was cancelled | |
| `timeout` | the backend timed out (`TimeoutError`) | |
| `connection` | the backend lost its connection (`ConnectionError`, `OSError`) | |
| `refused` | the backend refused the call (bad arguments, unknown names) | |
| `failed` | anything else | |
"""

from __future__ import annotations

from typing import Any

_BY_CLASS = {
    "MotionCollision": "collision", "Unreachable": "unreachable", "StartInCollision": "in_collision",
    "GoalInCollision": "in_collision", "NoPlan": "no_plan", "Cancelled": "cancelled",
    "SimError": "refused", "UnknownName": "refused", "MotionRefused": "refused",
}


def _pairs(v: Any) -> list[list[str]]:
    try:
        return [[str(a), str(b)] for a, b in v]
    except (TypeError, ValueError):
        return []


def ability_error_code(e: BaseException) -> tuple[str, dict[str, Any]]:
    """(code, data) of a backend exception (see the module docstring)."""
    data: dict[str, Any] = {}
    robot = getattr(e, "robot", None)
    if isinstance(robot, str):
        data["robot"] = robot
    for attr in ("pairs", "colliding"):
        if getattr(e, attr, None):
            data["pairs"] = _pairs(getattr(e, attr))
    reason = getattr(e, "reason", None)
    if isinstance(reason, str):
        data["reason"] = reason
    t = getattr(e, "time", None)
    if isinstance(t, int | float) and not isinstance(t, bool):
        data["time"] = float(t)
    code = getattr(e, "code", None)
    if isinstance(code, str) and code:
        return code, data
    text = str(e).lower()
    if ("gripper" in text and any(w in text for w in ("nothing", "without detecting", "away from part"))) \
            or "no object" in text:
        return "no_object", data
    if " nok" in text or text.startswith("nok") or "torque not reached" in text:
        return "nok", data
    for cls in type(e).__mro__:
        if cls.__name__ in _BY_CLASS:
            return _BY_CLASS[cls.__name__], data
    if isinstance(e, TimeoutError):
        return "timeout", data
    if isinstance(e, ConnectionError | OSError):
        return "connection", data
    return "failed", data
