"""The tool and its fingers swept along every motion (abilities/sim/tool_check.py), and held
parts against the part the other robot carries (carried.py), on the paper's cell.

Ground truth is computed here, independently of the checks: the posed meshes (the URDF's
finger links at the opening, the profiles' meshes from the design) intersected with
manifold3d along the trajectory's samples, the flange from the planner's forward kinematics.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import trimesh
from sim_fixtures import CELL, DESIGN, TOOLING, Caller, common_thickness

from abilities.sim.backend import SimBackend, from_files
from abilities.sim.errors import MotionCollision, PartCollision, ToolCollision
from abilities.sim.fingers import finger_meshes, max_opening
from abilities.sim.part_check import PartCheckOptions
from fcm.mesh import part_mesh
from fcm.pose import Pose

GRASP = Pose.from_xyz_rpy(0, 0, 0.005, math.pi, 0, 0)
"""The tooling's grasp of A: TCP 5 mm above the part origin, +z down, fingers along y."""




DEEP = 4 * PartCheckOptions().deviation
"""A common solid this thick [m] must have been found: the checks' straight segments stray
up to `deviation` (0.5 mm) from the real motion, so a shallow corner contact may be found a
few samples late (the box of the common solid is thicker than the penetration)."""


def _placed(backend: SimBackend, part: str, pose: Pose) -> trimesh.Trimesh:
    """`part`'s mesh as the design file gives it (hollow profiles), placed at `pose`."""
    d = backend.services.ctx.design
    return part_mesh(d, d.source, d.part(part)).copy().apply_transform(pose.matrix())


def _approach(backend: SimBackend, call: Caller, gap: float) -> tuple[list[list[float]], Pose]:
    """A and B spawned, ur_right's TCP 60 mm above A's grasp, the straight approach down to it
    planned; then (a program planned on a stale cell state) B moved parallel beside A, its
    face `gap` [m] from A's +y face. Returns the approach."""
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="B", jig="jig_b")
    a = backend.part_poses()["A"]
    tcp = a * GRASP
    traj = call("plan_trajectory", state=call("get_cell_state"), robot="ur_right", target=Pose.translation(0, 0, 0.06) * tcp)
    call("execute_trajectory", robot="ur_right", trajectory=traj)
    approach = call("plan_linear", state=call("get_cell_state"), robot="ur_right", target=tcp)
    backend.services.twin.parts["B"].pose = a * Pose.translation(0, 0.040 + gap, 0)
    return approach, tcp


def _open_fingers(backend: SimBackend, q: list[float]) -> dict[str, trimesh.Trimesh]:
    services = backend.services
    flange = services.planner.kin["ur_right"].flange(np.asarray(q))
    tool = services.ctx.cell.tool("gripper")
    return {k: m.apply_transform(flange) for k, m in finger_meshes(max_opening(), tool.tcp.matrix()).items()}


def test_open_fingers_sweeping_through_a_neighbour_fail_naming_it(backend: SimBackend, call: Caller) -> None:
    """B 10 mm beside A: the TCP's path down to A's grasp is free (B's near face is 30 mm off
    the TCP), but the open fingers (86 mm between the pads, up to 74 mm off the TCP along y)
    come down through B. The robot-robot check (`check_motion`, the planner's world, whose
    2F-85 is the same turned geometry) is off: the exact tool check alone must find it."""
    backend.services.options = replace(backend.services.options, check_motion=False)
    approach, tcp = _approach(backend, call, 0.010)
    b = _placed(backend, "B", backend.part_poses()["B"])
    assert not b.contains([tcp.position])[0]
    # ground truth, every 5th sample: the last with every finger out of B, the first with one deep in it
    depth = [max(common_thickness(m, b) for m in _open_fingers(backend, approach[i]).values()) for i in range(0, len(approach), 5)]
    deep = next(k for k, d in enumerate(depth) if d > DEEP)
    free = max(k for k in range(deep) if depth[k] < 0)
    links = {k for k, m in _open_fingers(backend, approach[5 * deep]).items() if common_thickness(m, b) > 0}
    with pytest.raises(ToolCollision, match=r"finger '\w+' of tool 'gripper' on robot 'ur_right' penetrates part 'B' "
                                            r"by \d+\.\d mm \d\.\d+ s into its trajectory") as err:
        call("execute_trajectory", robot="ur_right", trajectory=approach)
    e = err.value
    assert e.other == "B" and e.link in links and e.pairs == (("gripper", "B"),)
    # the time: the first contact found lies between the ground truth's free and deep samples
    times = backend.services._as_trajectory("ur_right", approach).times
    assert float(times[5 * free]) - 1e-9 <= e.after and e.after + float(times[1]) <= float(times[5 * deep]) + 1e-9
    # the depth: the thickness of the deepest intersection at the end, bounded by B's 40 mm and positive
    assert 0 < e.depth <= 0.040 + 1e-6


