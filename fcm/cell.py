"""The cell description: robots, their mounted tools, jigs, screw feeders, the table.

All poses are in the cell frame [m] (z up, origin on the floor unless stated); joint values
in [rad].
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, field_validator, model_validator

from fcm.base import FCMModel, Identifier, Number, Vector3
from fcm.design import MAX_MASS
from fcm.pose import Pose

UR5E_JOINT_LIMITS: tuple[tuple[float, float], ...] = tuple((-2 * math.pi, 2 * math.pi) for _ in range(6))
KNOWN_ROBOT_MODELS = ("ur5e",)
"""Robot models the kinematics know (`abilities.motion_planner.kinematics`)."""
MAX_CELL_SIZE = 100.0
"""Largest side of a cell's workspace or table [m]."""

"""UR5e joint position limits [rad] (Universal Robots UR5e technical specification: ±360° on all joints)."""


class Tool(FCMModel):
    """A tool instance mounted on a robot flange; `tcp` is the TCP pose in the flange frame [m]."""

    id: Identifier
    model: str
    kind: Literal["gripper", "screwdriver"]
    tcp: Pose = Field(default_factory=Pose)
    mass: Number = Field(0.0, ge=0, le=MAX_MASS, description="[kg] (0: not given)")
    mesh: str | None = Field(None, description="visual/collision mesh, relative to the cell file")


class Robot(FCMModel):
    """A robot arm at `base` in the cell frame, with the tool it carries."""

    id: Identifier
    model: str = "ur5e"
    base: Pose
    tool: Identifier | None = Field(None, description="id of the mounted tool")
    joint_limits: list[tuple[Number, Number]] = Field(default_factory=lambda: [(lo, hi) for lo, hi in UR5E_JOINT_LIMITS])
    home: list[Number] = Field(default_factory=lambda: [0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0])

    @field_validator("model")
    @classmethod
    def _known_model(cls, model: str) -> str:
        if model.lower().replace("-", "") not in KNOWN_ROBOT_MODELS:
            raise ValueError(f"unknown robot model '{model}'; known models (with kinematics): {', '.join(KNOWN_ROBOT_MODELS)}")
        return model

    @model_validator(mode="after")
    def _home_in_limits(self) -> Robot:
        if len(self.home) != len(self.joint_limits):
            raise ValueError(f"home has {len(self.home)} joint values but joint_limits has {len(self.joint_limits)}")
        for i, (q, (lo, hi)) in enumerate(zip(self.home, self.joint_limits, strict=True)):
            if lo > hi:
                raise ValueError(f"joint_limits[{i}]: lower {lo} is above upper {hi}")
            if not lo <= q <= hi:
                raise ValueError(f"home[{i}] = {q} rad is outside joint_limits[{i}] = [{lo}, {hi}]")
        return self


JIG_STAND_IN: tuple[float, float, float] = (0.16, 0.16, 0.04)
"""Size [m] of the box that stands in for a jig (the cell has no jig meshes): it lies under
the jig pose, its top face at the pose. The motion planner, the twin and the fixture check
of planning all use it."""


def jig_box_centre(jig_pose: Pose, box: tuple[float, float, float] = JIG_STAND_IN) -> Pose:
    """The centre of a jig's stand-in box of size `box` (x, y, z [m]) for the jig at
    `jig_pose`: under the pose, its top face at it."""
    return jig_pose * Pose.translation(0.0, 0.0, -box[2] / 2)


class CellJig(FCMModel):
    """A jig instance on the table. `role` is 'input' (parts are unloaded into it) or
    'assembly' (the assembly is built on it)."""

    id: Identifier
    model: str
    pose: Pose
    role: Literal["input", "assembly"] = "input"


class CellScrewFeeder(FCMModel):
    """A screw feeder instance; `pose` is the screw pick-up point, +z pointing down into it."""

    id: Identifier
    model: str
    pose: Pose


class Table(FCMModel):
    """A box table: `pose` is the centre of its top face; `size` [m] (x, y, thickness)."""

    pose: Pose = Field(default_factory=Pose)
    size: Vector3 = (1.2, 0.8, 0.05)

    @model_validator(mode="after")
    def _positive(self) -> Table:
        if not all(0 < s <= MAX_CELL_SIZE for s in self.size):
            raise ValueError(f"size (x, y, thickness) must be > 0 and <= {MAX_CELL_SIZE:g} m each, got {list(self.size)} m")
        return self


class Workspace(FCMModel):
    """Axis-aligned bounds of the cell [m]."""

    min: Vector3 = (-2.0, -2.0, 0.0)
    max: Vector3 = (2.0, 2.0, 2.0)

    @model_validator(mode="after")
    def _ordered(self) -> Workspace:
        for i, axis in enumerate("xyz"):
            if not self.min[i] < self.max[i]:
                raise ValueError(f"min.{axis} = {self.min[i]:g} m must be below max.{axis} = {self.max[i]:g} m")
            if self.max[i] - self.min[i] > MAX_CELL_SIZE:
                raise ValueError(f"the workspace is {self.max[i] - self.min[i]:g} m along {axis}; at most {MAX_CELL_SIZE:g} m")
        return self

    def contains(self, p: tuple[float, float, float], margin: float = 0.0) -> bool:
        """Whether point `p` [m] lies within the bounds grown by `margin` [m]."""
        return all(lo - margin <= c <= hi + margin for c, lo, hi in zip(p, self.min, self.max, strict=True))


class Cell(FCMModel):
    """One robotic cell."""

    kind: Literal["cell"] = "cell"
    name: str
    robots: list[Robot]
    tools: list[Tool] = Field(default_factory=list)
    jigs: list[CellJig] = Field(default_factory=list)
    screw_feeders: list[CellScrewFeeder] = Field(default_factory=list)
    table: Table = Field(default_factory=Table)
    workspace: Workspace = Field(default_factory=Workspace)

    def robot(self, robot_id: str) -> Robot:
        for r in self.robots:
            if r.id == robot_id:
                return r
        raise KeyError(f"robot '{robot_id}' does not exist; available: {', '.join(r.id for r in self.robots)}")

    def tool(self, tool_id: str) -> Tool:
        for t in self.tools:
            if t.id == tool_id:
                return t
        raise KeyError(f"tool '{tool_id}' does not exist; available: {', '.join(t.id for t in self.tools)}")

    def jig(self, jig_id: str) -> CellJig:
        for j in self.jigs:
            if j.id == jig_id:
                return j
        raise KeyError(f"jig '{jig_id}' does not exist; available: {', '.join(j.id for j in self.jigs)}")

    def robot_with_tool(self, tool_id: str) -> Robot | None:
        return next((r for r in self.robots if r.tool == tool_id), None)
