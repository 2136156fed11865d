"""The tool check's grasp part (abilities/sim/grasp_part.py): the open fingers may enter only
the part the gripper has just released (on the straight retreat) or is about to grasp (on
the straight approach), never a neighbour near the TCP, on the paper's cell.

Ground truth is computed here, independently of the checks: the URDF's finger links at the
full opening posed by the planner's forward kinematics along the trajectory's samples,
intersected with the profiles' meshes from the design by manifold3d.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh
from sim_fixtures import CELL, DESIGN, Caller, common_thickness

from abilities.motion_planner import PlanningFailure, StartInCollision
from abilities.sim.backend import SimBackend, from_files
from abilities.sim.errors import ToolCollision
from abilities.sim.fingers import finger_meshes, max_opening
from abilities.sim.grasp_part import grasped_at
from abilities.sim.part_check import PartCheckOptions
from fcm.mesh import part_mesh
from fcm.pose import Pose

GRASP = Pose.from_xyz_rpy(0, 0, 0.005, math.pi, 0, 0)
"""The tooling's grasp of A and B: TCP 5 mm above the part origin, +z down, fingers along y."""
DEEP = 4 * PartCheckOptions().deviation
"""A common solid this thick [m] is a real penetration, not a graze the segments may miss."""
UP = Pose.translation(0, 0, 0.06)
"""60 mm straight up (cell z), the pick's approach distance."""




def _placed(backend: SimBackend, part: str) -> trimesh.Trimesh:
    d = backend.services.ctx.design
    return part_mesh(d, d.source, d.part(part)).copy().apply_transform(backend.part_poses()[part].matrix())


def _open_fingers(backend: SimBackend, q: list[float]) -> dict[str, trimesh.Trimesh]:
    services = backend.services
    flange = services.planner.kin["ur_right"].flange(np.asarray(q))
    tool = services.ctx.cell.tool("gripper")
    return {k: m.apply_transform(flange) for k, m in finger_meshes(max_opening(), tool.tcp.matrix()).items()}


def _box_gap(backend: SimBackend, part: str, point: np.ndarray) -> float:
    """Distance [m] of a cell point from `part`'s mesh box (its own frame), computed here."""
    d = backend.services.ctx.design
    lo, hi = part_mesh(d, d.source, d.part(part)).bounds
    local = backend.part_poses()[part].inverse().apply(np.asarray([point]))[0]
    return float(np.linalg.norm(np.maximum(0.0, np.maximum(lo - local, local - hi))))


def _move(call: Caller, tcp: Pose) -> None:
    """ur_right's TCP to `tcp`: a free motion to 60 mm above it, then straight down."""
    for plan, target in (("plan_trajectory", UP * tcp), ("plan_linear", tcp)):
        traj = call(plan, state=call("get_cell_state"), robot="ur_right", target=target)
        call("execute_trajectory", robot="ur_right", trajectory=traj)


