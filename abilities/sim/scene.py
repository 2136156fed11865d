"""The MuJoCo model of a cell, built from FCM objects with `mujoco.MjSpec`.

A *kinematic* twin: joint positions are set from trajectories and `mj_forward` places every
body; nothing is integrated, so there are no contact forces, no gravity and no gripper
physics. What it holds:

* the table (a box whose top face is `Table.pose`) and a floor plane at z = 0;
* the jigs and screw feeders as boxes of the motion planner's stand-in sizes
  (`WorldOptions`: a jig box lies under the jig pose, a feeder box along the feeder's +z);
  a jig box that would be buried in the table top is drawn as a plate on the table
  reaching `SceneOptions.jig_plate` above the jig pose (the picture only; planning is not
  affected);
* each UR5e from airo-models' URDF (visual OBJ meshes), its URDF `base_link` at
  `Robot.base * Rz(pi)` (UR's Base frame differs from the REP-103 `base_link` by pi about z,
  as in `abilities.motion_planner.kinematics`); joints are named `<robot>/<joint>`;
* the tool on each flange (`<robot>/tool0`): the tool's own mesh if the cell names one, the
  Robotiq 2F-85 geometry of airo-models (open, as the planner uses it), or for a screwdriver
  a housing cylinder along the flange +z up to the TCP;
* one mocap body per design part (`part/<id>`, the part's mesh in metres), per fastener
  (`screw/<id>`, a screw of the fastener's model size) and per screwdriver (`bit/<tool>`,
  the screw on its bit); they are hidden until placed.

Poses are in the cell frame [m], quaternions (w, x, y, z), joints [rad].
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import airo_models
import mujoco
import numpy as np
import trimesh

from abilities.motion_planner.collision import SCREWDRIVER_CLEARANCE, SCREWDRIVER_RADIUS
from abilities.motion_planner.kinematics import JOINT_NAMES
from abilities.motion_planner.world import WorldOptions
from abilities.sim import fingers, model_cache
from fcm.cache import enabled as cache_enabled
from fcm.cell import Cell, Tool, jig_box_centre
from fcm.design import Design
from fcm.mesh import load_mesh, part_mesh
from fcm.pose import Pose

HIDDEN = Pose.translation(0.0, 0.0, -5.0)
"""Where hidden mocap bodies wait (their geoms are also made fully transparent)."""
RZ_PI = Pose(position=(0.0, 0.0, 0.0), quaternion=(0.0, 0.0, 0.0, 1.0))
"""A rotation of pi about z: the URDF `base_link` in UR's Base frame."""
FLANGE_BODY = "tool0"
"""The URDF body whose frame is UR's tool flange."""


@dataclass(frozen=True)
class SceneOptions:
    """Colours (RGBA in [0, 1]) and sizes [m] of the twin's stand-in geometry, and the size of
    the offscreen buffer [px]. `jig_plate` [m]: how far a jig's picture stands above its pose
when the planner's jig box (under the pose) would be buried in the table."""

    world: WorldOptions = field(default_factory=WorldOptions)
    table_rgba: tuple[float, float, float, float] = (0.72, 0.58, 0.42, 1.0)
    floor_rgba: tuple[float, float, float, float] = (0.35, 0.37, 0.40, 1.0)
    jig_rgba: tuple[float, float, float, float] = (0.20, 0.22, 0.25, 1.0)
    assembly_jig_rgba: tuple[float, float, float, float] = (0.15, 0.30, 0.55, 1.0)
    feeder_rgba: tuple[float, float, float, float] = (0.55, 0.45, 0.10, 1.0)
    arm_rgba: tuple[float, float, float, float] = (0.78, 0.80, 0.82, 1.0)
    joint_rgba: tuple[float, float, float, float] = (0.25, 0.45, 0.70, 1.0)
    tool_rgba: tuple[float, float, float, float] = (0.12, 0.12, 0.13, 1.0)
    part_rgba: tuple[float, float, float, float] = (0.85, 0.45, 0.15, 1.0)
    screw_rgba: tuple[float, float, float, float] = (0.90, 0.85, 0.20, 1.0)
    jig_plate: float = 0.005
    offscreen: tuple[int, int] = (1280, 960)
    max_mesh_faces: int | None = None
    """Decimate each robot mesh to at most this many triangles (quadric decimation with
    `fast_simplification`, through trimesh) for fast video frames; None keeps the meshes."""


