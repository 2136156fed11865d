"""The RTDE wire format (Universal Robots, "Real-Time Data Exchange (RTDE) Guide", protocol
version 2), as far as the loopback controller emulator speaks it.

Every packet is `uint16 size` (header included) + `uint8 type` + payload, big-endian. Types:
`V` request protocol version, `v` controller version, `O` setup outputs (v2: `double
frequency [Hz]` + comma-separated names), `I` setup inputs (names), `S` start, `P` pause,
`U` data package (`uint8 recipe id` + values), `M` text message. A setup answer is the recipe
id and the comma-separated types, `NOT_FOUND` for a name the controller does not know.
"""

from __future__ import annotations

import re
import socket
import struct
from collections.abc import Sequence
from typing import Any

REQUEST_PROTOCOL_VERSION = ord("V")
GET_URCONTROL_VERSION = ord("v")
TEXT_MESSAGE = ord("M")
DATA_PACKAGE = ord("U")
SETUP_OUTPUTS = ord("O")
SETUP_INPUTS = ord("I")
START = ord("S")
PAUSE = ord("P")

HEADER = struct.Struct(">HB")

FORMATS: dict[str, str] = {
    "VECTOR6D": "6d", "VECTOR3D": "3d", "VECTOR6INT32": "6i", "VECTOR6UINT32": "6I", "DOUBLE": "d",
    "UINT64": "Q", "UINT32": "I", "INT32": "i", "BOOL": "?", "UINT8": "B",
}
"""RTDE type name -> struct format of its value."""

_V6 = "VECTOR6D"
OUTPUT_TYPES: dict[str, str] = {
    "timestamp": "DOUBLE", "target_q": _V6, "target_qd": _V6, "target_qdd": _V6, "target_current": _V6,
    "target_moment": _V6, "actual_q": _V6, "actual_qd": _V6, "actual_current": _V6,
    "joint_control_output": _V6, "actual_TCP_pose": _V6, "actual_TCP_speed": _V6, "actual_TCP_force": _V6,
    "target_TCP_pose": _V6, "target_TCP_speed": _V6, "actual_digital_input_bits": "UINT64",
    "joint_temperatures": _V6, "actual_execution_time": "DOUBLE", "robot_mode": "INT32",
    "joint_mode": "VECTOR6INT32", "safety_mode": "INT32", "safety_status": "INT32",
    "actual_tool_accelerometer": "VECTOR3D", "speed_scaling": "DOUBLE", "target_speed_fraction": "DOUBLE",
    "actual_momentum": "DOUBLE", "actual_main_voltage": "DOUBLE", "actual_robot_voltage": "DOUBLE",
    "actual_robot_current": "DOUBLE", "actual_joint_voltage": _V6, "actual_digital_output_bits": "UINT64",
    "runtime_state": "UINT32", "elbow_position": "VECTOR3D", "elbow_velocity": "VECTOR3D",
    "robot_status_bits": "UINT32", "safety_status_bits": "UINT32", "analog_io_types": "UINT32",
    "standard_analog_input0": "DOUBLE", "standard_analog_input1": "DOUBLE",
    "standard_analog_output0": "DOUBLE", "standard_analog_output1": "DOUBLE", "io_current": "DOUBLE",
    "tool_mode": "UINT32", "tool_analog_input_types": "UINT32", "tool_analog_input0": "DOUBLE",
    "tool_analog_input1": "DOUBLE", "tool_output_voltage": "INT32", "tool_output_current": "DOUBLE",
    "tool_temperature": "DOUBLE", "tcp_force_scalar": "DOUBLE", "output_bit_registers0_to_31": "UINT32",
    "output_bit_registers32_to_63": "UINT32", "input_bit_registers0_to_31": "UINT32",
    "input_bit_registers32_to_63": "UINT32", "payload": "DOUBLE", "payload_cog": "VECTOR3D", "payload_inertia": _V6,
    "actual_current_window": _V6, "tool_output_mode": "UINT8", "tool_digital_output0_mode": "UINT8",
    "tool_digital_output1_mode": "UINT8", "euromap67_input_bits": "UINT32", "euromap67_output_bits": "UINT32",
    "script_control_line": "UINT32", "ft_raw_wrench": _V6, "joint_position_deviation_ratio": "DOUBLE",
    "collision_detection_ratio": "DOUBLE", "actual_current_as_torque": _V6,
}
"""The output variables of the RTDE guide that the emulator serves (plus registers below)."""