def test_the_retreat_after_a_release_fails_in_a_neighbour_near_the_tcp() -> None:
    """A picked at its grasp and released in jig_a; then B (40 mm cube) set beside A, its face
    5 mm from A's, 25 mm from the TCP: within `grasp_tolerance` (here 30 mm), so the old rule
    (any free part whose box holds the TCP within it) allowed the fingers into B; the retreat
    is planned before B is moved there (the planner now refuses it, test below). The open fingers (pads 43 mm off the TCP) stand in B from the start of
    the straight retreat: it fails naming B, the part released being A. (The support settle
    is off: A released in jig_a would drop 10 mm onto the jig's stand-in box; the robot-robot
    check, whose world has the planner's grasp contacts, too: the tool check alone.)"""
    backend = from_files(CELL, DESIGN, tooling=CELL.parent / "tooling.json")
    backend.services.options = replace(backend.services.options, grasp_tolerance=0.030, check_support=False,
                                       check_motion=False)
    call = Caller(backend)
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="B", jig="jig_b")
    a = backend.part_poses()["A"]
    tcp = a * GRASP
    _move(call, tcp)
    call("gripper_close", gripper="gripper", part="A")
    call("gripper_open", gripper="gripper", part="A")
    # planned before B is moved there: the planner, told the twin's rule, refuses it after
    retreat = call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=UP * tcp)
    backend.services.twin.parts["B"].pose = a * Pose.translation(0, 0.040 + 0.005, 0)
    gap = _box_gap(backend, "B", np.asarray(tcp.position))
    assert gap == pytest.approx(0.025, abs=1e-6) and gap <= backend.services.options.grasp_tolerance
    # ground truth: the open fingers in B at the start, and B's deepest common solid on the way
    b = _placed(backend, "B")
    start = {k: common_thickness(m, b) for k, m in _open_fingers(backend, retreat[0]).items()}
    links = {k for k, d in start.items() if d > DEEP}
    assert links, "the case must put the open fingers into B"
    deepest = max(common_thickness(m, b) for q in retreat[::5] for m in _open_fingers(backend, q).values())
    with pytest.raises(ToolCollision, match=r"finger '\w+' of tool 'gripper' on robot 'ur_right' penetrates part 'B' "
                                            r"by \d+\.\d mm 0\.000 s into its trajectory") as err:
        call("execute_trajectory", robot="ur_right", trajectory=retreat)
    e = err.value
    assert e.other == "B" and e.link in links and e.after == 0.0
    assert start[e.link] - 1e-4 <= e.depth <= deepest + 1e-3  # the hit link's common solid with B, 6-7 mm


def _released_off_centre(backend: SimBackend, call: Caller) -> Pose:
    """ur_right's TCP put 30 mm off A's centre along A's y before A is spawned (no part in
    the way), then A spawned in jig_a, put in the gripper (the grasp forged off centre) and
    released: the open fingers' left pad (43 mm off the TCP) stands 13 mm inside A's face.
    The forged grasp has the fingers in A already, so the release is made without the finger
    checks (the opening sweep, `finger_motion.py`, rightly finds them in A). Returns the TCP."""
    a = backend.services.ctx.jig_part_pose("jig_a", "A")
    tcp = a * Pose.translation(0, 0.030, 0) * GRASP
    _move(call, tcp)
    call("spawn_part", part="A", jig="jig_a")
    services = backend.services
    p = services.twin.parts["A"]
    p.robot, p.tool = "ur_right", "gripper"
    p.offset = services.twin.flange("ur_right", backend.now()).inverse() * p.pose
    services.twin.finger_width["gripper"] = 0.040
    options = services.options
    services.options = replace(options, check_fingers=False)
    call("gripper_open", gripper="gripper", part="A")
    services.options = options
    return tcp


def test_the_released_part_is_allowed_on_the_straight_retreat_only() -> None:
    """A released with the open fingers in it (a common solid over 2 mm thick, ground truth): a retreat
    along the TCP x (off the straight line) fails naming A; the straight retreat up passes,
    A being the part released. The robot-robot check (the planner's world: the gripper in
    the part released allowed, the side motion leaving its line too) and the support settle
    are off: the tool check alone."""
    backend = from_files(CELL, DESIGN, tooling=CELL.parent / "tooling.json")
    backend.services.options = replace(backend.services.options, check_motion=False, check_support=False)
    call = Caller(backend)
    tcp = _released_off_centre(backend, call)
    a = _placed(backend, "A")
    q0 = call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=UP * tcp)
    assert max(common_thickness(m, a) for m in _open_fingers(backend, q0[0]).values()) > DEEP
    side = call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=tcp * Pose.translation(0.03, 0, 0))
    with pytest.raises(ToolCollision, match=r"penetrates part 'A'") as err:
        call("execute_trajectory", robot="ur_right", trajectory=side)
    assert err.value.other == "A" and err.value.link != "body"
    up = call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=UP * tcp)
    call("execute_trajectory", robot="ur_right", trajectory=up)
    assert np.allclose(backend.services.twin.tcp("ur_right", backend.now() + 10.0).position, (UP * tcp).position, atol=1e-4)


