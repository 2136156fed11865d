"""The paper example (examples/paper_profiles): it loads, its parts fit, its screws sit in
holes, all 8 sequences are geometrically feasible, and v1 vs v2 differ in reachability."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import manifold3d as mf
import numpy as np
import pytest
import trimesh
from fcm_fixtures import EXAMPLE, load_example_module, run_cli

import fcm

DESIGNS = ("design_v1.json", "design_v2.json")


@pytest.fixture(scope="module")
def check() -> ModuleType:
    return load_example_module("check_example")


@pytest.fixture(scope="module")
def cell() -> fcm.Cell:
    return fcm.load_cell(EXAMPLE / "cell.json")


@pytest.fixture(scope="module")
def tooling() -> fcm.ToolingDatabase:
    return fcm.load_tooling(EXAMPLE / "tooling.json")


@pytest.fixture(scope="module", params=DESIGNS)
def design(request: pytest.FixtureRequest) -> fcm.Design:
    return fcm.load_design(EXAMPLE / request.param)


def test_every_example_file_checks_ok() -> None:
    names = [*DESIGNS, "recipes.json", "tooling.json", "cell.json"]
    proc = run_cli("check", *names, cwd=EXAMPLE)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == [f"{n}: ok ({k})" for n, k in zip(names, ["design", "design", "recipes", "tooling", "cell"], strict=True)]


def test_designs_share_parts_and_joints_but_not_fasteners() -> None:
    v1, v2 = (fcm.load_design(EXAMPLE / d) for d in DESIGNS)
    assert v1.parts == v2.parts and v1.joints == v2.joints and v1.units == v2.units == "mm"
    assert [p.id for p in v1.parts] == ["A", "B", "C"]
    assert [j.parts for j in v1.joints] == [("A", "B"), ("B", "C")]
    assert len({p.model_name for p in v1.parts}) == 3  # A and C are different part models
    for d in (v1, v2):
        assert [len(d.fasteners_of(j.id)) for j in d.joints] == [2, 2]
    poses1 = {f.id: f.pose for f in v1.fasteners}
    for f in v2.fasteners:
        assert not f.pose.is_close(poses1[f.id], tol_m=1e-3), f.id


def test_recipes_cover_every_part_with_the_gripper(design: fcm.Design, tooling: fcm.ToolingDatabase) -> None:
    book = fcm.design_recipes(design)
    assert book is not None
    gripper = next(g for g in tooling.grippers if g.model == "robotiq_2f85")
    for part in design.parts:
        (recipe,) = book.for_part(part.model_name)
        assert recipe.gripper_model == "robotiq_2f85"
        assert part.model_name in gripper.serves
        assert set(recipe.io.open) == set(recipe.io.close) and recipe.io.open != recipe.io.close
        for grasp in (recipe.jig_grasp, recipe.assembly_grasp):
            # TCP +z points toward the part: down onto the part's top, between its side faces
            assert grasp.rotation()[:, 2] == pytest.approx((0, 0, -1))
            assert abs(grasp.position[1]) < 1e-9 and abs(grasp.position[2]) < 0.02


def test_meshes_are_watertight_and_sized_like_the_catalogue(design: fcm.Design) -> None:
    assert design.source is not None
    expected = {"profile_40x40_l200": (0.2, 0.04, 0.04), "profile_40x40_l160": (0.16, 0.04, 0.04),
                "connector_cube_40": (0.04, 0.04, 0.04)}
    for part in design.parts:
        mesh = fcm.mesh.part_mesh(design, design.source, part)
        assert mesh.is_watertight and mesh.is_volume, part.id
        np.testing.assert_allclose(mesh.extents, expected[part.model_name], atol=1e-6)
        np.testing.assert_allclose(mesh.bounds.mean(axis=0), 0, atol=1e-6)  # origin at the box centre
        box = float(np.prod(mesh.extents))
        assert 0.4 * box < mesh.volume < 0.9 * box  # slots, bores and holes removed, still mostly solid


def test_committed_meshes_are_what_the_script_makes() -> None:
    made = load_example_module("make_meshes").build()
    for name, mesh in made.items():
        committed = trimesh.load(EXAMPLE / "meshes" / f"{name}.stl", force="mesh")
        assert mesh.volume == pytest.approx(committed.volume, rel=1e-5), name
        np.testing.assert_allclose(mesh.bounds, committed.bounds, atol=1e-4)
        assert len(mesh.faces) == len(committed.faces)


def test_parts_touch_but_do_not_overlap_and_a_c_are_apart(design: fcm.Design, check: ModuleType) -> None:
    m = check.placed_meshes(design)
    for a, b in itertools.combinations("ABC", 2):
        assert abs(check.intersection_volume(m[a], m[b])) < check.VOLUME_TOLERANCE, (a, b)
    assert check.min_distance(m["A"], m["B"]) < 1e-6
    assert check.min_distance(m["B"], m["C"]) < 1e-6
    assert check.min_distance(m["A"], m["C"]) >= 0.005


def test_every_split_of_the_eight_sequences_is_feasible(design: fcm.Design, check: ModuleType) -> None:
    m = check.placed_meshes(design)
    step = check.paper_step(list(m.values()))
    assert step == pytest.approx(0.75 * math.sqrt(3) * 0.04, rel=1e-6)  # the cube is the smallest part
    for base, moving in check.SPLITS:
        free = check.free_directions([m[p] for p in base], [m[p] for p in moving], step)
        assert "+z" in free, (base, moving)  # stacked: lift the upper side off
        assert "-z" not in free, (base, moving)  # pushing the upper side down into the lower is blocked


def test_the_feasibility_test_sees_interlocking(check: ModuleType) -> None:
    # a peg in a blind hole can only leave along its axis: a check that cannot fail is no check
    block = trimesh.creation.box((0.1, 0.1, 0.1))
    assert check.intersection_volume(block, block) == pytest.approx(0.1 ** 3, rel=1e-6)
    solid = mf.Manifold.cube((0.1, 0.1, 0.1), center=True) - mf.Manifold.cylinder(0.0301, 0.006, 0.006, 32).translate((0, 0, 0.02))
    mesh = solid.to_mesh()
    cup = trimesh.Trimesh(np.asarray(mesh.vert_properties)[:, :3], np.asarray(mesh.tri_verts))
    peg = trimesh.creation.cylinder(radius=0.006, height=0.06, sections=32)
    peg.apply_translation((0, 0, 0.05))  # from z = 0.02 (the hole's bottom) to 0.08
    free = check.free_directions([cup], [peg], check.paper_step([cup, peg]))
    assert free == ["+z"]


def test_assembly_frame_sits_on_the_assembly_jig(cell: fcm.Cell, tooling: fcm.ToolingDatabase, check: ModuleType) -> None:
    design = fcm.load_design(EXAMPLE / "design_v2.json")
    frame = check.assembly_frame(cell, tooling, design)
    jig = cell.jig("assembly_jig")
    assert jig.role == "assembly"
    (model,) = [j for j in tooling.jigs if j.model == jig.model]
    assert model.holds == [design.part("A").model_name]  # only A's model: ABDC is the one sequence
    assert frame.is_close(fcm.Pose.translation(0.0, 0.0, 0.76), tol_m=1e-12)
    # A's bottom face lies on the jig's seat, 10 mm over the jig origin on the table top
    a_mesh = fcm.mesh.part_mesh(design, EXAMPLE / "design_v2.json", design.part("A"), placed=True)
    assert frame.apply(a_mesh.vertices)[:, 2].min() == pytest.approx(cell.table.pose.position[2] + 0.01)


def test_cell_layout_matches_the_paper(cell: fcm.Cell, tooling: fcm.ToolingDatabase) -> None:
    left, right = cell.robot("ur_left"), cell.robot("ur_right")
    assert cell.tool(left.tool or "").kind == "screwdriver" and cell.tool(left.tool or "").model == "likratec_eh2_r1030a"
    assert cell.tool(right.tool or "").kind == "gripper" and cell.tool(right.tool or "").model == "robotiq_2f85"
    assert cell.tool("screwdriver").tcp.position == pytest.approx((0, 0, 0.25))
    assert cell.tool("gripper").tcp.position == pytest.approx((0, 0, 0.15))
    top = cell.table.pose.position[2]
    for r in (left, right):
        assert r.base.position[2] == pytest.approx(top)  # mounted on the table
    assert left.base.position[0] < 0 < right.base.position[0]
    inputs = [j for j in cell.jigs if j.role == "input"]
    assert sorted(j.id for j in inputs) == ["jig_a", "jig_b", "jig_c"]
    for j in inputs:  # on the gripper robot's side of the table, top and bottom right
        assert j.pose.position[0] > 0
        assert j.pose.distance(right.base)[0] < j.pose.distance(left.base)[0]
    assert {np.sign(j.pose.position[1]) for j in inputs} == {-1.0, 1.0}
    assert cell.jig("assembly_jig").pose.is_close(cell.table.pose)
    feeder = cell.screw_feeders[0]
    assert feeder.pose.distance(left.base)[0] < feeder.pose.distance(right.base)[0] <= 1.2
    assert feeder.pose.rotation()[:, 2] == pytest.approx((0, 0, -1))
    half = np.asarray(cell.table.size[:2]) / 2
    for p in [*(j.pose for j in cell.jigs), feeder.pose, left.base, right.base]:
        assert np.all(np.abs(np.asarray(p.position[:2]) - cell.table.pose.position[:2]) < half)
        assert np.all(np.asarray(p.position) > cell.workspace.min) and np.all(np.asarray(p.position) < cell.workspace.max)


def test_cell_models_are_in_the_tooling_database(cell: fcm.Cell, tooling: fcm.ToolingDatabase) -> None:
    design = fcm.load_design(EXAMPLE / "design_v2.json")
    jig_models = {j.model: j for j in tooling.jigs}
    for cj in cell.jigs:
        assert cj.model in jig_models
        for held in jig_models[cj.model].holds:
            assert held in jig_models[cj.model].part_poses
    held = {m for cj in cell.jigs if cj.role == "input" for m in jig_models[cj.model].holds}
    assert held == {p.model_name for p in design.parts}  # an input jig for every part model
    (driver,) = tooling.screwdrivers
    (feeder,) = tooling.screw_feeders
    assert driver.model == cell.tool("screwdriver").model
    assert feeder.model == cell.screw_feeders[0].model and feeder.holder == driver.holder
    for f in design.fasteners:
        assert f.model in driver.screw_models and f.model in feeder.screw_models
        assert f.torque <= driver.max_torque
    for item in [*tooling.grippers, *tooling.jigs, *tooling.screwdrivers, *tooling.screw_feeders]:
        assert item.price > 0  # EUR


def test_v1_screws_enter_from_underneath_into_the_table(cell: fcm.Cell, tooling: fcm.ToolingDatabase, check: ModuleType) -> None:
    design = fcm.load_design(EXAMPLE / "design_v1.json")
    for r in check.fastener_reach(design, cell, tooling):
        assert r.approach == pytest.approx((0, 0, 1))  # driven upwards
        assert r.height_over_table < -0.15, r  # the screwdriver flange would be inside the table


def test_v2_screws_are_driven_down_within_comfortable_reach(cell: fcm.Cell, tooling: fcm.ToolingDatabase, check: ModuleType) -> None:
    design = fcm.load_design(EXAMPLE / "design_v2.json")
    for r in check.fastener_reach(design, cell, tooling):
        assert r.approach == pytest.approx((0, 0, -1))
        assert r.shoulder_distance <= 0.6, r
        assert r.height_over_table > 0.3, r


def _hole_volume(meshes: dict[str, trimesh.Trimesh], f: fcm.Fastener, check: ModuleType,
                 radius: float, offset: float, depth: float, start: float = 5e-4) -> float:
    """Material [m^3] in a thin cylinder along the fastener axis from `start` to `start +
    depth` [m] past the entry; with `offset` [m] > 0, the most material of four such
    cylinders shifted sideways by `offset` along the fastener's +-x and +-y."""
    if offset > 0:
        return max(_shifted_volume(meshes, f, check, radius, shift, depth, start)
                   for shift in ((offset, 0), (-offset, 0), (0, offset), (0, -offset)))
    return _shifted_volume(meshes, f, check, radius, (0.0, 0.0), depth, start)


