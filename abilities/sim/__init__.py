"""The MuJoCo digital twin of a cell and the `sim` backend of the VM (see docs/sim.md).

Importing this package sets `MUJOCO_GL=egl` (headless rendering) unless it is already set:
MuJoCo reads it once, when `mujoco` is first imported.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
