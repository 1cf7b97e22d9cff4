"""Test session setup: headless rendering, chosen before anything imports MuJoCo (which
reads MUJOCO_GL once, at import)."""

import os

if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"