def test_an_approach_off_every_known_grasp_gets_no_allowance() -> None:
    """The straight approach down to a TCP 30 mm off A's centre (A's only known grasp, the
    tooling's, is at its centre): the open fingers come down into A (ground truth) and it
    fails naming A; the same approach to A's grasp is free and A is grasped."""
    backend = from_files(CELL, DESIGN, tooling=CELL.parent / "tooling.json")
    backend.services.options = replace(backend.services.options, check_motion=False)
    call = Caller(backend)
    call("spawn_part", part="A", jig="jig_a")
    a_pose = backend.part_poses()["A"]
    off = a_pose * Pose.translation(0, 0.030, 0) * GRASP
    traj = call("plan_trajectory", state=call("get_cell_state"), robot="ur_right", target=UP * off)
    call("execute_trajectory", robot="ur_right", trajectory=traj)
    with pytest.raises(PlanningFailure, match=r"gripper-A|A-gripper"):  # the planner: the twin's rule
        call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=off)
    told = call("get_cell_state")
    told["allowed_contacts"].append(["gripper", "A"])  # a caller's state allowing it: the twin still refuses
    down = call("plan_linear", state=told, robot="ur_right", target=off)
    a = _placed(backend, "A")
    assert max(common_thickness(m, a) for m in _open_fingers(backend, down[-1]).values()) > DEEP
    with pytest.raises(ToolCollision, match=r"finger '\w+' of tool 'gripper' on robot 'ur_right' penetrates part 'A'"):
        call("execute_trajectory", robot="ur_right", trajectory=down)


def test_without_a_known_grasp_the_nearest_part_only() -> None:
    """No tooling, no BOP: the end TCP's grasp part is the one free part whose box is
    nearest it within `grasp_tolerance`, not every part near it."""
    backend = from_files(CELL, DESIGN)
    call = Caller(backend)
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="B", jig="jig_b")
    services = backend.services
    a = backend.part_poses()["A"]
    services.twin.parts["B"].pose = a * Pose.translation(0, 0.040 + 0.012, 0)  # B's face 32 mm off A's centre
    tool = services.ctx.cell.tool("gripper")
    near_a = (a * Pose.translation(0, 0.015, 0) * GRASP).matrix()  # 5 mm inside A's box, 17 mm from B's
    assert _box_gap(backend, "B", near_a[:3, 3]) < services.options.grasp_tolerance
    assert grasped_at(services, tool, near_a, backend.now()) == "A"
    near_b = (a * Pose.translation(0, 0.030, 0) * GRASP).matrix()  # 10 mm outside A's box, 2 mm from B's
    assert grasped_at(services, tool, near_b, backend.now()) == "B"
    far = (a * Pose.translation(0, -0.045, 0) * GRASP).matrix()  # 25 mm off A, farther from B
    assert grasped_at(services, tool, far, backend.now()) is None


def test_the_bops_grasps_name_the_part_and_only_at_them() -> None:
    """BOP only (the compiler's golden paper BOP, no tooling): C's pick grasp is 40 mm along
    its x from its centre. The end TCP at it names C; at C's centre (inside C's box, 40 mm
    from its only known grasp) no part: a part with known grasps is grasped at them only."""
    golden = CELL.parents[2] / "tests" / "compiler" / "golden" / "paper_abdc.bop.json"
    backend = from_files(CELL, DESIGN, bop=golden)
    call = Caller(backend)
    call("spawn_part", part="C", jig="jig_c")
    services = backend.services
    tool = services.ctx.cell.tool("gripper")
    c = backend.part_poses()["C"]
    at_grasp = (c * Pose.translation(0.04, 0, 0) * GRASP).matrix()
    assert grasped_at(services, tool, at_grasp, backend.now()) == "C"
    assert grasped_at(services, tool, (c * GRASP).matrix(), backend.now()) is None
    assert _box_gap(backend, "C", (c * GRASP).position) == 0.0


