"""Hand-built paper example (parts A, B, C; joints A-B, B-C with screws) for the matching
tests, independent of the example files and of the sequence analysis."""

from __future__ import annotations

import math

from fcm.cell import Cell, CellJig, CellScrewFeeder, Robot, Tool
from fcm.design import Design, Fastener, Joint, Part
from fcm.pose import Pose
from fcm.recipe import GripperIO, Recipe, RecipeBook
from fcm.sequence import AssemblySequence, Join
from fcm.tooling import Gripper, Jig, Screwdriver, ScrewFeeder, ToolingDatabase

PROFILE_A, CONNECTOR, PROFILE_C = "profile_40x40_l200", "connector_40", "profile_40x40_l100"
DOWN = Pose.from_xyz_rpy(rx=math.pi)  # hole frame: +z (approach) pointing down


def design() -> Design:
    return Design(
        name="paper_profiles",
        parts=[
            Part(id="A", model=PROFILE_A, mesh="a.stl", pose=Pose.translation(0.0, 0.0, 0.02)),
            Part(id="B", model=CONNECTOR, mesh="b.stl", pose=Pose.translation(0.2, 0.0, 0.02)),
            Part(id="C", model=PROFILE_C, mesh="c.stl", pose=Pose.translation(0.24, 0.0, 0.02)),
        ],
        joints=[Joint(id="j_ab", type="fastened", parts=("A", "B"), axis=(1.0, 0.0, 0.0)),
                Joint(id="j_bc", type="fastened", parts=("B", "C"), axis=(1.0, 0.0, 0.0))],
        fasteners=[
            Fastener(id="s1", model="M5x10", joint="j_ab",
                     pose=Pose.translation(0.19, 0.0, 0.04) * DOWN, torque=3.0),
            Fastener(id="s2", model="M5x10", joint="j_bc",
                     pose=Pose.translation(0.25, 0.0, 0.04) * DOWN, torque=3.0),
        ],
    )


def recipes() -> RecipeBook:
    grasp = Pose.translation(0.0, 0.0, 0.02) * DOWN
    io = GripperIO(open={"DO0": False}, close={"DO0": True})
    return RecipeBook(recipes=[Recipe(part_model=m, gripper_model="robotiq_2f85", jig_grasp=grasp,
                                      assembly_grasp=grasp, approach_distance=0.05, io=io)
                               for m in (PROFILE_A, CONNECTOR, PROFILE_C)])


def tooling() -> ToolingDatabase:
    return ToolingDatabase(
        grippers=[Gripper(model="robotiq_2f85", serves=[PROFILE_A, CONNECTOR, PROFILE_C], price=4500.0)],
        jigs=[
            Jig(model="jig_profile_l200", holds=[PROFILE_A], part_poses={PROFILE_A: Pose.translation(0, 0, 0.01)}, price=300.0),
            Jig(model="jig_connector", holds=[CONNECTOR], part_poses={CONNECTOR: Pose.translation(0, 0, 0.01)}, price=200.0),
            Jig(model="jig_profile_l100", holds=[PROFILE_C], part_poses={PROFILE_C: Pose.translation(0, 0, 0.01)}, price=250.0),
            Jig(model="assembly_jig_l200", holds=[PROFILE_A], part_poses={PROFILE_A: Pose.translation(0, 0, 0.02)}, price=800.0),
            Jig(model="jig_connector_asm", holds=[CONNECTOR], part_poses={CONNECTOR: Pose.translation(0, 0, 0.02)}, price=600.0),
            Jig(model="jig_profile_l100_asm", holds=[PROFILE_C], part_poses={PROFILE_C: Pose.translation(0, 0, 0.02)}, price=600.0),
        ],
        screwdrivers=[Screwdriver(model="likratec_eh2_r1030a", screw_models=["M5x10"], holder="vacuum", price=3000.0)],
        screw_feeders=[ScrewFeeder(model="feeder_m5", screw_models=["M5x10"], holder="vacuum", price=1500.0)],
    )


def cell(grippers: int = 1, extra_jigs: tuple[tuple[str, str], ...] = ()) -> Cell:
    robots = [Robot(id="ur_left", base=Pose.translation(-0.5, 0.0, 0.8), tool="screwdriver"),
              Robot(id="ur_right", base=Pose.translation(0.5, 0.0, 0.8), tool="gripper")]
    tools = [Tool(id="screwdriver", model="likratec_eh2_r1030a", kind="screwdriver"),
             Tool(id="gripper", model="robotiq_2f85", kind="gripper")]
    for k in range(2, grippers + 1):
        robots.append(Robot(id=f"ur_{k}", base=Pose.translation(0.5, 0.6 * k, 0.8), tool=f"gripper_{k}"))
        tools.append(Tool(id=f"gripper_{k}", model="robotiq_2f85", kind="gripper"))
    jigs = [CellJig(id="jig_a", model="jig_profile_l200", pose=Pose.translation(0.3, 0.3, 0.8)),
            CellJig(id="jig_b", model="jig_connector", pose=Pose.translation(0.3, 0.4, 0.8)),
            CellJig(id="jig_c", model="jig_profile_l100", pose=Pose.translation(0.3, -0.3, 0.8)),
            CellJig(id="assembly_jig", model="assembly_jig_l200", pose=Pose.translation(0.0, 0.0, 0.8), role="assembly")]
    for k, (jid, model) in enumerate(extra_jigs):
        jigs.append(CellJig(id=jid, model=model, pose=Pose.translation(0.0, 0.3 + 0.2 * k, 0.8), role="assembly"))
    return Cell(name="paper_cell", robots=robots, tools=tools, jigs=jigs,
                screw_feeders=[CellScrewFeeder(id="feeder_m5", model="feeder_m5", pose=Pose.translation(-0.3, 0.3, 0.85) * DOWN)])


def _join(label: str, base: str, moving: str, parts: str, joints: list[str]) -> Join:
    return Join(label=label, base=base, moving=moving, parts=sorted(parts), joints=joints, direction=(-1.0, 0.0, 0.0))


def sequences() -> list[AssemblySequence]:
    """The paper's 8 sequences, built by hand (labels D={A,B}, E={B,C}, F the product)."""
    shapes = {
        "ABDC": [("D", "A", "B", "AB", ["j_ab"]), ("F", "D", "C", "ABC", ["j_bc"])],
        "BADC": [("D", "B", "A", "AB", ["j_ab"]), ("F", "D", "C", "ABC", ["j_bc"])],
        "CABD": [("D", "A", "B", "AB", ["j_ab"]), ("F", "C", "D", "ABC", ["j_bc"])],
        "CBAD": [("D", "B", "A", "AB", ["j_ab"]), ("F", "C", "D", "ABC", ["j_bc"])],
        "BCEA": [("E", "B", "C", "BC", ["j_bc"]), ("F", "E", "A", "ABC", ["j_ab"])],
        "CBEA": [("E", "C", "B", "BC", ["j_bc"]), ("F", "E", "A", "ABC", ["j_ab"])],
        "ABCE": [("E", "B", "C", "BC", ["j_bc"]), ("F", "A", "E", "ABC", ["j_ab"])],
        "ACBE": [("E", "C", "B", "BC", ["j_bc"]), ("F", "A", "E", "ABC", ["j_ab"])],
    }
    return [AssemblySequence(notation=n, parts=["A", "B", "C"], joins=[_join(*j) for j in js]) for n, js in shapes.items()]


def sequence(notation: str) -> AssemblySequence:
    return next(s for s in sequences() if s.notation == notation)
