"""The MuJoCo scene of the paper cell: bodies, arm placement against the planner's FK."""

from __future__ import annotations

import numpy as np
import pytest
from sim_fixtures import CELL, DESIGN

import abilities.sim  # noqa: F401
from abilities.motion_planner.kinematics import RobotKinematics
from abilities.sim.scene import CellScene, build_scene, screw_size
from fcm.loaders import load_cell, load_design
from fcm.mesh import part_mesh
from fcm.pose import Pose


@pytest.fixture(scope="module")
def scene() -> CellScene:
    return build_scene(load_cell(CELL), load_design(DESIGN))


def test_paper_cell_has_every_object(scene: CellScene) -> None:
    m = scene.model
    bodies = {m.body(i).name for i in range(m.nbody)}
    geoms = {m.geom(i).name for i in range(m.ngeom)}
    for r in ("ur_left", "ur_right"):
        for link in ("base_link", "shoulder_link", "wrist_3_link", "tool0"):
            assert f"{r}/{link}" in bodies
    assert {"part/A", "part/B", "part/C", "screw/s_ab1", "screw/s_bc2", "bit/screwdriver"} <= bodies
    assert {"table", "floor", "jig/jig_a", "jig/jig_b", "jig/jig_c", "jig/assembly_jig", "feeder/feeder_m5",
            "ur_left/tool/screwdriver", "ur_right/tool/gripper"} <= geoms
    assert m.njnt == 12 and m.nq == 12 and m.nmocap == 3 + 4 + 1


def test_tools_hang_on_the_flanges(scene: CellScene) -> None:
    m = scene.model
    for robot, tool in (("ur_left", "screwdriver"), ("ur_right", "gripper")):
        g = m.geom(f"{robot}/tool/{tool}").id
        assert m.geom_bodyid[g] == scene.flange_body[robot]


def test_flange_matches_the_planner_kinematics(scene: CellScene) -> None:
    cell = scene.cell
    rng = np.random.default_rng(3)
    for r in cell.robots:
        kin = RobotKinematics(cell, r.id)
        for _ in range(5):
            q = rng.uniform(-np.pi, np.pi, 6)
            scene.set_joints(r.id, q)
            scene.forward()
            np.testing.assert_allclose(scene.flange_pose(r.id).matrix(), kin.flange(q), atol=1e-8)
            np.testing.assert_allclose(scene.tcp_pose(r.id).matrix(), kin.tcp_pose(q), atol=1e-8)
        scene.set_joints(r.id, r.home)
    scene.forward()


def test_parts_are_hidden_until_placed(scene: CellScene) -> None:
    g = scene.model.geom("part/A").id
    assert scene.model.geom_rgba[g][3] == 0.0
    target = Pose.from_xyz_rpy(0.1, 0.2, 0.8, 0.0, 0.0, 0.5)
    scene.set_part("A", target)
    scene.forward()
    got = scene.body_pose("part/A")
    np.testing.assert_allclose(got.matrix(), target.matrix(), atol=1e-9)
    assert scene.model.geom_rgba[g][3] == 1.0
    # the mesh is drawn where the part is: its world bounding box centre matches
    mesh = scene.model.geom_dataid[g]
    start, count = scene.model.mesh_vertadr[mesh], scene.model.mesh_vertnum[mesh]
    verts = scene.model.mesh_vert[start:start + count]
    world = scene.data.geom_xpos[g] + verts @ scene.data.geom_xmat[g].reshape(3, 3).T

    design = load_design(DESIGN)
    expected = target.apply(part_mesh(design, DESIGN, design.part("A")).vertices)
    np.testing.assert_allclose(world.min(axis=0), expected.min(axis=0), atol=1e-5)
    np.testing.assert_allclose(world.max(axis=0), expected.max(axis=0), atol=1e-5)
    scene.set_part("A", None)
    assert scene.model.geom_rgba[g][3] == 0.0


def test_unknown_names_list_what_exists(scene: CellScene) -> None:
    with pytest.raises(KeyError, match="available: ur_left, ur_right"):
        scene.set_joints("ur_middle", [0.0] * 6)
    with pytest.raises(KeyError, match="part/A"):
        scene.set_part("Z", None)


def test_screw_size_parses_metric_models() -> None:
    assert screw_size("M5x20") == pytest.approx((0.005, 0.020))
    assert screw_size("M2.5x8") == pytest.approx((0.0025, 0.008))
    assert screw_size("rivet") == pytest.approx((0.005, 0.010))
