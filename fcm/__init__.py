"""The Factory Control Model (FCM): one vocabulary of pydantic models for every stage."""

from fcm.bop import BOP, KPIs, Operation
from fcm.cell import Cell, CellJig, CellScrewFeeder, Robot, Table, Tool, Workspace
from fcm.design import Design, Fastener, Joint, Part
from fcm.errors import FCMError
from fcm.loaders import (
    design_recipes,
    load_any,
    load_bop,
    load_cell,
    load_design,
    load_model,
    load_recipes,
    load_tooling,
)
from fcm.pose import Pose
from fcm.recipe import GripperIO, Recipe, RecipeBook
from fcm.report import RunReport, StepReport
from fcm.sequence import AssemblySequence, Join, SequenceSet
from fcm.tooling import Gripper, Jig, Screwdriver, ScrewFeeder, ToolingDatabase

__all__ = [
    "BOP",
    "AssemblySequence",
    "Cell",
    "CellJig",
    "CellScrewFeeder",
    "Design",
    "FCMError",
    "Fastener",
    "Gripper",
    "GripperIO",
    "Jig",
    "Join",
    "Joint",
    "KPIs",
    "Operation",
    "Part",
    "Pose",
    "Recipe",
    "RecipeBook",
    "Robot",
    "RunReport",
    "ScrewFeeder",
    "Screwdriver",
    "SequenceSet",
    "StepReport",
    "Table",
    "Tool",
    "ToolingDatabase",
    "Workspace",
    "design_recipes",
    "load_any",
    "load_bop",
    "load_cell",
    "load_design",
    "load_model",
    "load_recipes",
    "load_tooling",
]
