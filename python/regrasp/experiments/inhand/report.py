"""Figures of the in-hand regrasping paper from a run directory: Figs. 6-8 (angle, x and y of the cubes in
E1), Fig. 14 (theta2 of both fingers with the singular value), the camera sweep, and an
optional video of one trial rendered headless."""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.campaign import RunStore
from regrasp.experiments.inhand.config import InHandConfig
from regrasp.plotting import pyplot, save

PHASE_NAMES = ("grasping", "rotating", "releasing", "catching", "holding", "fault")


def _first_repetition(store: RunStore, obj: str, setting: str) -> dict[str, np.ndarray] | None:
    for s in sorted(store.stored().values(), key=lambda s: s.index):
        if s.row["object"] == obj and s.row["setting"] == setting and s.row["repetition"] == 0:
            return store.series(s.index)
    return None


def plot_e1(store: RunStore, experiment: InHandConfig, setting: str = "E1") -> list[Path]:
    """Figs. 6, 7 and 8: angle, x and y of each object against time in one setting."""
    plt = pyplot()
    paths = []
    panels: tuple[tuple[str, str, str, Callable[[dict[str, np.ndarray]], np.ndarray]], ...] = (
        ("fig6_angle", "theta", "angle [deg]", lambda s: np.degrees(s["theta"] - s["theta"][0])),
        ("fig7_x", "x", "x [m]", lambda s: s["x"]),
        ("fig8_y", "y", "y [m]", lambda s: s["y"]),
    )
    for name, _, label, value in panels:
        fig, ax = plt.subplots(figsize=(6.0, 3.6), dpi=120)
        for obj in experiment.objects:
            s = _first_repetition(store, obj.name, setting)
            if s is None:
                continue
            t = s["t"]
            keep = t >= 0
            ax.plot(t[keep], value(s)[keep], label=f"object {obj.name}")
            caught = np.flatnonzero(s["phase"] >= 3)
            if caught.size:
                ax.axvline(t[caught[0]], color=ax.lines[-1].get_color(), ls=":", lw=0.8)
        if name == "fig6_angle":
            ax.axhline(90.0, color="k", lw=0.6, ls="--")
        ax.set_xlabel("time from the start of rotating [s]")
        ax.set_ylabel(label)
        ax.set_title(f"{label.split(' ')[0]} of the objects in {setting} (dotted: catch starts)")
        ax.grid(alpha=0.3)
        ax.legend()
        paths.append(save(fig, store.root / f"{name}.png"))
    return paths


def plot_theta2(store: RunStore, experiment: InHandConfig) -> Path:
    """Fig. 14: theta2 of the left and right fingers in every setting and object."""
    from regrasp.kinematics import PlanarFinger

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.0), dpi=120)
    for obj in experiment.objects:
        for setting in experiment.settings:
            s = _first_repetition(store, obj.name, setting.name)
            if s is None:
                continue
            keep = s["t"] >= 0
            ax.plot(s["t"][keep], np.degrees(s["q_left2"][keep]), color="tab:blue", lw=0.7, alpha=0.7)
            ax.plot(s["t"][keep], np.degrees(s["q_right2"][keep]), color="tab:red", lw=0.7, alpha=0.7)
    singular = math.degrees(PlanarFinger.paper("left").singular_theta2(math.radians(90.0)))
    ax.axhline(singular, color="k", lw=1.0, label=f"singular theta2 at theta_F = 90 deg (eq. 12): {singular:.2f}")
    ax.axhline(7.62, color="k", lw=0.8, ls="--", label="the paper's printed 7.62")
    ax.plot([], [], color="tab:blue", label="left finger theta2")
    ax.plot([], [], color="tab:red", label="right finger theta2")
    ax.set_xlabel("time from the start of rotating [s]")
    ax.set_ylabel("theta2 [deg]")
    ax.set_title("Joint angle theta2 of both fingers, E1-E4 x objects (Fig. 14)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    return save(fig, store.root / "fig14_theta2.png")


def plot_camera_sweep(root: Path, grid: Sequence[dict[str, Any]]) -> Path:
    plt = pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(10.0, 3.8), dpi=120)
    for lat in sorted({g["latency"] for g in grid}):
        rows = sorted((g for g in grid if g["latency"] == lat), key=lambda g: g["fps"])
        fps = [g["fps"] for g in rows]
        a.plot(fps, [100 * g["success_rate"] for g in rows], "o-", label=f"latency {lat * 1e3:g} ms")
        b.plot(
            fps,
            [g["mean_completion_s"] if g["mean_completion_s"] is not None else np.nan for g in rows],
            "o-",
            label=f"latency {lat * 1e3:g} ms",
        )
    for ax in (a, b):
        ax.set_xscale("log")
        ax.set_xlabel("camera rate [fps]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    a.set_ylabel("success rate [%]")
    a.set_ylim(-5, 105)
    b.set_ylabel("mean completion time of successes [s]")
    fig.suptitle("In-hand regrasp against camera rate and latency")
    return save(fig, root / "camera_sweep.png")


def render_video(
    trial: Any, seed: int, path: Path, *, every_ticks: int = 2, fps: int = 30, size: tuple[int, int] = (640, 480)
) -> Path:
    """Renders one trial headless (MUJOCO_GL=egl or osmesa) to MP4: a frame every
    ``every_ticks`` ms of simulated time, played at ``fps`` (slow motion)."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    import imageio.v2 as imageio
    import mujoco

    from regrasp.experiments.inhand.trial import run_trial

    frames: list[Any] = []
    renderer: list[mujoco.Renderer] = []
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = (0.08, 0.0, 0.02)
    cam.distance, cam.elevation, cam.azimuth = 0.32, -60.0, 180.0
    count = [0]

    def grab(plant: Any, _t_ns: int) -> None:
        if not renderer:
            renderer.append(mujoco.Renderer(plant.model, height=size[1], width=size[0]))
        if count[0] % every_ticks == 0:
            renderer[0].update_scene(plant.data, camera=cam)
            frames.append(renderer[0].render().copy())
        count[0] += 1

    run_trial(trial, seed, on_tick=grab)
    if renderer:
        renderer[0].close()
    path.parent.mkdir(parents=True, exist_ok=True)
    imageio.mimwrite(path, frames, fps=fps, codec="libx264", quality=7, macro_block_size=8)
    return path
