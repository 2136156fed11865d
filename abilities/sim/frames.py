"""The jig controller, assembly service, transform service and database abilities of the
twin (a mixin of `SimServices`): where parts, holes and frames are, and a key-value store."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from abilities.registry import did_you_mean
from abilities.sim.context import SimContext, UnknownName
from abilities.sim.errors import SimError
from abilities.sim.scene import screw_size
from abilities.sim.twin import PartInstance, TwinState
from fcm.pose import Pose

Result = tuple[Any, float]


class FrameServices:
    """Handlers `do_<ability>(args, t) -> (value, duration)` over `ctx` and `twin`."""

    ctx: SimContext
    twin: TwinState
    db: dict[str, Any]

    def _nominal(self, name: str) -> float:
        """The registry's nominal duration of ability `name` [s]; `SimServices` provides it."""
        raise NotImplementedError

    def named_poses(self, t: float) -> dict[str, Pose]:
        """Every named frame at `t` (see `get_transform`)."""
        c = self.ctx.cell
        out: dict[str, Pose] = {"world": Pose(), "cell": Pose(), "table": c.table.pose}
        for r in c.robots:
            out[r.id] = out[f"{r.id}/base"] = r.base
            out[f"{r.id}/flange"] = self.twin.flange(r.id, t)
            out[f"{r.id}/tcp"] = self.twin.tcp(r.id, t)
            if r.tool:
                out[r.tool] = out[f"{r.id}/tcp"]
        out |= {j.id: j.pose for j in c.jigs} | {f.id: f.pose for f in c.screw_feeders}
        out |= {f.id: self.ctx.fastener_pose(f.id) for f in self.ctx.design.fasteners}
        out |= self.twin.part_poses(t)
        return out

    # -- jig controller, assembly service, transform service -----------------------------
    def do_spawn_part(self, a: Mapping[str, Any], t: float) -> Result:
        part, jig = self.ctx.part(a["part"]), a["jig"]
        if part in self.twin.parts:
            raise SimError("spawn_part", f"part '{part}' is already in the cell")
        self.twin.parts[part] = PartInstance(part, self.ctx.jig_part_pose(jig, part), jig=jig)
        return None, self._nominal("spawn_part")

    def do_jig_part_pose(self, a: Mapping[str, Any], t: float) -> Result:
        return self.ctx.jig_part_pose(a["jig"], a["part"]), 0.0

    def do_part_assembly_pose(self, a: Mapping[str, Any], t: float) -> Result:
        return self.ctx.part_assembly_pose(a["part"]), 0.0

    def do_fastener_pose(self, a: Mapping[str, Any], t: float) -> Result:
        return self.ctx.fastener_pose(a["fastener"]), 0.0

    def do_fastener_info(self, a: Mapping[str, Any], t: float) -> Result:
        f = self.ctx.design.fasteners[self.ctx.fastener(a["fastener"])]
        return {"id": f.id, "joint": f.joint, "screw": f.model, "torque": f.torque, "length": screw_size(f.model)[1]}, 0.0

    def do_get_transform(self, a: Mapping[str, Any], t: float) -> Result:
        named = self.named_poses(t)
        for key in ("frame", "relative_to"):
            if a[key] not in named:
                raise UnknownName(f"frame '{a[key]}' does not exist{did_you_mean(a[key], named)}; available: {', '.join(named)}")
        return named[a["relative_to"]].inverse() * named[a["frame"]], 0.0

    # -- database ------------------------------------------------------------------------
    def do_db_publish(self, a: Mapping[str, Any], t: float) -> Result:
        self.db[str(a["topic"])] = copy.deepcopy(a["value"])
        return None, 0.0

    def do_db_get(self, a: Mapping[str, Any], t: float) -> Result:
        return copy.deepcopy(self.db.get(str(a["topic"]))), 0.0
