"""The 2F-85's fingers swept through their closing and opening motion (abilities/sim/finger_motion.py)
on the paper's profiles A and B (40 x 40 x 200 mm, hollow, centred on their origins).

The scene: A lifted `LIFT` above its jig (standing on a riser the twin does not model), B
beside it, parallel, lower: B's top `DROP` below A's centre, its face `gap` beyond the closed
pad's outer face (A's face + the pad's 6.35 mm). Fully open, the pads' lower ends stay above B
(about 6 mm above A's centre); closed on A's 40 mm width, the pads stand between A and B and
the other links above B's top. In between, the pads travel on the linkage's arc, lower as
they close: with B 3 mm beyond the closed pad they cross B's top corner; 15 mm beyond, they
have risen above it before they get there.

Ground truth, independent of the sweep: the URDF's finger links posed at openings 0.25 mm
apart (`fingers.finger_meshes`, pinocchio's kinematics) and B's mesh from the design file,
intersected with manifold3d.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_fixtures import Caller, common_thickness

from abilities.sim.backend import SimBackend
from abilities.sim.errors import ToolCollision
from abilities.sim.fingers import finger_meshes, max_opening
from abilities.sim.part_check import PartCheckOptions
from fcm.mesh import part_mesh
from fcm.pose import Pose

GRASP = Pose.from_xyz_rpy(0, 0, 0.005, math.pi, 0, 0)
"""The tooling's grasp of A: TCP 5 mm above the part origin, +z down, fingers along y."""
PAD = 0.00635
"""The pad's thickness across the closing direction [m] (URDF)."""
LIFT = 0.045
"""How far A stands above its jig [m], so that B (lower) stays clear of the jig's box."""
DROP = 0.001
"""B's top below A's centre [m]."""



def _scene(backend: SimBackend, call: Caller, gap: float) -> None:
    """A lifted, B beside and below it (see the module docstring), then ur_right's TCP moved
    to A's grasp: 60 mm above it, then straight down, fingers open."""
    call("spawn_part", part="A", jig="jig_a")
    call("spawn_part", part="B", jig="jig_b")
    parts = backend.services.twin.parts
    parts["A"].pose = Pose.translation(0, 0, LIFT) * parts["A"].pose
    a = parts["A"].pose
    parts["B"].pose = a * Pose.translation(0, 0.020 + PAD + gap + 0.020, -DROP - 0.020)
    tcp = a * GRASP
    for target, linear in ((Pose.translation(0, 0, 0.06) * tcp, False), (tcp, True)):
        traj = call("plan_linear" if linear else "plan_trajectory", state=call("get_cell_state"), robot="ur_right",
                    target=target)
        call("execute_trajectory", robot="ur_right", trajectory=traj)


def _scan(backend: SimBackend, link: str, other: str, w0: float, w1: float) -> list[tuple[float, float]]:
    """(opening [m], thickness [m]) of `link` posed at openings from `w0` to `w1` 0.25 mm
    apart, with the flange where it stands, against `other`'s mesh where it is."""
    services = backend.services
    flange = services.twin.flange("ur_right", 1e9).matrix()  # after the motions ended
    tool = next(t for t in services.ctx.cell.tools if t.id == "gripper")
    d = services.ctx.design
    b = part_mesh(d, d.source, d.part(other)).copy().apply_transform(backend.part_poses()[other].matrix())
    out = []
    for w in np.linspace(w0, w1, round(abs(w1 - w0) / 2.5e-4) + 1):
        m = finger_meshes(float(w), tool.tcp.matrix())[link].apply_transform(flange)
        out.append((float(w), common_thickness(m, b, none=0.0)))
    return out


def test_closing_pads_cross_a_neighbour_both_end_states_clear(backend: SimBackend, call: Caller) -> None:
    _scene(backend, call, 0.003)  # the approach passes: the open fingers stay above B
    with pytest.raises(ToolCollision, match=r"closing gripper 'gripper' on part 'A': finger '(left|right)_inner_finger_pad' "
                                            r"meets part 'B' at an opening of \d+\.\d mm \(0\.\d+ s into gripper_close, "
                                            r"t = \d+\.\d+ s\) and would penetrate it by \d+\.\d mm") as err:
        call("gripper_close", gripper="gripper", part="A")
    e = err.value
    assert e.ability == "gripper_close" and e.other == "B" and e.part == "A" and e.pairs == (("gripper", "B"),)
    assert backend.services.twin.parts["A"].robot is None  # not picked
    scan = _scan(backend, e.link, "B", max_opening(), 0.040)
    assert scan[0][1] == 0.0 and scan[-1][1] == 0.0  # both end states clear of B
    deep = max(th for _, th in scan)
    assert deep > 0.002
    # the first contact: no later than where the pad is `SURE` into B (the tolerance B is
    # shrunk by, plus the sweep's 1.25 x deviation bound), no earlier than where it touches
    sure = backend.services.part_geometry().tolerance + 1.25 * PartCheckOptions().deviation
    touches = next(w for w, th in scan if th > 0.0)
    inside = next(w for w, th in scan if th > sure)
    assert inside - 2.5e-4 <= e.opening <= touches + 2.5e-4
    assert e.depth == pytest.approx(deep, abs=3e-4)  # how deep it would go had it closed on
    assert e.time > 0 and 0 < e.after < backend.registry["gripper_close"].duration


def test_a_neighbour_15_mm_beyond_the_closed_pad_lets_it_grasp(backend: SimBackend, call: Caller) -> None:
    _scene(backend, call, 0.015)
    call("gripper_close", gripper="gripper", part="A")
    assert backend.services.twin.parts["A"].robot == "ur_right"
    scan = _scan(backend, "left_inner_finger_pad", "B", max_opening(), 0.040) + \
        _scan(backend, "right_inner_finger_pad", "B", max_opening(), 0.040)
    assert max(th for _, th in scan) == 0.0  # truly clear: not a missed hit


def test_opening_into_a_neighbour_fails_the_release(backend: SimBackend, call: Caller) -> None:
    """A grasped with B clear (15 mm), then B moved 3 mm beyond the closed pad (a part placed
    while the gripper held A): opening sweeps the pads back up through B's top corner."""
    _scene(backend, call, 0.015)
    call("gripper_close", gripper="gripper", part="A")
    a = backend.services.twin.parts["A"]
    a_pose = backend.part_poses()["A"]
    backend.services.twin.parts["B"].pose = a_pose * Pose.translation(0, 0.020 + PAD + 0.003 + 0.020, -DROP - 0.020)
    with pytest.raises(ToolCollision, match=r"opening gripper 'gripper' on part 'A': finger '\w+' meets part 'B' at an opening") as err:
        call("gripper_open", gripper="gripper", part="A")
    e = err.value
    assert e.ability == "gripper_open" and e.other == "B" and a.robot == "ur_right"  # still held
    scan = _scan(backend, e.link, "B", 0.040, max_opening())
    assert scan[0][1] == 0.0 and scan[-1][1] == 0.0 and max(th for _, th in scan) > 0.001
    sure = backend.services.part_geometry().tolerance + 1.25 * PartCheckOptions().deviation
    inside = next(w for w, th in scan if th > sure)
    touches = next(w for w, th in scan if th > 0.0)
    assert touches - 2.5e-4 <= e.opening <= inside + 2.5e-4  # opening: the gap grows
    assert e.depth == pytest.approx(max(th for _, th in scan), abs=3e-4)
