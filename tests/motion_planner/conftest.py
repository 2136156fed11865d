"""Fixtures: a two-UR5e test cell built in code (screwdriver left, Robotiq 2F-85 right, two
jigs on a table) and one planner per module."""

from __future__ import annotations

import math

import pytest
import trimesh

from abilities.motion_planner import CellState, MotionPlanner, PlannerOptions
from fcm.cell import Cell, CellJig, Robot, Table, Tool
from fcm.pose import Pose

DOWN = Pose.from_xyz_rpy(0, 0, 0, math.pi, 0, 0)
"""TCP +z pointing down."""


def make_cell() -> Cell:
    return Cell(
        name="mp_test",
        robots=[
            Robot(id="ur_left", base=Pose.from_xyz_rpy(-0.5, 0, 0.75, rz=math.pi), tool="screwdriver"),
            Robot(id="ur_right", base=Pose.from_xyz_rpy(0.5, 0, 0.75), tool="gripper"),
        ],
        tools=[
            Tool(id="screwdriver", model="generic_screwdriver", kind="screwdriver", tcp=Pose.translation(0, 0, 0.2)),
            Tool(id="gripper", model="robotiq_2f85", kind="gripper", tcp=Pose.translation(0, 0, 0.15)),
        ],
        jigs=[
            CellJig(id="jig_a", model="j", pose=Pose.translation(0.25, 0.3, 0.79)),
            CellJig(id="assembly_jig", model="j", pose=Pose.translation(0.0, -0.3, 0.75), role="assembly"),
        ],
        table=Table(pose=Pose.translation(0, 0, 0.75), size=(1.6, 0.9, 0.05)),
    )


@pytest.fixture(scope="session")
def cell() -> Cell:
    return make_cell()


@pytest.fixture(scope="session")
def planner(cell: Cell) -> MotionPlanner:
    return MotionPlanner(cell, PlannerOptions(seed=3))


@pytest.fixture(scope="session")
def home(cell: Cell) -> CellState:
    return CellState.at_home(cell)


@pytest.fixture(scope="session")
def cube_mesh(tmp_path_factory: pytest.TempPathFactory) -> str:
    """A 4 cm cube mesh file [m], origin at its centre."""
    path = tmp_path_factory.mktemp("meshes") / "cube40.stl"
    trimesh.creation.box(extents=(0.04, 0.04, 0.04)).export(path)
    return str(path)