def test_the_robot_motion_check_sees_the_open_fingers_in_the_neighbour_too(backend: SimBackend, call: Caller) -> None:
    """The same approach with every check on: the planner's world (its 2F-85 placed like the
    twin's, fingers along the TCP y) finds the gripper in B first and stops the robot."""
    approach, _ = _approach(backend, call, 0.010)
    with pytest.raises(MotionCollision, match=r"robot 'ur_right' collides .*: gripper-B"):
        call("execute_trajectory", robot="ur_right", trajectory=approach)


def test_a_neighbour_clear_of_the_open_fingers_passes(backend: SimBackend, call: Caller) -> None:
    """B 60 mm beside A (its face 80 mm from the TCP, beyond the open fingers' 74 mm): free."""
    approach, _ = _approach(backend, call, 0.060)
    b = _placed(backend, "B", backend.part_poses()["B"])
    assert all(common_thickness(m, b) < 0 for i in range(0, len(approach), 20) for m in _open_fingers(backend, approach[i]).values())
    call("execute_trajectory", robot="ur_right", trajectory=approach)
    call("gripper_close", gripper="gripper", part="A")
    assert backend.services.twin.parts["A"].robot == "ur_right"


def test_held_parts_crossing_in_parallel_fail_naming_both() -> None:
    """ur_right carries A (as grasped) and ur_left B (forced onto its flange, 300 mm out along
    flange z), both sent to the same point at the same time. Each path is free against the
    other robot standing still (ur_right's is checked so, first); ur_left's, checked against A
    as it moves, meets it. The robot-robot check (`check_motion`) is off: the exact part check
    alone must find it."""
    backend = from_files(CELL, DESIGN, tooling=TOOLING)
    backend.services.options = replace(backend.services.options, check_motion=False)
    call = Caller(backend)
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="B", jig="jig_b")
    services = backend.services
    twin, cell = services.twin, services.ctx.cell
    for part, robot, tool, offset in (("A", "ur_right", "gripper", cell.tool("gripper").tcp * GRASP.inverse()),
                                      ("B", "ur_left", "screwdriver", Pose.translation(0, 0, 0.30))):
        p = twin.parts[part]
        p.robot, p.tool, p.offset = robot, tool, offset
    twin.finger_width["gripper"] = 0.040
    down = Pose.from_xyz_rpy(0.0, 0.0, 1.0, math.pi, 0, 0)  # where A's grasp TCP goes: A's centre 5 mm below
    right = call("plan_trajectory", state=call("get_cell_state"), robot="ur_right", target=down)
    left = call("plan_trajectory", state=call("get_cell_state"), robot="ur_left",
                target=down * Pose.translation(0, 0, -0.005 - 0.30) * cell.tool("screwdriver").tcp)
    kin = services.planner.kin
    t_right = services._as_trajectory("ur_right", right)
    t_left = services._as_trajectory("ur_left", left)

    def pose_at(traj, robot: str, part: str, t: float) -> Pose:  # type: ignore[no-untyped-def]
        q = np.array([np.interp(t, traj.times, traj.array()[:, j]) for j in range(6)])
        return Pose.from_matrix(kin[robot].flange(q)) * twin.parts[part].offset

    # ground truth: the meshes of A and B along both motions, from the same start time
    ts = np.linspace(0.0, max(float(t_left.times[-1]), float(t_right.times[-1])), 200)
    depth = [common_thickness(_placed(backend, "A", pose_at(t_right, "ur_right", "A", t)),
                        _placed(backend, "B", pose_at(t_left, "ur_left", "B", t))) for t in ts]
    deep = next(k for k, d in enumerate(depth) if d > DEEP)
    free = max(k for k in range(deep) if depth[k] < 0)
    assert free > 0, "the case must make A and B meet on the way, not at the start"
    # and neither path meets the other part standing at the other robot's start
    a0, b0 = pose_at(t_right, "ur_right", "A", 0.0), pose_at(t_left, "ur_left", "B", 0.0)
    assert all(common_thickness(_placed(backend, "A", pose_at(t_right, "ur_right", "A", t)), _placed(backend, "B", b0)) < 0 for t in ts)
    assert all(common_thickness(_placed(backend, "B", pose_at(t_left, "ur_left", "B", t)), _placed(backend, "A", a0)) < 0 for t in ts)
    ids = [call.start("execute_trajectory", branch="right", robot="ur_right", trajectory=right),
           call.start("execute_trajectory", branch="left", robot="ur_left", trajectory=left)]
    done = {c.call_id: c for c in (call.wait(), call.wait())}
    assert done[ids[0]].error is None
    err = done[ids[1]].error
    assert isinstance(err, PartCollision) and (err.part, err.other) == ("B", "A") and err.pairs == (("B", "A"),)
    assert "part 'B' held by robot 'ur_left' penetrates part 'A'" in str(err)
    assert float(ts[free]) - 1e-6 <= err.after and err.after + 0.002 <= float(ts[deep]) + 1e-6  # 500 Hz samples