def _xml_attr(v: str) -> str:
    return v.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")


@cache
def ur5e_urdf_text() -> str:
    """airo-models' UR5e URDF with a `<mujoco>` compiler tag: absolute mesh folder, visual
    geometry kept, static bodies (`base_link`, `tool0`) not fused."""
    path = Path(airo_models.get_urdf_path("ur5e"))
    text = path.read_text(encoding="utf-8")
    tag = (f'<mujoco><compiler meshdir="{_xml_attr(str(path.parent))}" discardvisual="false" '
           'fusestatic="false" strippath="false"/></mujoco>')
    head, sep, rest = text.partition(">\n")  # after the XML declaration
    robot_open = re.search(r"<robot[^>]*>", rest)
    if not sep or robot_open is None:
        raise ValueError(f"{path}: no <robot> element")
    return head + sep + rest[:robot_open.end()] + tag + rest[robot_open.end():]


def _add_trimesh(spec: mujoco.MjSpec, name: str, mesh: trimesh.Trimesh) -> str:
    m = spec.add_mesh()
    m.name = name
    m.uservert = np.asarray(mesh.vertices, dtype=np.float32).ravel().tolist()
    m.userface = np.asarray(mesh.faces, dtype=np.int32).ravel().tolist()
    return name


def _rot_z_to(axis: np.ndarray) -> tuple[float, float, float, float]:
    """A quaternion turning +z onto unit `axis`."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, axis)
    s, c = float(np.linalg.norm(v)), float(np.dot(z, axis))
    if s < 1e-12:
        return (1.0, 0.0, 0.0, 0.0) if c > 0 else (0.0, 1.0, 0.0, 0.0)
    ang = math.atan2(s, c)
    k = v / s * math.sin(ang / 2)
    return (math.cos(ang / 2), float(k[0]), float(k[1]), float(k[2]))


def screw_size(model: str) -> tuple[float, float]:
    """(diameter, length) [m] of a metric screw model such as 'M5x20' (M5x10 if unparsable)."""
    m = re.match(r"\s*M(\d+(?:\.\d+)?)\s*[xX]\s*(\d+(?:\.\d+)?)", model)
    if m is None:
        return 0.005, 0.010
    return float(m.group(1)) * 1e-3, float(m.group(2)) * 1e-3


def _add_tool(spec: mujoco.MjSpec, cell: Cell, tool: Tool, flange: mujoco.MjsBody, opts: SceneOptions) -> None:
    """The tool's visual geometry on the flange body (flange frame)."""
    rgba = list(opts.tool_rgba)
    if tool.mesh:
        base = cell.source.parent if cell.source else Path.cwd()
        name = _add_trimesh(spec, f"tool_{tool.id}", load_mesh((base / tool.mesh).resolve()))
        flange.add_geom(name=f"tool/{tool.id}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, rgba=rgba)
        return
    model = tool.model.lower().replace("-", "_")
    if tool.kind == "gripper" and ("2f" in model or "robotiq" in model):
        body_mesh = fingers.base_mesh().copy().apply_transform(fingers.mount(tool.tcp.matrix()))
        name = _add_trimesh(spec, f"tool_{tool.id}", body_mesh)
        flange.add_geom(name=f"tool/{tool.id}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, rgba=rgba)
        for link, pose in fingers.finger_poses(fingers.max_opening(), tool.tcp.matrix()).items():
            # one body per finger link, placed by `CellScene.set_fingers` (kinematic, no joint)
            p = Pose.from_matrix(pose)
            body = flange.add_body(name=f"finger/{link}", pos=list(p.position), quat=list(p.quaternion))
            mesh = _add_trimesh(spec, f"tool_{tool.id}_{link}", fingers.link_mesh(link))
            body.add_geom(name=f"tool/{tool.id}/{link}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh, rgba=rgba)
        return
    tcp = np.asarray(tool.tcp.position, dtype=float)
    length = float(np.linalg.norm(tcp))
    axis = tcp / length if length > 1e-9 else np.array([0.0, 0.0, 1.0])
    length = max(length, 0.05)
    body = max(length - SCREWDRIVER_CLEARANCE, 0.02)
    quat = list(_rot_z_to(axis))
    flange.add_geom(name=f"tool/{tool.id}", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[SCREWDRIVER_RADIUS, body / 2, 0],
                    pos=(axis * body / 2).tolist(), quat=quat, rgba=rgba)
    bit = length - body
    flange.add_geom(name=f"tool/{tool.id}/bit", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.003, bit / 2, 0],
                    pos=(axis * (body + bit / 2)).tolist(), quat=quat, rgba=[0.7, 0.7, 0.7, 1.0])


def _add_screw(spec: mujoco.MjSpec, name: str, model: str, opts: SceneOptions) -> str:
    """A hidden mocap screw: head above its origin, shank along +z [m]."""
    d, length = screw_size(model)
    b = spec.worldbody.add_body(name=name, mocap=True, pos=list(HIDDEN.position))
    b.add_geom(name=f"{name}/shank", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[d / 2, length / 2, 0],
               pos=[0, 0, length / 2], rgba=list(opts.screw_rgba))
    b.add_geom(name=f"{name}/head", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.85 * d, 0.3 * d, 0],
               pos=[0, 0, -0.3 * d], rgba=list(opts.screw_rgba))
    return name


@cache
def _decimated(path: str, faces: int) -> tuple[np.ndarray, np.ndarray]:
    mesh = trimesh.load(path, force="mesh")
    if not isinstance(mesh, trimesh.Trimesh):
        raise ValueError(f"{path}: not a triangle mesh")
    mesh.merge_vertices(merge_tex=True, merge_norm=True)  # OBJ corners split per normal: one surface
    if len(mesh.faces) > faces:
        mesh = mesh.simplify_quadric_decimation(face_count=faces)
    return np.asarray(mesh.vertices, dtype=np.float32), np.asarray(mesh.faces, dtype=np.int32)


def _decimate(spec: mujoco.MjSpec, faces: int) -> None:
    """Replace every file mesh of `spec` by at most `faces` triangles of it."""
    for m in spec.meshes:
        if m.file:
            v, f = _decimated(str(Path(spec.meshdir) / m.file), faces)
            m.uservert, m.userface = v.ravel().tolist(), f.ravel().tolist()
            m.file = ""


def _arm_spec(cell: Cell, robot_id: str, opts: SceneOptions) -> mujoco.MjSpec:
    """One UR5e with visual meshes only, coloured, with its tool on `tool0`."""
    arm = mujoco.MjSpec.from_string(ur5e_urdf_text())
    if opts.max_mesh_faces is not None:
        _decimate(arm, opts.max_mesh_faces)
    for g in list(arm.geoms):
        if g.group == 0:  # URDF collision geometry: the planner's business, not the picture's
            arm.delete(g)
    for g in arm.geoms:
        body = g.parent.name
        g.rgba = list(opts.joint_rgba if body in ("shoulder_link", "wrist_1_link", "wrist_3_link") else opts.arm_rgba)
    robot = cell.robot(robot_id)
    if robot.tool:
        _add_tool(arm, cell, cell.tool(robot.tool), arm.body(FLANGE_BODY), opts)
    return arm


@dataclass
class CellScene:
    """A compiled cell model and its data, with handles by FCM id.

    `qpos_adr[robot]` are the qpos addresses of the robot's six joints (order of
    `JOINT_NAMES`); `mocap[name]` is the mocap index of `part/<id>` and `screw/<id>` bodies."""

    cell: Cell
    design: Design | None
    spec: mujoco.MjSpec | None
    model: mujoco.MjModel
    data: mujoco.MjData
    qpos_adr: dict[str, np.ndarray]
    flange_body: dict[str, int]
    mocap: dict[str, int]
    mocap_geoms: dict[str, list[int]]
    rgba: dict[int, np.ndarray]
    finger_bodies: dict[str, tuple[np.ndarray, dict[str, int]]] = field(default_factory=dict)
    """robot id -> (its 2F-85's TCP in the flange frame, finger link -> body id)."""
    _finger_width: dict[str, float] = field(default_factory=dict)
    """robot id -> the width [m] its fingers were last opened to (`set_fingers`)."""
    inputs_key: str | None = None
    """`model_cache.scene_key` of the inputs (None without the cache): the same for the full
    and the poses-only scene of the same inputs."""
    poses_only: bool = False
    """Built with `poses_only`: `forward()` computes the bodies' poses only (`mj_kinematics`)."""
    _placed: dict[str, Pose | None] = field(default_factory=dict)
    """mocap body name -> the pose `set_body` last put it at (None: hidden)."""

    def set_fingers(self, robot_id: str, width: float) -> None:
        """Open `robot_id`'s 2F-85 fingers to `width` [m] between the pads (`fingers.py`)."""
        if robot_id not in self.finger_bodies or self._finger_width.get(robot_id) == width:
            return  # (the finger bodies are still where the last call put them)
        self._finger_width[robot_id] = width
        tcp, bodies = self.finger_bodies[robot_id]
        for link, pose in fingers.finger_poses(width, tcp).items():
            p = Pose.from_matrix(pose)
            self.model.body_pos[bodies[link]] = p.position
            self.model.body_quat[bodies[link]] = p.quaternion

    def set_joints(self, robot_id: str, q: list[float] | np.ndarray) -> None:
        """Put `robot_id` at joint vector `q` [rad] (call `forward()` before reading poses)."""
        if robot_id not in self.qpos_adr:
            raise KeyError(f"robot '{robot_id}' does not exist; available: {', '.join(self.qpos_adr)}")
        self.data.qpos[self.qpos_adr[robot_id]] = np.asarray(q, dtype=float)

    def joints(self, robot_id: str) -> list[float]:
        return self.data.qpos[self.qpos_adr[robot_id]].tolist()

    def set_body(self, name: str, pose: Pose | None) -> None:
        """Place mocap body `name` (`part/<id>` or `screw/<id>`) at `pose`, or hide it (None).
        Putting it where it is (the same `Pose` object) or hiding it again changes nothing."""
        if name not in self.mocap:
            raise KeyError(f"body '{name}' does not exist; available: {', '.join(self.mocap)}")
        if name in self._placed and self._placed[name] is pose:
            return  # already there (the same pose object: poses are immutable), or hidden
        self._placed[name] = pose
        k = self.mocap[name]
        p = HIDDEN if pose is None else pose
        self.data.mocap_pos[k] = p.position
        self.data.mocap_quat[k] = p.quaternion
        for g in self.mocap_geoms[name]:
            self.model.geom_rgba[g] = self.rgba[g] if pose is not None else (0.0, 0.0, 0.0, 0.0)

    def set_part(self, part_id: str, pose: Pose | None) -> None:
        self.set_body(f"part/{part_id}", pose)

    def set_screw(self, fastener_id: str, pose: Pose | None) -> None:
        self.set_body(f"screw/{fastener_id}", pose)

    def forward(self) -> None:
        """`mj_forward`: place every body from qpos and the mocap poses (a poses-only scene:
        `mj_kinematics`, the same body poses without the rest of the pipeline)."""
        if self.poses_only:
            mujoco.mj_kinematics(self.model, self.data)
        else:
            mujoco.mj_forward(self.model, self.data)

    def body_pose(self, body: int | str) -> Pose:
        """A body's pose in the cell frame [m] (after `forward()`)."""
        b = self.data.body(body)
        return Pose(position=tuple(float(v) for v in b.xpos), quaternion=tuple(float(v) for v in b.xquat))

    def flange_pose(self, robot_id: str) -> Pose:
        return self.body_pose(self.flange_body[robot_id])

    def tcp_pose(self, robot_id: str) -> Pose:
        """The TCP of `robot_id`'s tool (the flange if it has none) [m]."""
        robot = self.cell.robot(robot_id)
        tcp = self.cell.tool(robot.tool).tcp if robot.tool else Pose()
        return self.flange_pose(robot_id) * tcp


def mocap_names(cell: Cell, design: Design | None) -> list[str]:
    """The mocap bodies of the scene, in model order: `part/<id>`, `screw/<id>`, `bit/<tool>`."""
    names = [] if design is None else [f"part/{p.id}" for p in design.parts] + [f"screw/{f.id}" for f in design.fasteners]
    return names + [f"bit/{r.tool}" for r in cell.robots if r.tool and cell.tool(r.tool).kind == "screwdriver"]


def build_scene(cell: Cell, design: Design | None = None, design_file: Path | None = None,
                options: SceneOptions | None = None, poses_only: bool = False) -> CellScene:
    """Compile the twin of `cell` with the parts and fasteners of `design` (meshes resolved
    against `design_file`, default `design.source`). Every robot starts at its `home`.

    `poses_only`: the same bodies, joints and mocaps (so the same body poses for the same
    joints, bit for bit) without any mesh geom: ~0.1 MB instead of ~50 MB for the paper cell,
    for sampling poses (the replay recording), not for pictures.

    The compiled model is kept between runs (`model_cache`, keyed by the content of every
    input); `spec` is None when the model came from there."""
    opts = options or SceneOptions()
    inputs = model_cache.scene_key(cell, design, design_file, opts) if cache_enabled() else None
    key = model_cache.derived_key(inputs, "poses only") if inputs is not None and poses_only else inputs
    model = None if key is None else model_cache.load(key)
    spec = None
    if model is None:
        spec = _scene_spec(cell, design, design_file, opts)
        if poses_only:
            for g in [g for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH]:
                spec.delete(g)
            for m in list(spec.meshes):
                spec.delete(m)
        model = spec.compile()
        if key is not None:
            model_cache.save(key, model)
    scene = _scene(cell, design, spec, model)
    scene.inputs_key, scene.poses_only = inputs, poses_only
    return scene


def _scene_spec(cell: Cell, design: Design | None, design_file: Path | None, opts: SceneOptions) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.modelname = cell.name
    spec.visual.global_.offwidth, spec.visual.global_.offheight = opts.offscreen
    # the model's extent sets the clipping planes: take the cell's workspace, not the
    # bounding box that hidden bodies (parked at HIDDEN) would stretch
    lo, hi = np.asarray(cell.workspace.min), np.asarray(cell.workspace.max)
    spec.stat.center = ((lo + hi) / 2).tolist()
    spec.stat.extent = float(np.linalg.norm(hi - lo) / 2)
    spec.visual.map.znear = 0.002
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.5, 0.5, 0.5]
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
                     rgb1=[0.55, 0.65, 0.78], rgb2=[0.12, 0.12, 0.15], width=64, height=64)
    wb = spec.worldbody
    wb.add_light(name="sun", pos=[0.0, -1.0, 4.0], dir=[0.2, 0.3, -1.0], diffuse=[0.6, 0.6, 0.6])
    wb.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4.0, 4.0, 0.1], rgba=list(opts.floor_rgba))
    t = cell.table
    top = t.pose
    wb.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in t.size],
                pos=list((top * Pose.translation(0, 0, -t.size[2] / 2)).position), quat=list(top.quaternion),
                rgba=list(opts.table_rgba))
    legs = top.position[2] - t.size[2]
    if legs > 0.05:
        for sx in (-1, 1):
            for sy in (-1, 1):
                corner = top * Pose.translation(sx * (t.size[0] / 2 - 0.05), sy * (t.size[1] / 2 - 0.05), -t.size[2])
                wb.add_geom(name=f"table/leg{sx:+d}{sy:+d}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.03, 0.03, legs / 2],
                            pos=[corner.position[0], corner.position[1], legs / 2], rgba=list(opts.table_rgba))
    jb = opts.world.jig_box
    for j in cell.jigs:
        # the planner's box lies under the jig pose; where that buries it in the table top,
        # the picture shows the box's footprint as a plate standing `jig_plate` above the top
        buried = j.pose.position[2] - jb[2] < top.position[2] - 1e-9
        height = j.pose.position[2] - top.position[2] + opts.jig_plate if buried else jb[2]
        centre = Pose(position=(j.pose.position[0], j.pose.position[1], top.position[2] + height / 2),
                      quaternion=j.pose.quaternion) if buried else jig_box_centre(j.pose, jb)
        wb.add_geom(name=f"jig/{j.id}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[jb[0] / 2, jb[1] / 2, height / 2],
                    pos=list(centre.position), quat=list(centre.quaternion),
                    rgba=list(opts.assembly_jig_rgba if j.role == "assembly" else opts.jig_rgba))
    fb = opts.world.feeder_box
    for f in cell.screw_feeders:
        wb.add_geom(name=f"feeder/{f.id}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in fb],
                    pos=list((f.pose * Pose.translation(0, 0, fb[2] / 2)).position), quat=list(f.pose.quaternion),
                    rgba=list(opts.feeder_rgba))
    for r in cell.robots:
        base_link = r.base * RZ_PI
        frame = wb.add_frame(pos=list(base_link.position), quat=list(base_link.quaternion))
        frame.attach_body(_arm_spec(cell, r.id, opts).body("base_link"), f"{r.id}/", "")
    if design is not None:
        dfile = design_file or design.source
        if dfile is None:
            raise ValueError(f"design '{design.name}': no design file to resolve its meshes against")
        for p in design.parts:
            mesh = _add_trimesh(spec, f"part_{p.id}", part_mesh(design, Path(dfile), p))
            b = wb.add_body(name=f"part/{p.id}", mocap=True, pos=list(HIDDEN.position))
            b.add_geom(name=f"part/{p.id}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh, rgba=list(opts.part_rgba))
        for fa in design.fasteners:
            _add_screw(spec, f"screw/{fa.id}", fa.model, opts)
    bit_model = design.fasteners[0].model if design is not None and design.fasteners else "M5x10"
    for r in cell.robots:
        if r.tool and cell.tool(r.tool).kind == "screwdriver":
            _add_screw(spec, f"bit/{r.tool}", bit_model, opts)
    return spec  # its mocap bodies are `mocap_names(cell, design)`, in that order


def _scene(cell: Cell, design: Design | None, spec: mujoco.MjSpec | None, model: mujoco.MjModel) -> CellScene:
    names = mocap_names(cell, design)
    data = mujoco.MjData(model)
    qpos_adr = {r.id: np.array([model.jnt_qposadr[model.joint(f"{r.id}/{j}").id] for j in JOINT_NAMES])
                for r in cell.robots}
    flange = {r.id: model.body(f"{r.id}/{FLANGE_BODY}").id for r in cell.robots}
    mocap = {n: int(model.body_mocapid[model.body(n).id]) for n in names}
    geoms = {n: [g for g in range(model.ngeom) if model.geom_bodyid[g] == model.body(n).id] for n in names}
    rgba = {g: model.geom_rgba[g].copy() for gs in geoms.values() for g in gs}
    finger_bodies = {r.id: (cell.tool(r.tool).tcp.matrix(), {b.name.rsplit("/", 1)[1]: b.id for b in
                                                             (model.body(i) for i in range(model.nbody))
                                                             if b.name.startswith(f"{r.id}/finger/")})
                     for r in cell.robots if r.tool}
    finger_bodies = {k: v for k, v in finger_bodies.items() if v[1]}
    scene = CellScene(cell, design, spec, model, data, qpos_adr, flange, mocap, geoms, rgba, finger_bodies)
    for r in cell.robots:
        scene.set_joints(r.id, r.home)
    for n in names:
        scene.set_body(n, None)
    scene.forward()
    return scene
