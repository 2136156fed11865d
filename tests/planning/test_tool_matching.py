"""Tool matching: joins -> operations with the tooling models and recipes they need."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import matching_fixtures as F

from fcm.recipe import RecipeBook
from fcm.tooling import Gripper
from planning.errors import PlanningInputError
from planning.tool_matching import ToolMatchError, check_recipes, match_tools


def _kinds(plan) -> list[str]:  # type: ignore[no-untyped-def]
    return [f"{o.kind} {o.subject}" for o in plan.operations]


def test_abdc_operations_in_order_with_models() -> None:
    plan = match_tools(F.design(), F.sequence("ABDC"), F.tooling(), F.recipes())
    assert _kinds(plan) == [
        "unload A", "unload B", "unload C",
        "pick A", "place A", "pick B", "place B", "go_home A+B (clear for fastening)", "pick_screw s1", "fasten s1",
        "pick C", "place C", "go_home A+B+C (clear for fastening)", "pick_screw s2", "fasten s2",
    ]
    ops = {o.id: o for o in plan.operations}
    place_a = ops["op5"]
    asm = plan.slots[place_a.slots["target_jig"]]
    assert asm.jig_role == "assembly" and asm.models == ("jig_profile_l200", "assembly_jig_l200")
    # B and C are placed on the very jig A was placed on (D stays there)
    assert ops["op7"].slots["target_jig"] == ops["op12"].slots["target_jig"] == place_a.slots["target_jig"]
    # pick and place of one part share one gripper slot; the pick uses the part's input jig
    assert ops["op6"].slots["gripper"] == ops["op7"].slots["gripper"]
    assert ops["op6"].slots["jig"] == ops["op2"].slots["jig"]
    assert plan.slots[ops["op2"].slots["jig"]].models == ("jig_connector", "jig_connector_asm")
    assert ops["op6"].grasps["robotiq_2f85"].source == "recipe"
    # one pick_screw and one fasten per fastener, sharing the screwdriver slot
    assert ops["op9"].slots["screwdriver"] == ops["op10"].slots["screwdriver"]
    assert plan.slots[ops["op9"].slots["feeder"]].models == ("feeder_m5",)
    # the gripper robot parks (op8, after placing B with the same gripper) before fastening
    assert ops["op8"].depends_on == ["op7"] and ops["op8"].slots["gripper"] == ops["op7"].slots["gripper"]
    assert set(ops["op10"].depends_on) == {"op9", "op8"}
    # the chain: pick B after A is placed, pick C after the last fastening of D
    assert "op5" in ops["op6"].depends_on and "op10" in ops["op11"].depends_on


def test_cabd_transfers_the_subassembly_onto_c() -> None:
    plan = match_tools(F.design(), F.sequence("CABD"), F.tooling(), F.recipes())
    kinds = _kinds(plan)
    assert "transfer D (A+B)" in kinds
    transfer = next(o for o in plan.operations if o.kind == "transfer")
    build_slot = next(o for o in plan.operations if o.subject == "A" and o.kind == "place").slots["target_jig"]
    c_slot = next(o for o in plan.operations if o.subject == "C" and o.kind == "place").slots["target_jig"]
    assert transfer.slots["from_jig"] == build_slot and transfer.slots["target_jig"] == c_slot
    assert transfer.parts[0] == "A"  # grasped by its anchor part, the first base
    # placing C does not wait for D: they are independent branches
    pick_c = next(o for o in plan.operations if o.subject == "C" and o.kind == "pick")
    assert pick_c.depends_on == ["op3"]


def test_missing_gripper_names_operation_part_and_model() -> None:
    db = F.tooling()
    db.grippers = [Gripper(model="robotiq_2f85", serves=[F.PROFILE_A, F.PROFILE_C])]
    recipes = RecipeBook(recipes=[r for r in F.recipes().recipes if r.part_model != F.CONNECTOR])
    with pytest.raises(ToolMatchError) as info:
        match_tools(F.design(), F.sequence("ABDC"), db, recipes)
    assert info.value.reason == ("op6 pick B (join D = A+B, base A): no gripper model in the tooling db serves model 'connector_40'")
    assert [m.describe() for m in info.value.missing] == ["+1 gripper model serving connector_40 (none in the tooling db)"]


def test_missing_screwdriver_names_fastener() -> None:
    d = F.design()
    d.fasteners[1].model = "M6x12"
    with pytest.raises(ToolMatchError) as info:
        match_tools(d, F.sequence("ABDC"), F.tooling(), F.recipes())
    assert info.value.reason.startswith("op14 pick_screw s2 (join F = A+B+C, base D): no screwdriver model")
    assert "'M6x12'" in info.value.reason


def test_grasp_from_tooling_db_then_joint_axis_when_no_recipe() -> None:
    db = F.tooling()
    plan = match_tools(F.design(), F.sequence("ABDC"), db, None)
    pick_a = plan.operations[3]
    assert pick_a.grasps["robotiq_2f85"].source == "joint axis"
    db.grippers[0].grasps = {F.PROFILE_A: [F.DOWN]}
    plan = match_tools(F.design(), F.sequence("ABDC"), db, None)
    assert plan.operations[3].grasps["robotiq_2f85"].source == "tooling"


def test_no_grasp_at_all_is_a_missing_gripper() -> None:
    d = F.design()
    for j in d.joints:
        j.axis = None
    with pytest.raises(ToolMatchError, match=r"op4 pick A .*serves model 'profile_40x40_l200'"):
        match_tools(d, F.sequence("ABDC"), F.tooling(), None)


def test_recipe_with_unknown_gripper_model_is_bad_input() -> None:
    book = F.recipes()
    book.recipes[1].gripper_model = "schunk_egp"
    with pytest.raises(PlanningInputError, match=r"recipes\.json: recipes\[1\]\.gripper_model: unknown gripper model 'schunk_egp'"):
        check_recipes(book, F.tooling(), "recipes.json")


def test_transfer_gripper_serving_the_subassembly_model_uses_its_grasp() -> None:
    from fcm.pose import Pose

    db = F.tooling()
    sub_grasp = Pose.translation(0.1, 0.0, 0.06) * F.DOWN  # relative to the sub-assembly origin
    db.grippers.append(Gripper(model="frame_gripper", serves=["A+B"], grasps={"A+B": [sub_grasp]}))
    plan = match_tools(F.design(), F.sequence("CABD"), db, F.recipes())
    transfer = next(o for o in plan.operations if o.kind == "transfer")
    assert set(transfer.grasps) == {"frame_gripper", "robotiq_2f85"}
    g = transfer.grasps["frame_gripper"]
    anchor = F.design().part("A")
    assert (anchor.pose * g.assembly_grasp).is_close(sub_grasp, 1e-12, 1e-12) and g.source == "tooling"
    assert transfer.grasps["robotiq_2f85"].source == "recipe"
    # a plain part pick never offers the sub-assembly gripper
    assert "frame_gripper" not in next(o for o in plan.operations if o.kind == "pick").grasps


def test_screwdriver_too_weak_for_the_torque() -> None:
    d = F.design()
    d.fasteners[0].torque = 9.0
    with pytest.raises(ToolMatchError) as info:
        match_tools(d, F.sequence("ABDC"), F.tooling(), F.recipes())
    assert info.value.reason == ("op9 pick_screw s1 (join D = A+B, base A): no screwdriver model in the tooling db "
                                 "drives 'M5x10' at 9 N m (likratec_eh2_r1030a too weak)")


def test_sequence_naming_unknown_nodes_is_bad_input() -> None:
    seq = F.sequence("ABDC")
    seq.joins[1].moving = "Z"
    with pytest.raises(PlanningInputError, match=r"sequence ABDC: joins\[1\]\.moving: 'Z' is neither a part"):
        match_tools(F.design(), seq, F.tooling(), F.recipes())
