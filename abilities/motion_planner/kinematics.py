"""UR5e kinematics with pinocchio: the airo-models URDF, UR's published DH parameters, the
robot's base in the cell and its tool's TCP.

Frames. `Robot.base` (fcm.cell) is the pose of UR's controller *Base* frame in the cell; this
is the DH base and the URDF's `base` link. The URDF root `base_link` is REP-103 aligned and
differs from it by a rotation of pi about z (`BASE_LINK_IN_BASE`). The flange frame is UR's
tool flange (DH frame 6, the URDF's `tool0`): +z out of the flange. `Tool.tcp` is given in it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import airo_models
import numpy as np
import pinocchio as pin

from fcm.cell import Cell

if TYPE_CHECKING:
    from abilities.motion_planner.collision import Shape

JOINT_NAMES: tuple[str, ...] = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")


@dataclass(frozen=True)
class DH:
    """Standard Denavit-Hartenberg parameters: d, a [m], alpha [rad]."""

    d: tuple[float, ...]
    a: tuple[float, ...]
    alpha: tuple[float, ...]


UR5E_DH = DH(d=(0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996),
             a=(0.0, -0.425, -0.3922, 0.0, 0.0, 0.0),
             alpha=(math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0))
"""Universal Robots' published UR5e DH parameters (UR support article "DH parameters for
calculations of kinematics and dynamics")."""

BASE_LINK_IN_BASE = np.diag([-1.0, -1.0, 1.0, 1.0])
"""The URDF `base_link` frame in UR's Base frame: a rotation of pi about z."""


def dh_matrix(dh: DH, i: int, theta: float) -> np.ndarray:
    """The 4x4 transform of DH link i at joint angle `theta` [rad]."""
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(dh.alpha[i]), math.sin(dh.alpha[i])
    return np.array([[ct, -st * ca, st * sa, dh.a[i] * ct],
                     [st, ct * ca, -ct * sa, dh.a[i] * st],
                     [0.0, sa, ca, dh.d[i]],
                     [0.0, 0.0, 0.0, 1.0]])


def dh_fk(q: np.ndarray | list[float], dh: DH = UR5E_DH) -> np.ndarray:
    """Flange pose (4x4) in UR's Base frame from DH parameters; `q` [rad]."""
    t = np.eye(4)
    for i in range(6):
        t = t @ dh_matrix(dh, i, float(q[i]))
    return t


@dataclass(frozen=True)
class LinkGeometry:
    """One collision geometry of an arm link: its parent joint index (0 = fixed base), the
    placement in that joint's frame (4x4), and either a mesh file or a sphere radius [m]."""

    link: str
    joint: int
    placement: np.ndarray
    mesh: str | None
    scale: tuple[float, float, float]
    radius: float | None


class ArmModel:
    """The UR5e URDF from airo-models loaded into pinocchio (one shared instance)."""

    def __init__(self, urdf: str) -> None:
        self.urdf = urdf
        self.model = pin.buildModelFromUrdf(urdf)
        self.data = self.model.createData()
        self.tool0 = self.model.getFrameId("tool0")
        geom = pin.buildGeomFromUrdf(self.model, urdf, pin.COLLISION, package_dirs=[str(Path(urdf).parent)])
        links: list[LinkGeometry] = []
        for go in geom.geometryObjects:
            link = self.model.frames[go.parentFrame].name
            radius = float(go.geometry.radius) if type(go.geometry).__name__ == "Sphere" else None
            links.append(LinkGeometry(link=link, joint=int(go.parentJoint), placement=go.placement.homogeneous.copy(),
                                      mesh=None if radius is not None else go.meshPath,
                                      scale=tuple(float(s) for s in go.meshScale), radius=radius))  # type: ignore[arg-type]
        self.links = tuple(links)
        self.urdf_limits = tuple(zip(self.model.lowerPositionLimit.tolist(), self.model.upperPositionLimit.tolist(), strict=True))

    def joint_placements(self, q: np.ndarray) -> list[np.ndarray]:
        """Joint frames 0..6 (0 = base_link) in `base_link` as 4x4 matrices; `q` [rad]."""
        pin.forwardKinematics(self.model, self.data, q)
        return [m.homogeneous for m in self.data.oMi]

    def flange_in_base(self, q: np.ndarray) -> np.ndarray:
        """Flange (tool0) pose in UR's Base frame from the URDF; `q` [rad]."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return BASE_LINK_IN_BASE @ self.data.oMf[self.tool0].homogeneous


@cache
def ur5e_model() -> ArmModel:
    """The shared UR5e model (loaded once per process)."""
    return ArmModel(airo_models.get_urdf_path("ur5e"))


class RobotKinematics:
    """One robot of a cell: its base in the cell, its tool's TCP and its joint limits."""

    def __init__(self, cell: Cell, robot_id: str) -> None:
        robot = cell.robot(robot_id)
        if robot.model.lower().replace("-", "") not in ("ur5e", "ur5"):
            raise ValueError(f"robot '{robot_id}': model '{robot.model}' is not supported; available: ur5e")
        self.id = robot_id
        self.arm = ur5e_model()
        self.base = robot.base.matrix()
        """UR Base frame in the cell (4x4)."""
        self.base_link = self.base @ BASE_LINK_IN_BASE
        """URDF base_link in the cell (4x4)."""
        self.tool = cell.tool(robot.tool) if robot.tool else None
        self.tcp = self.tool.tcp.matrix() if self.tool else np.eye(4)
        """TCP in the flange frame (4x4)."""
        self.tcp_inv = np.linalg.inv(self.tcp)
        self.limits = np.array(robot.joint_limits, dtype=float)
        """Joint limits (6, 2) [rad]."""
        self.home = np.array(robot.home, dtype=float)
        self._cell = cell
        self._tool_shapes: list[Shape] | None = None

    def tool_shapes(self) -> list[Shape]:
        """The tool's collision shapes in the flange frame (`collision.tool_shapes`), built
        once: every collision world shares the same geometry (and its coal twin)."""
        if self._tool_shapes is None:
            from abilities.motion_planner.collision import tool_shapes

            self._tool_shapes = tool_shapes(self._cell, self.tool) if self.tool is not None else []
        return self._tool_shapes

    def flange(self, q: np.ndarray | list[float]) -> np.ndarray:
        """Flange pose in the cell (4x4); `q` [rad]."""
        return self.base @ dh_fk(q)

    def tcp_pose(self, q: np.ndarray | list[float]) -> np.ndarray:
        """TCP pose in the cell (4x4); `q` [rad]."""
        return self.base @ dh_fk(q) @ self.tcp

    def flange_target(self, tcp_target: np.ndarray) -> np.ndarray:
        """The flange pose in UR's Base frame that puts the TCP at `tcp_target` (cell, 4x4)."""
        return np.linalg.inv(self.base) @ tcp_target @ self.tcp_inv

    def within_limits(self, q: np.ndarray) -> bool:
        return bool(np.all(q >= self.limits[:, 0] - 1e-9) and np.all(q <= self.limits[:, 1] + 1e-9))
