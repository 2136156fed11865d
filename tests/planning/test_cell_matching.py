"""Cell matching: levels, distinct resources on a level, exact failures, suggestions; BOP."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import matching_fixtures as F

from fcm.cell import Cell
from fcm.pose import Pose
from planning.bop import build_bop
from planning.cell_matching import (
    CellMatchError,
    assign_levels,
    check_cell,
    match_cell,
    suggest_additions,
)
from planning.errors import PlanningInputError
from planning.kpi import estimate, home_tcp, ur5e_flange
from planning.tool_matching import match_tools

CONNECTOR_ASM = (("asm_b", "jig_connector_asm"),)


def _outcomes(cell: Cell) -> dict[str, str | None]:
    out: dict[str, str | None] = {}
    for seq in F.sequences():
        plan = match_tools(F.design(), seq, F.tooling(), F.recipes())
        try:
            match_cell(plan, cell, F.tooling())
            out[seq.notation] = None
        except CellMatchError as exc:
            out[seq.notation] = exc.reason
    return out


def test_paper_cell_only_abdc_passes_and_the_others_name_the_jig_model() -> None:
    out = _outcomes(F.cell())
    assert [n for n, r in out.items() if r is None] == ["ABDC"]
    # the base placed first on an assembly jig: B (connector) or C (the short profile)
    lacking = {"BADC": F.CONNECTOR, "CBAD": F.CONNECTOR, "BCEA": F.CONNECTOR, "ABCE": F.CONNECTOR,
               "CABD": F.PROFILE_C, "CBEA": F.PROFILE_C, "ACBE": F.PROFILE_C}
    for notation, model in lacking.items():
        reason = out[notation]
        assert reason is not None and f"no assembly jig for model '{model}' in cell 'paper_cell'" in reason, reason
        assert "(assembly jigs: assembly_jig holds profile_40x40_l200;" in reason


def test_exact_reason_form() -> None:
    assert _outcomes(F.cell())["BADC"] == (
        "op5 place B (join D = A+B, base B): no assembly jig for model 'connector_40' in cell 'paper_cell' "
        "(assembly jigs: assembly_jig holds profile_40x40_l200; tooling jigs holding it: jig_connector, jig_connector_asm)")


def test_a_jig_for_the_connector_makes_more_sequences_pass() -> None:
    base = [n for n, r in _outcomes(F.cell()).items() if r is None]
    more = [n for n, r in _outcomes(F.cell(extra_jigs=CONNECTOR_ASM)).items() if r is None]
    assert set(base) < set(more)
    assert set(more) == {"ABDC", "BADC", "BCEA"}  # ABCE also needs a second gripper (see below)
    everything = F.cell(grippers=2, extra_jigs=(*CONNECTOR_ASM, ("asm_c", "jig_profile_l100_asm")))
    assert all(r is None for r in _outcomes(everything).values())


def test_two_gripper_ops_on_one_level_need_two_grippers() -> None:
    # CABD: C is placed while D = A+B is built; both picks are on level 1
    cell = F.cell(grippers=1, extra_jigs=(("asm_c", "jig_profile_l100_asm"),))
    plan = match_tools(F.design(), F.sequence("CABD"), F.tooling(), F.recipes())
    levels = assign_levels(plan.operations)
    picks = [o for o in plan.operations if o.kind == "pick" and levels[o.id] == 1]
    assert sorted(o.subject for o in picks) == ["A", "C"]
    with pytest.raises(CellMatchError) as info:
        match_cell(plan, cell, F.tooling())
    assert info.value.reason == (
        "op11 pick C (join F = A+B+C, base C): every gripper of model robotiq_2f85 in cell 'paper_cell' (1) "
        "is in use on level 1 (gripper on ur_right: op4 pick A)")
    assert info.value.op is not None and info.value.op.id == "op11"
    assert info.value.slot is not None and info.value.slot.models == ("robotiq_2f85",)
    match = match_cell(plan, F.cell(grippers=2, extra_jigs=(("asm_c", "jig_profile_l100_asm"),)), F.tooling())
    used = {match.assignment[o.slots["gripper"]].id for o in picks}
    assert used == {"gripper", "gripper_2"}


def test_abdc_with_one_gripper_chains_gripper_ops_and_runs_screws_beside_them() -> None:
    plan = match_tools(F.design(), F.sequence("ABDC"), F.tooling(), F.recipes())
    match = match_cell(plan, F.cell(), F.tooling())
    lv = match.levels
    gripper_levels = [lv[o.id] for o in plan.operations if "gripper" in o.slots]
    assert len(set(gripper_levels)) == len(gripper_levels)  # never two on one level
    screw_pick = next(o for o in plan.operations if o.kind == "pick_screw")
    assert lv[screw_pick.id] in gripper_levels  # in parallel with a gripper operation
    for o in plan.operations:
        assert all(lv[d] < lv[o.id] for d in o.depends_on)


def test_suggested_additions_make_it_pass() -> None:
    for notation in ("CABD", "CBAD", "ABCE"):
        plan = match_tools(F.design(), F.sequence(notation), F.tooling(), F.recipes())
        adds = suggest_additions(plan, F.cell(), F.tooling())
        assert adds and not any("budget" in a for a in adds)
        cell = F.cell(grippers=1 + sum("gripper" in a for a in adds),
                      extra_jigs=tuple((f"x{k}", "jig_connector_asm" if F.CONNECTOR in a else "jig_profile_l100_asm")
                                       for k, a in enumerate(a for a in adds if "jig" in a)))
        match_cell(plan, cell, F.tooling())
    plan = match_tools(F.design(), F.sequence("ABDC"), F.tooling(), F.recipes())
    assert suggest_additions(plan, F.cell(), F.tooling()) == []


def test_feeder_must_match_the_screwdriver_holder() -> None:
    db = F.tooling()
    db.screw_feeders[0].holder = "magnetic"
    plan = match_tools(F.design(), F.sequence("ABDC"), F.tooling(), F.recipes())
    with pytest.raises(CellMatchError, match="no screw feeder"):
        match_cell(plan, F.cell(), db)


def test_unknown_models_and_no_robots_are_bad_input() -> None:
    cell = F.cell()
    cell.jigs[1].model = "jig_mystery"
    with pytest.raises(PlanningInputError, match=r"cell\.json: jigs\[1\]\.model: unknown jig model 'jig_mystery'; tooling jigs are: jig_profile_l200"):
        check_cell(cell, F.tooling(), "cell.json")
    cell = F.cell()
    cell.tools[1].model = "schunk_egp"
    with pytest.raises(PlanningInputError, match=r"tools\[1\]\.model: unknown gripper model 'schunk_egp'"):
        check_cell(cell, F.tooling(), "cell.json")
    cell = F.cell()
    cell.robots = []
    with pytest.raises(PlanningInputError, match="a cell needs at least one robot"):
        check_cell(cell, F.tooling(), "cell.json")


def test_bop_poses_in_the_cell_frame() -> None:
    design, db, cell = F.design(), F.tooling(), F.cell()
    plan = match_tools(design, F.sequence("ABDC"), db, F.recipes())
    bop = build_bop(match_cell(plan, cell, db), design, db)
    ops = {o.id: o for o in bop.operations}
    # assembly frame = jig pose * part_poses[A's model] * inverse(A's design pose)
    frame = cell.jig("assembly_jig").pose * Pose.translation(0, 0, 0.02) * design.part("A").pose.inverse()
    place_b = ops["op7"].parameters
    assert place_b["target_jig"] == "assembly_jig" and place_b["robot"] == "ur_right"
    assert place_b["part_pose"]["position"] == pytest.approx((frame * design.part("B").pose).position)
    tcp = Pose(**place_b["part_pose"]) * Pose(**place_b["grasp"])
    assert Pose(**place_b["tcp_pose"]).is_close(tcp, 1e-9, 1e-9)
    pick_b = ops["op6"].parameters
    assert pick_b["part_pose"]["position"] == pytest.approx((cell.jig("jig_b").pose.position[0], 0.4, 0.81))
    # the gripper robot parks before the screwdriver comes in
    park = ops["op8"]
    assert park.kind == "go_home" and park.resources["robot"] == "ur_right" and park.depends_on == ["op7"]
    assert park.parameters["joints"] == cell.robot("ur_right").home
    fasten = ops["op10"].parameters
    assert "op8" in ops["op10"].depends_on
    assert fasten["hole_pose"]["position"] == pytest.approx((frame * design.fasteners[0].pose).position)
    assert fasten["approach"] == pytest.approx([0.0, 0.0, -1.0]) and fasten["torque"] == 3.0
    assert ops["op9"].parameters["feeder"] == "feeder_m5" and ops["op9"].parameters["holder"] == "vacuum"
    assert [o.kind for o in bop.operations[-2:]] == ["go_home", "go_home"]
    kpis = estimate(bop, cell, db)
    assert kpis.tooling_cost == 300 + 200 + 250 + 800 + 4500 + 3000 + 1500
    assert kpis.cycle_time is not None and kpis.energy is not None and kpis.energy > 0
    assert kpis.cycle_time > 3 * 5.0  # at least the unloads, then a chain of timed moves


def test_ur5e_home_tcp_matches_published_geometry() -> None:
    # zero joints: the arm stretched along -x (a2 + a3 = -0.8172 m), flange at d1 - d5 height
    p = ur5e_flange([0.0] * 6).position
    assert p == pytest.approx((-0.8172, -0.1333 - 0.0996, 0.1625 - 0.0997), abs=1e-9)
    assert home_tcp(F.cell(), "ur_right")[2] > 0.8


def test_transfer_moves_the_subassembly_between_assembly_frames() -> None:
    design, db = F.design(), F.tooling()
    cell = F.cell(grippers=2, extra_jigs=(("asm_c", "jig_profile_l100_asm"),))
    plan = match_tools(design, F.sequence("CABD"), db, F.recipes())
    bop = build_bop(match_cell(plan, cell, db), design, db)
    tr = next(o for o in bop.operations if o.kind == "transfer")
    assert tr.resources["from_jig"] == "assembly_jig" and tr.resources["target_jig"] == "asm_c"
    frame_a = cell.jig("assembly_jig").pose * Pose.translation(0, 0, 0.02) * design.part("A").pose.inverse()
    frame_c = cell.jig("asm_c").pose * Pose.translation(0, 0, 0.02) * design.part("C").pose.inverse()
    for pid in ("A", "B"):
        assert tr.parameters["from_part_poses"][pid]["position"] == pytest.approx((frame_a * design.part(pid).pose).position)
        assert tr.parameters["to_part_poses"][pid]["position"] == pytest.approx((frame_c * design.part(pid).pose).position)
    assert tr.parameters["insertion_direction"] == pytest.approx([-1.0, 0.0, 0.0])
    # the screws of the last join are driven in C's frame, after the transfer
    last = [o for o in bop.operations if o.kind == "fasten"][-1]
    assert last.parameters["hole_pose"]["position"] == pytest.approx((frame_c * design.fasteners[1].pose).position)
    park = next(o for o in bop.operations if o.id in last.depends_on and o.kind == "go_home")
    assert tr.id in park.depends_on


def test_infeasible_sequence_is_reported_not_matched() -> None:
    from planning.commands.plan import evaluate

    seq = F.sequence("ABDC")
    seq.joins[1].feasible = False
    seq.joins[1].blocked = ["-x: C collides with B", "+z: C collides with A"]
    seq.feasible = False
    out = evaluate(F.design(), seq, F.cell(), F.tooling(), F.recipes())
    assert not out.cell_match and out.bop is None
    assert out.reason == "infeasible: join F (C onto D): -x: C collides with B; +z: C collides with A"


def _cube_world(n_grippers: int, n_assembly: int):  # type: ignore[no-untyped-def]
    from fcm.cell import CellJig, Robot, Tool
    from fcm.design import Design, Joint, Part
    from fcm.sequence import AssemblySequence, Join
    from fcm.tooling import Gripper, Jig, ToolingDatabase

    ids = "ABCD"
    design = Design(name="cubes", parts=[Part(id=p, model="cube", mesh=f"{p}.stl", pose=Pose.translation(0.1 * i, 0, 0))
                                         for i, p in enumerate(ids)],
                    joints=[Joint(id=f"j{i}", parts=(ids[i], ids[i + 1]), axis=(1.0, 0.0, 0.0)) for i in range(3)])
    db = ToolingDatabase(grippers=[Gripper(model="g", serves=["cube"])], jigs=[Jig(model="cube_jig", holds=["cube"])])
    robots = [Robot(id=f"r{k}", base=Pose.translation(0.5 * k, -0.6, 0.0), tool=f"g{k}") for k in range(n_grippers)]
    tools = [Tool(id=f"g{k}", model="g", kind="gripper") for k in range(n_grippers)]
    jigs = [CellJig(id=f"in{k}", model="cube_jig", pose=Pose.translation(0.2 * k, 0.4, 0)) for k in range(4)]
    jigs += [CellJig(id=f"asm{k}", model="cube_jig", pose=Pose.translation(0.3 * k, 0.0, 0), role="assembly")
             for k in range(n_assembly)]
    cell = Cell(name="cubes_cell", robots=robots, tools=tools, jigs=jigs)
    # (A+B) and (C+D) built side by side, then C+D transferred onto A+B
    seq = AssemblySequence(notation="ABECDFG", parts=list(ids), joins=[
        Join(label="E", base="A", moving="B", parts=["A", "B"], joints=["j0"], direction=(-1.0, 0.0, 0.0)),
        Join(label="F", base="C", moving="D", parts=["C", "D"], joints=["j2"], direction=(-1.0, 0.0, 0.0)),
        Join(label="G", base="E", moving="F", parts=list(ids), joints=["j1"], direction=(-1.0, 0.0, 0.0))])
    return design, db, cell, seq


def test_subassembly_onto_subassembly_needs_two_assembly_jigs_and_two_grippers() -> None:
    from planning.cell_matching import _spans

    for grippers, assembly, ok in ((2, 2, True), (1, 2, False), (2, 1, False)):
        design, db, cell, seq = _cube_world(grippers, assembly)
        plan = match_tools(design, seq, db, None)
        if not ok:
            with pytest.raises(CellMatchError, match="is in use on level"):
                match_cell(plan, cell, db)
            continue
        match = match_cell(plan, cell, db)
        spans = _spans(plan, match.levels)
        slots = list(match.assignment)
        for i, a in enumerate(slots):  # no instance serves two overlapping uses
            for b in slots[i + 1:]:
                if match.assignment[a].id == match.assignment[b].id:
                    assert spans[a][1] < spans[b][0] or spans[b][1] < spans[a][0], (a, b)
        tr = next(o for o in plan.operations if o.kind == "transfer")
        assert match.assignment[tr.slots["from_jig"]].id != match.assignment[tr.slots["target_jig"]].id
        bop = build_bop(match, design, db)
        assert {o.parameters["grasp_source"] for o in bop.operations if o.kind == "pick"} == {"joint axis"}