INPUT_TYPES: dict[str, str] = {
    "speed_slider_mask": "UINT32", "speed_slider_fraction": "DOUBLE",
    "standard_digital_output_mask": "UINT8", "standard_digital_output": "UINT8",
    "configurable_digital_output_mask": "UINT8", "configurable_digital_output": "UINT8",
    "tool_digital_output_mask": "UINT8", "tool_digital_output": "UINT8",
    "standard_analog_output_mask": "UINT8", "standard_analog_output_type": "UINT8",
    "standard_analog_output_0": "DOUBLE", "standard_analog_output_1": "DOUBLE",
    "input_bit_registers0_to_31": "UINT32", "input_bit_registers32_to_63": "UINT32",
    "external_force_torque": _V6,
}
"""The input variables the emulator accepts (plus registers below)."""

_REGISTER = re.compile(r"^(input|output)_(bit|int|double)_register_(\d+)$")
_REGISTER_TYPES = {"bit": "BOOL", "int": "INT32", "double": "DOUBLE"}


def register_type(name: str) -> str | None:
    """The type of a general purpose register variable (`output_int_register_20` -> INT32:
    int and double registers 0..47, bit registers 64..127), or None."""
    m = _REGISTER.match(name)
    if m is None:
        return None
    n = int(m.group(3))
    ok = 64 <= n <= 127 if m.group(2) == "bit" else 0 <= n <= 47
    return _REGISTER_TYPES[m.group(2)] if ok else None


def output_type(name: str) -> str:
    """The RTDE type of output variable `name`, or "NOT_FOUND"."""
    return OUTPUT_TYPES.get(name) or register_type(name) or "NOT_FOUND"


def input_type(name: str) -> str:
    """The RTDE type of input variable `name`, or "NOT_FOUND"."""
    return INPUT_TYPES.get(name) or register_type(name) or "NOT_FOUND"


class ProtocolError(ConnectionError):
    """The peer sent something that is not RTDE, or closed the connection."""


def packet(kind: int, payload: bytes = b"") -> bytes:
    """One packet of type `kind` carrying `payload`."""
    return HEADER.pack(HEADER.size + len(payload), kind) + payload


def _recv_exact(sock: socket.socket, n: int) -> bytes:
    buf = bytearray()
    while len(buf) < n:
        chunk = sock.recv(n - len(buf))
        if not chunk:
            raise ProtocolError("connection closed")
        buf += chunk
    return bytes(buf)


def read_packet(sock: socket.socket) -> tuple[int, bytes]:
    """The next `(type, payload)` from `sock`; raises `ProtocolError` when it closes."""
    size, kind = HEADER.unpack(_recv_exact(sock, HEADER.size))
    if size < HEADER.size:
        raise ProtocolError(f"bad RTDE packet size {size}")
    return kind, _recv_exact(sock, size - HEADER.size)


def pack_values(types: Sequence[str], values: Sequence[Any]) -> bytes:
    """Values in the order of `types` (RTDE type names), big-endian."""
    out = bytearray()
    for t, v in zip(types, values, strict=True):
        fmt = FORMATS[t]
        out += struct.pack(">" + fmt, *(v if len(fmt) > 1 else (v,)))
    return bytes(out)


def unpack_values(types: Sequence[str], data: bytes) -> list[Any]:
    """The values of a data package's payload (after the recipe id)."""
    out: list[Any] = []
    offset = 0
    for t in types:
        s = struct.Struct(">" + FORMATS[t])
        vals = s.unpack_from(data, offset)
        offset += s.size
        out.append(list(vals) if len(vals) > 1 else vals[0])
    return out


def text_message(message: str, source: str = "emulator", level: int = 1) -> bytes:
    """A v2 text message packet (`level` 0 exception, 1 error, 2 warning, 3 info)."""
    m, s = message.encode()[:255], source.encode()[:255]
    return packet(TEXT_MESSAGE, bytes([len(m)]) + m + bytes([len(s)]) + s + bytes([level]))