def _shifted_volume(meshes: dict[str, trimesh.Trimesh], f: fcm.Fastener, check: ModuleType,
                    radius: float, shift: tuple[float, float], depth: float, start: float) -> float:
    cyl = trimesh.creation.cylinder(radius=radius, height=depth, sections=16)
    cyl.apply_translation((shift[0], shift[1], depth / 2 + start))
    cyl.apply_transform(f.pose.matrix())
    return sum(check.intersection_volume(m, cyl) for m in meshes.values())


def test_every_fastener_sits_in_a_hole(design: fcm.Design, check: ModuleType) -> None:
    meshes = check.placed_meshes(design)
    for f in design.fasteners:
        # the screw's path (through the upper part and 10 mm into the lower) is empty ...
        assert _hole_volume(meshes, f, check, 0.0015, 0.0, 0.049) < 1e-10, f.id
        # ... while 8 mm beside it there is metal for most of that length
        side = _hole_volume(meshes, f, check, 0.0015, 0.008, 0.049)
        assert side > 0.5 * math.pi * 0.0015 ** 2 * 0.049, f.id
        # and the entry is on a face of a part: metal begins right there beside the axis, and
        # that part's face is at the entry (just outside may be air, or the next part for the
        # screws that a later part covers)
        full = math.pi * 0.0015 ** 2 * 0.001
        assert _hole_volume(meshes, f, check, 0.0015, 0.008, 0.001, start=1e-5) > 0.9 * full, f.id
        axis = np.asarray(f.approach)
        assert any(np.isclose(np.abs(axis) @ m.bounds[k], np.abs(axis) @ f.pose.position, atol=1e-6)
                   for m in meshes.values() for k in (0, 1)), f.id


def test_check_script_runs(example_dir: Path) -> None:
    proc = subprocess.run([sys.executable, str(example_dir / "check_example.py")], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count("NOT reachable") == 4 and proc.stdout.count("(reachable)") == 4
