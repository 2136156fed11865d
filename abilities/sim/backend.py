"""The `sim` backend: the VM's abilities answered by the kinematic MuJoCo twin of the cell.

    plvm assembly.pl --backend sim --backend-option bop=bop.json --report report.json

The backend keeps a simulated clock. `start(call)` runs the ability at the current time
`now()` (its effect on the twin happens then) and schedules its completion at
`now() + duration`: a trajectory takes its duration [s], grippers and screwdrivers the
registry's nominal durations, every other ability 0 s. `wait_next()` returns the completion
with the earliest end time and advances the clock to it, so two branches' motions overlap in
simulated time and a robot's joints at any time are interpolated along its running
trajectory. A failing ability (a planning failure, a refused gripper or screwdriver action,
an unknown name) completes at once with the typed exception as its `error`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from abilities.motion_planner import MotionPlanner
from abilities.registry import REGISTRY, AbilityRegistry
from abilities.sim.context import SimContext, SimSetupError, load_context, planner_options
from abilities.sim.errors import PartCollision, ToolCollision
from abilities.sim.failure import Failure, describe
from abilities.sim.fingers import max_opening
from abilities.sim.model_cache import LAYOUTS, replay_layout
from abilities.sim.recording import REPLAY_MESH_FACES, PoseRecorder, Samplers
from abilities.sim.scene import CellScene, SceneOptions, build_scene
from abilities.sim.services import MotionCollision, SimError, SimOptions, SimServices
from abilities.sim.twin import pose_from_list
from fcm.cache import cache_folder
from fcm.errors import FCMError
from fcm.files import OutsideOutputFolder, confined
from fcm.pose import Pose
from vm.backend import AbilityCall, CallRecord, Completion, SimulatedTime, StateMismatch

SIM_STATE_VERSION = 1
"""Version of the dict `SimBackend.save_state` returns."""

VIDEO_MESH_FACES = 2000
"""With a video, the robot meshes are decimated to this many triangles each (frames ~2.5x faster)."""
LOG_LIST_LIMIT = 8
"""Lists longer than this (trajectories) are summarised in the call log."""


def _summary(v: Any) -> Any:
    if isinstance(v, list) and len(v) > LOG_LIST_LIMIT:
        return f"<list of {len(v)}>"
    if isinstance(v, dict) and v.get("kind") == "cell_state":
        return "<cell state>"
    return v


class SimBackend:
    """Abilities on the twin of `ctx.cell` with the parts of `ctx.design`.

    `calls` logs every call (as `vm.backend.CallRecord`, long lists summarised); `services`
    holds the twin (`services.twin`) and the ability handlers; `scene` is the MuJoCo model,
    built on first use (rendering)."""

    def __init__(self, ctx: SimContext, planner: MotionPlanner | None = None, options: SimOptions | None = None,
                 registry: AbilityRegistry = REGISTRY, scene_options: SceneOptions | None = None,
                 render_size: tuple[int, int] = (960, 720), snapshot: str | Path | None = None,
                 output_dir: str | Path | None = None, video: str | Path | None = None) -> None:
        self.ctx = ctx
        self.snapshot = None if snapshot is None else Path(snapshot)
        self.output_dir = None if output_dir is None else Path(output_dir)
        """The folder `sim_render(path)` writes in; names leading out of it are refused."""
        self.registry = registry
        self.planner = planner or MotionPlanner(ctx.cell)
        self.services = SimServices(ctx, self.planner, options, registry)
        self.scene_options = scene_options
        self.render_size = render_size
        self.calls: list[CallRecord] = []
        self._scene: CellScene | None = None
        self._time = SimulatedTime()
        self._records: dict[int, CallRecord] = {}
        self._moving: dict[int, str] = {}  # call id of a running execute_trajectory -> robot
        self.video = None if video is None else Path(video)
        if (self.video is not None) and scene_options is None:  # decimated robot meshes: fast frames
            self.scene_options = SceneOptions(max_mesh_faces=VIDEO_MESH_FACES)
        self._pose_scene: CellScene | None = None
        """The poses-only scene the replay is sampled on while nothing draws (`record_replay`)."""
        self.samplers = Samplers(self._sample_scene, self.sync)
        self._recorder: PoseRecorder | None = None
        self._failure: Failure | None = None
        self._failure_call = 0  # the call whose error `_failure` describes
        self._failure_png: bytes | None = None
        if self.video is not None:
            from abilities.sim.video import VideoRecorder

            self.samplers.add(VideoRecorder(self._raw_scene(), self.video))

    def inputs(self) -> dict[str, str]:
        """The inputs a journal of this run is bound to (`SimContext.digests`)."""
        return self.ctx.digests()

    # -- the backend protocol ------------------------------------------------------------
    def start(self, call: AbilityCall) -> None:
        rec = CallRecord(call.id, call.name, {k: _summary(v) for k, v in call.args.items()}, call.task, call.branch, self._time.now)
        self.calls.append(rec)
        self._records[call.id] = rec
        handler = self.services.handlers.get(call.name)
        if call.name == "sim_render":
            handler = self._render
        elif call.name == "sim_load_cell":
            handler = self._load_cell
        duration = 0.0
        try:
            if handler is None:
                known = ", ".join(sorted([*self.services.handlers, "sim_load_cell", "sim_render"]))
                raise SimError(call.name, f"the sim backend does not implement ability '{call.name}'; it implements: {known}")
            value, duration = handler(call.args, self._time.now)
            completion = Completion(call.id, value)
            if call.name == "execute_trajectory":
                self._moving[call.id] = str(call.args["robot"])
        except Exception as e:  # the ability's failure is the call's error, reported by the VM
            completion = Completion(call.id, None, e)
            duration = e.after if isinstance(e, MotionCollision | PartCollision | ToolCollision) else 0.0
            if isinstance(e, MotionCollision | PartCollision | ToolCollision) and call.name == "execute_trajectory":
                self._moving[call.id] = str(call.args["robot"])  # moves until the collision: a cancel stops it
            if self._failure is None:
                self._failure_call = call.id
                self._record_failure(e, call.name)
        self._time.schedule(completion, duration)

    def wait_next(self) -> Completion:
        completion = self._time.next()
        self.samplers.advance(self._time.now)
        rec = self._records.get(completion.call_id)  # None for a timer
        if rec is not None:
            rec.end = self._time.now
        self._moving.pop(completion.call_id, None)
        return completion

    def cancel(self, call_id: int) -> None:
        self._time.cancel(call_id)
        robot = self._moving.pop(call_id, None)
        if robot is not None:
            self.services.twin.stop(robot, self._time.now)
            if call_id == self._failure_call:  # cut before its collision: that failure did not happen
                self._failure, self._failure_png, self._failure_call = None, None, 0
        rec = self._records.get(call_id)
        if rec is not None:
            rec.cancelled = True
            rec.end = self._time.now

    def now(self) -> float:
        return self._time.now

    def wait_for(self, call: AbilityCall, seconds: float) -> None:
        """A pause of `seconds` [s] of simulated time (a `retry ... backoff`), logged as `call`."""
        rec = CallRecord(call.id, call.name, dict(call.args), call.task, call.branch, self._time.now)
        self.calls.append(rec)
        self._records[call.id] = rec
        self._time.schedule(Completion(call.id, None), seconds)

    def timer(self, call_id: int, seconds: float) -> None:
        """A timer of `seconds` [s] of simulated time (a `timeout` block's, `vm.cancel.Timers`)."""
        self._time.schedule(Completion(call_id, None), seconds)

    def close(self) -> None:
        """End of the run: the samplers' last tick (the video is finished, the viewer closed);
        with `snapshot`, render the twin as the run left it to that PNG."""
        self.samplers.close(self._time.now)
        if self.snapshot is not None:
            from abilities.sim.render import render_png

            render_png(self.scene, str(self.snapshot), *self.render_size)

    def kpis(self) -> dict[str, Any]:
        """Measured in the twin: `cycle_time` (simulated time so far [s]), `moving_time`
        per robot [s], `energy` [J] by the planning estimate's model (UR5e nominal power
        times each robot's moving time, `planning.kpi.UR5E_POWER`), and the BOP's
        `tooling_cost` [EUR] when the backend knows the BOP."""
        from planning.kpi import UR5E_POWER

        moving = dict(self.services.twin.moving_time)
        out: dict[str, Any] = {"cycle_time": self._time.now, "moving_time": moving,
                               "energy": UR5E_POWER * sum(moving.values())}
        if self.ctx.bop is not None and self.ctx.bop.kpis.tooling_cost is not None:
            out["tooling_cost"] = self.ctx.bop.kpis.tooling_cost
        return out

    def estimates(self) -> dict[str, Any]:
        """The planning estimates of the KPIs (the BOP's `kpis`: `cycle_time` [s], `energy` [J],
        `tooling_cost` [EUR]); empty without a BOP."""
        return {} if self.ctx.bop is None else self.ctx.bop.kpis.model_dump(exclude_none=True)

    def part_poses(self) -> dict[str, Pose]:
        """Pose of every part in the cell now [m] (for `plvm --report`)."""
        return self.services.twin.part_poses(self._time.now)

    def save_state(self) -> dict[str, Any]:
        """The twin now (`TwinState.save`: joints, parts, screws, moving times; a running
        motion where the robot is now), the clock `time` [s] and the database, tagged
        `"backend": "sim"` with the cell's and the design's names (`vm.backend.SavesState`)."""
        return {"backend": "sim", "version": SIM_STATE_VERSION, "cell": self.ctx.cell.name,
                "design": self.ctx.design.name, "time": self._time.now, **self.services.twin.save(self._time.now),
                "db": _encode(self.services.db)}

    def restore_state(self, state: dict[str, Any]) -> None:
        """Put the twin, the clock and the database back as `save_state` saved them; call on
        a backend with no call running. Raises `vm.backend.StateMismatch` if the state is
        not a sim state or names robots, parts, tools, jigs or fasteners this cell and
        design do not have (the robot ids must be the same)."""
        if state.get("backend") != "sim" or state.get("version") != SIM_STATE_VERSION:
            raise StateMismatch(f"not a sim backend state (backend {state.get('backend')!r}, "
                                f"version {state.get('version')!r}; expected 'sim', {SIM_STATE_VERSION})")
        where = f"saved on cell '{state.get('cell')}' with design '{state.get('design')}'"
        time = state.get("time")
        if isinstance(time, bool) or not isinstance(time, int | float) or not time >= 0.0:
            raise StateMismatch(f"{where}: 'time' must be a number of seconds >= 0, got {time!r}")
        if len(self._time):
            raise StateMismatch("the backend has calls running")
        d = self.ctx.design
        try:
            db = _decode(state.get("db", {}))
            if not isinstance(db, dict):
                raise StateMismatch(f"'db' must be an object, got {type(db).__name__}")
            self.services.twin.restore(state, {p.id for p in d.parts}, {f.id for f in d.fasteners})
        except (StateMismatch, ValueError) as e:
            raise StateMismatch(f"{where}: {e}") from None
        self.services.db = db
        self._time.now = float(time)
        self.samplers.skip_to(self._time.now)

    # -- what plvm shows of a run (the HTML report, vm.recording) -------------------------
    def record_replay(self, rate: float) -> None:
        """Record the poses of the moving bodies at `rate` [Hz] of simulated time from now on."""
        if self._recorder is None:
            if self._scene is None and cache_folder(LAYOUTS) is not None:
                # nothing drawn yet: sampled on the poses-only scene (~0.1 MB, not ~51), the layout cached
                c = self.ctx
                self._pose_scene = build_scene(c.cell, c.design, options=self.scene_options, poses_only=True)
                layout = replay_layout(self._pose_scene.inputs_key, self._raw_scene, REPLAY_MESH_FACES)
                self._recorder = PoseRecorder(self._pose_scene, rate, layout=layout)
            else:
                self._recorder = PoseRecorder(self._raw_scene(), rate)
            self.samplers.add(self._recorder, self._time.now)

    def replay(self) -> dict[str, Any] | None:
        """The replay recording (`PoseRecorder.replay`), or None if none was asked for."""
        return None if self._recorder is None else self._recorder.replay()

    def open_viewer(self) -> None:
        """Open MuJoCo's passive viewer following the run (needs a display)."""
        from abilities.sim.video import LiveViewer

        self.samplers.add(LiveViewer(self._raw_scene()), self._time.now)

    def failure(self) -> tuple[dict[str, Any], bytes | None] | None:
        """The first failed call (`Failure.to_json`) and its picture (PNG), or None."""
        return None if self._failure is None else (self._failure.to_json(), self._failure_png)

    def _record_failure(self, e: BaseException, ability: str) -> None:
        from abilities.sim.failure import picture
        from abilities.sim.render import RenderError, png_bytes

        t = self._time.now
        twin = self.services.twin
        failure = describe(e, ability, t, self.planner, {r: twin.joints(r, t) for r in twin.rest})
        held = tuple(p for p, inst in twin.parts.items() if failure.robot is not None and inst.robot == failure.robot)
        self._failure = dataclasses.replace(failure, held=held)
        try:
            self._failure_png = png_bytes(picture(self.scene, self._failure, *self.render_size))
        except RenderError:
            self._failure_png = None

    # -- the simulator service -----------------------------------------------------------
    @property
    def scene(self) -> CellScene:
        """The MuJoCo model, synchronised with the twin at `now()`."""
        scene = self._raw_scene()
        self.sync(scene)
        return scene

    def _sample_scene(self) -> CellScene:
        """The scene the samplers see: the full one once built (something draws), else the
        poses-only one (the same bodies, so the same poses)."""
        return self._pose_scene if self._scene is None and self._pose_scene is not None else self._raw_scene()

    def _raw_scene(self) -> CellScene:
        if self._scene is None:
            self._scene = build_scene(self.ctx.cell, self.ctx.design, options=self.scene_options)
        return self._scene

    def sync(self, scene: CellScene, at: float | None = None) -> None:
        """Joints, parts and screws of the twin at `at` [s] (default `now()`) into `scene`, then
        `mj_forward`. Times between `now()` and the next completion are the twin as it moves."""
        twin, t = self.services.twin, self._time.now if at is None else at
        for r in self.ctx.cell.robots:
            scene.set_joints(r.id, twin.joints(r.id, t))
        for p in self.ctx.design.parts:
            scene.set_part(p.id, twin.part_pose(p.id, t) if p.id in twin.parts else None)
        for f in self.ctx.design.fasteners:
            scene.set_screw(f.id, twin.screws.get(f.id))
        for r in self.ctx.cell.robots:
            if r.tool and r.id in scene.finger_bodies:  # closed on the held part, else open
                held = twin.held_by(r.tool)
                scene.set_fingers(r.id, twin.finger_width.get(r.tool, max_opening()) if held else max_opening())
            if r.tool and f"bit/{r.tool}" in scene.mocap:
                scene.set_body(f"bit/{r.tool}", twin.tcp(r.id, t) if r.tool in twin.screw_on_bit else None)
        scene.forward()

    def _load_cell(self, args: Mapping[str, Any], t: float) -> tuple[None, float]:
        _ = self.scene
        return None, 0.0

    def _render(self, args: Mapping[str, Any], t: float) -> tuple[None, float]:
        from abilities.sim.render import render_png

        name = str(args["path"])
        if self.output_dir is None:
            raise SimError("sim_render", f"no output folder for '{name}': give plvm --output-dir DIR")
        try:
            path = confined(name, self.output_dir)
        except OutsideOutputFolder as e:
            raise SimError("sim_render", str(e)) from None
        render_png(self.scene, path, *self.render_size)
        return None, 0.0


def _encode(v: Any) -> Any:
    """A PL value as JSON: poses as `{"$pose": [x, y, z, qw, qx, qy, qz]}`."""
    if isinstance(v, Pose):
        return {"$pose": [*map(float, v.position), *map(float, v.quaternion)]}
    if isinstance(v, list | tuple):
        return [_encode(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _encode(x) for k, x in v.items()}
    if v is None or isinstance(v, bool | int | float | str):
        return v
    return str(v)


def _decode(v: Any) -> Any:
    if isinstance(v, dict):
        if set(v) == {"$pose"} and isinstance(v["$pose"], list) and len(v["$pose"]) == 7:
            return pose_from_list(v["$pose"])
        return {k: _decode(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_decode(x) for x in v]
    return v


def create_backend(options: Mapping[str, str]) -> SimBackend:
    """The factory behind `plvm --backend sim` (see `abilities.sim.context` for the options
    `bop`, `cell`, `design`, `tooling`; `timeout` [s] per planning query; `snapshot=PNG`, a
    picture of the twin as the run left it, written when plvm closes the backend; `video=MP4`,
    the run at 30 fps of simulated time, `abilities.sim.video`; `checks=kinematic`, the twin
    without the held-part, support, grasp-width and insertion checks; `insertion=kinematic`,
    without the insertion physics alone). Bad or missing files raise
    `SimSetupError` (a ValueError: plvm reports it and exits 2)."""
    video = None
    if "video" in options:
        from abilities.sim.video import check_video_path

        video = check_video_path(options["video"])
    try:
        ctx = load_context(options)
    except FCMError as e:
        raise SimSetupError(str(e)) from None
    checks = options.get("checks", "all")
    if checks not in ("all", "kinematic"):
        raise SimSetupError(f"--backend-option checks={checks}: expected 'all' or 'kinematic'")
    insertion = options.get("insertion", "physics")
    if insertion not in ("physics", "kinematic"):
        raise SimSetupError(f"--backend-option insertion={insertion}: expected 'physics' or 'kinematic'")
    sim = SimOptions(check_insertion=insertion == "physics") if checks == "all" else \
        SimOptions(check_parts=False, check_support=False, check_width=False, check_fingers=False, check_tool=False,
                   check_insertion=False)
    return SimBackend(ctx, MotionPlanner(ctx.cell, planner_options(options, ctx)), options=sim,
                      snapshot=options.get("snapshot"), output_dir=options.get("output_dir"), video=video)


def from_files(cell: str | Path, design: str | Path, bop: str | Path | None = None,
               tooling: str | Path | None = None) -> SimBackend:
    """A backend from file paths (for scripts and tests)."""
    opts = {"cell": str(cell), "design": str(design)}
    if bop is not None:
        opts["bop"] = str(bop)
    if tooling is not None:
        opts["tooling"] = str(tooling)
    return create_backend(opts)