def test_the_twins_open_gripper_is_the_planners_model() -> None:
    """The twin's body and finger links fully open are, vertex for vertex, the motion
    planner's 2F-85 as the planner places it on the flange (`collision.tool_shapes`: the
    URDF's collision geometry merged in its base frame, turned a quarter turn about the
    flange z by `robotiq_2f85_mount`): both close the fingers along the TCP y (the grasps'),
    where the URDF's own frame has them along x."""
    from abilities.motion_planner.collision import bvh_mesh, robotiq_2f85_mesh, tool_shapes
    from abilities.sim.fingers import base_mesh, mount
    from fcm.loaders import load_cell

    cell = load_cell(CELL)
    tool = next(t for t in cell.tools if t.kind == "gripper")
    tcp = tool.tcp.matrix()
    (shape,) = tool_shapes(cell, tool)
    planner = bvh_mesh(shape.geometry).copy().apply_transform(shape.local)
    twin = [base_mesh().copy().apply_transform(mount(tcp)), *finger_meshes(max_opening(), tcp).values()]
    ours = np.unique(np.round(np.vstack([m.vertices for m in twin]), 7), axis=0)
    theirs = np.unique(np.round(np.asarray(planner.vertices), 7), axis=0)
    assert ours.shape == theirs.shape and np.allclose(ours, theirs, atol=1e-6)
    # the pads (the geometry 5-15 mm above the TCP) spread along y; in the URDF frame along x
    for pts, spread, thin in ((ours, 1, 0), (theirs, 1, 0), (np.asarray(robotiq_2f85_mesh().vertices), 0, 1)):
        near_tcp = pts[np.abs(pts[:, 2] - 0.14) < 0.005]
        assert np.ptp(near_tcp[:, spread]) > 0.09 and np.ptp(near_tcp[:, thin]) < 0.03


def test_the_screwdriver_lowered_beside_a_part_fails_naming_it() -> None:
    """ur_left's screwdriver (the planner's cylinder: radius 30 mm, from the flange to 15 mm
    short of the 250 mm TCP) lowered 200 mm straight down beside B (a 40 mm cube put, after
    planning, with its face 15 mm from the TCP's line): the TCP passes B, the cylinder does
    not. The robot-robot check (which would see it in the planner's world) is off: the exact
    tool check alone must find it."""
    from abilities.motion_planner.collision import SCREWDRIVER_CLEARANCE, SCREWDRIVER_RADIUS

    backend = from_files(CELL, DESIGN, tooling=TOOLING)
    backend.services.options = replace(backend.services.options, check_motion=False)
    call = Caller(backend)
    call("spawn_part", part="B", jig="jig_b")
    top = Pose.from_xyz_rpy(-0.1, 0.0, 1.2, math.pi, 0, 0)
    bottom = Pose.translation(0, 0, -0.2) * top
    traj = call("plan_trajectory", state=call("get_cell_state"), robot="ur_left", target=top)
    call("execute_trajectory", robot="ur_left", trajectory=traj)
    down = call("plan_linear", state=call("get_cell_state"), robot="ur_left", target=bottom)
    b_pose = Pose.translation(-0.1 + 0.015 + 0.020, 0.0, 1.1)
    backend.services.twin.parts["B"].pose = b_pose
    b = _placed(backend, "B", b_pose)
    length = 0.25 - SCREWDRIVER_CLEARANCE
    kin = backend.services.planner.kin["ur_left"]

    def cylinder(q: list[float]) -> trimesh.Trimesh:
        c = trimesh.creation.cylinder(radius=SCREWDRIVER_RADIUS, height=length, sections=64)
        return c.apply_translation((0, 0, length / 2)).apply_transform(kin.flange(np.asarray(q)))

    depth = [common_thickness(cylinder(q), b) for q in down[::5]]
    deep = next(k for k, d in enumerate(depth) if d > DEEP)
    free = max(k for k in range(deep) if depth[k] < 0)
    assert max(depth) == pytest.approx(0.015, abs=1e-3)  # the cylinder's 30 mm radius less the 15 mm
    with pytest.raises(ToolCollision, match=r"tool 'screwdriver' on robot 'ur_left' penetrates part 'B' by \d+\.\d mm") as err:
        call("execute_trajectory", robot="ur_left", trajectory=down)
    e = err.value
    assert e.other == "B" and e.link == "body" and e.pairs == (("screwdriver", "B"),)
    times = backend.services._as_trajectory("ur_left", down).times
    assert float(times[5 * free]) - 1e-9 <= e.after and e.after + float(times[1]) <= float(times[5 * deep]) + 1e-9
    assert e.depth == pytest.approx(0.015, abs=1.5e-3)