def test_an_approach_to_a_known_grasp_may_enter_its_part(tmp_path: Path) -> None:
    """The approach of the test above, with that off-centre TCP made one of A's known grasps
    (a tooling file with it added): the open fingers come down into A all the same (ground
    truth), and pass, A being the part about to be grasped there."""
    tooling = json.loads((CELL.parent / "tooling.json").read_text())
    grasps = tooling["grippers"][0]["grasps"]["profile_40x40_l200"]
    grasps.append({"position": [0.0, 0.030, 0.005], "quaternion": [0.0, 1.0, 0.0, 0.0]})
    (tmp_path / "tooling.json").write_text(json.dumps(tooling))
    backend = from_files(CELL, DESIGN, tooling=tmp_path / "tooling.json")
    backend.services.options = replace(backend.services.options, check_motion=False)
    call = Caller(backend)
    call("spawn_part", part="A", jig="jig_a")
    off = backend.part_poses()["A"] * Pose.translation(0, 0.030, 0) * GRASP
    traj = call("plan_trajectory", state=call("get_cell_state"), robot="ur_right", target=UP * off)
    call("execute_trajectory", robot="ur_right", trajectory=traj)
    down = call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=off)
    a = _placed(backend, "A")
    assert max(common_thickness(m, a) for m in _open_fingers(backend, down[-1]).values()) > DEEP
    call("execute_trajectory", robot="ur_right", trajectory=down)


def _a_and_b_beside(backend: SimBackend, call: Caller) -> Pose:
    """A in jig_a; B (40 mm cube) moved beside A, its face 5 mm from A's, its box 25 mm from
    A's grasp TCP (inside a 30 mm `grasp_tolerance`): the open fingers at that TCP stand in
    B (ground truth, manifold3d). Returns the TCP."""
    backend.services.options = replace(backend.services.options, grasp_tolerance=0.030, check_support=False)
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="B", jig="jig_b")
    a = backend.part_poses()["A"]
    backend.services.twin.parts["B"].pose = a * Pose.translation(0, 0.040 + 0.005, 0)
    tcp = a * GRASP
    assert _box_gap(backend, "B", np.asarray(tcp.position)) <= backend.services.options.grasp_tolerance
    q = backend.services.planner.ik("ur_right", tcp)[0]
    b = _placed(backend, "B")
    assert max(common_thickness(m, b) for m in _open_fingers(backend, q).values()) > DEEP
    return tcp


def test_the_planner_refuses_the_fingers_in_a_neighbour_of_the_grasp() -> None:
    """The planner's grasp contacts are the tool check's grasp parts (`grasp_part.py`): the
    straight approach onto A's grasp with B beside (open fingers in B at the end) fails
    naming the gripper and B; with B back in its jig the same approach plans and runs (the
    fingers entering the grasped part itself: `test_an_approach_to_a_known_grasp_may_enter_its_part`)."""
    backend = from_files(CELL, DESIGN, tooling=CELL.parent / "tooling.json")
    call = Caller(backend)
    tcp = _a_and_b_beside(backend, call)
    above = call("plan_trajectory", state=call("get_cell_state"), robot="ur_right", target=UP * tcp)
    call("execute_trajectory", robot="ur_right", trajectory=above)
    with pytest.raises(PlanningFailure, match=r"gripper-B|B-gripper"):
        call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=tcp)
    backend.services.twin.parts["B"].pose = backend.services.ctx.jig_part_pose("jig_b", "B")
    down = call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=tcp)
    call("execute_trajectory", robot="ur_right", trajectory=down)


def test_the_planner_refuses_the_retreat_with_a_neighbour_in_the_fingers() -> None:
    """A grasped and released in jig_a with B beside it afterwards (the first test's case):
    the planner's straight retreat now starts in collision naming the gripper and B (the
    part released, A, is the only one allowed)."""
    backend = from_files(CELL, DESIGN, tooling=CELL.parent / "tooling.json")
    call = Caller(backend)
    backend.services.options = replace(backend.services.options, grasp_tolerance=0.030, check_support=False)
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="B", jig="jig_b")
    a = backend.part_poses()["A"]
    tcp = a * GRASP
    _move(call, tcp)
    call("gripper_close", gripper="gripper", part="A")
    call("gripper_open", gripper="gripper", part="A")
    backend.services.twin.parts["B"].pose = a * Pose.translation(0, 0.040 + 0.005, 0)
    with pytest.raises(StartInCollision, match=r"gripper-B|B-gripper"):
        call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=UP * tcp)
