"""Figures of the throw-and-catch campaign from a run directory: planned against actual object
trajectory, joint tracking error and torques on the throw, and the refinement's errors
per iteration."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.campaign import RunStore
from regrasp.experiments.throwcatch.config import ThrowCatchConfig
from regrasp.plants import vx300s
from regrasp.plotting import pyplot, save


def _find(
    store: RunStore, obj: str, stage: str, iteration: int | None = None, model: str | None = None
) -> tuple[dict[str, Any], dict[str, np.ndarray]] | None:
    for s in sorted(store.stored().values(), key=lambda s: s.index):
        r = s.row
        if (
            r["object"] == obj
            and r["stage"] == stage
            and (iteration is None or int(r["iteration"]) == iteration)
            and (model is None or r["model"] == model)
        ):
            return r, store.series(s.index)
    return None


def _markers(ax: Any, row: dict[str, Any]) -> None:
    for key, style in (("release_s", ":"), ("apex_s", "--")):
        value = float(row[key]) if row.get(key, "") != "" else np.nan
        if np.isfinite(value):
            ax.axvline(value, color="0.4", lw=0.8, ls=style)


def plot_trajectories(store: RunStore, experiment: ThrowCatchConfig) -> list[Path]:
    """Per object: the planned (desired and commanded) object trajectory against the actual
    one on the first and the last refinement throw, x and z against time."""
    plt = pyplot()
    paths = []
    last = experiment.refinement.iterations - 1
    for obj in experiment.objects:
        runs = [(k, r) for k in sorted({0, last}) if (r := _find(store, obj.name, "refine", k)) is not None]
        if not runs:
            continue
        fig, axes = plt.subplots(2, 1, figsize=(7.5, 6.0), dpi=120, sharex=True)
        for k, (row, s) in runs:
            t0 = s["plan_t"][0] if "plan_t" in s else 0.0
            for ax, axis in zip(axes, "zx"):
                actual = ax.plot(
                    s["t"] - t0,
                    s[f"object_{axis}"],
                    lw=1.4,
                    label=f"actual, iteration {k + 1} ({'caught' if str(row['success']) == 'True' else row['failure']})",
                )
                color = actual[0].get_color()
                if "plan_t" in s:
                    ax.plot(
                        s["plan_t"] - t0,
                        s[f"plan_commanded_{axis}"],
                        color=color,
                        lw=0.8,
                        ls="--",
                        label=f"commanded (residual), iteration {k + 1}",
                    )
                if "frame_t" in s:
                    ax.plot(
                        s["frame_t"] - t0,
                        s[f"frame_{axis}"],
                        "o",
                        color=color,
                        ms=3,
                        label=f"camera estimates, iteration {k + 1}",
                    )
        row0, s0 = runs[0][1]
        if "plan_t" in s0:
            t0 = s0["plan_t"][0]
            for ax, axis in zip(axes, "zx"):
                ax.plot(s0["plan_t"] - t0, s0[f"plan_object_{axis}"], color="k", lw=1.0, label="desired (Algorithm 1)")
        for ax, axis in zip(axes, "zx"):
            ax.set_ylabel(f"object {axis} [m]")
            ax.grid(alpha=0.3)
            ax.set_xlim(-0.35, None)
            _markers(
                ax,
                {
                    "release_s": float(row0["release_s"]) - (s0["plan_t"][0] if "plan_t" in s0 else 0.0),
                    "apex_s": float(row0["apex_s"]) - (s0["plan_t"][0] if "plan_t" in s0 else 0.0),
                },
            )
        axes[0].legend(fontsize=6.5, loc="upper left")
        axes[1].set_xlabel("time from the start of the throw [s] (dotted: release, dashed: apex)")
        axes[0].set_title(f"{obj.name}: planned against actual object trajectory")
        paths.append(save(fig, store.root / f"trajectory_{obj.name}.png"))
    return paths


def plot_tracking(store: RunStore, experiment: ThrowCatchConfig) -> list[Path]:
    """Per object: joint tracking error (true joints minus reference) on the same throw
    with the identified and with the true model, and the identified run's torques."""
    plt = pyplot()
    paths = []
    for obj in experiment.objects:
        runs = [
            (m, r)
            for m in ("identified", "true", "true_discrete")
            if (r := _find(store, obj.name, "tracking", 0, m)) is not None
        ]
        if not runs:
            continue
        fig, axes = plt.subplots(len(runs) + 1, 1, figsize=(7.5, 2.6 * (len(runs) + 1)), dpi=120, sharex=True)
        t0 = None
        for ax, (m, (row, s)) in zip(axes, runs):
            t0 = s["plan_t"][0] if "plan_t" in s else 0.0
            for j in vx300s.ARM_JOINTS:
                ax.plot(s["t"] - t0, s[f"q_{j}"] - s[f"q_ref_{j}"], lw=0.9, label=j)
            ax.set_ylabel("q - q_d [rad]")
            ax.set_title(f"{obj.name}, {m} model: max |q - q_d| = {float(row['max_joint_error']):.4f} rad", fontsize=9)
            ax.grid(alpha=0.3)
            _markers(ax, {"release_s": float(row["release_s"]) - t0, "apex_s": float(row["apex_s"]) - t0})
        axes[0].legend(fontsize=7, ncol=3)
        row, s = runs[0][1]
        t0 = s["plan_t"][0] if "plan_t" in s else 0.0
        ax = axes[-1]
        for j, limit in zip(vx300s.ARM_JOINTS, vx300s.TORQUE_LIMITS):
            line = ax.plot(s["t"] - t0, s[f"torque_{j}"], lw=0.9, label=j)
            if j in ("shoulder", "elbow"):
                ax.axhline(limit, color=line[0].get_color(), lw=0.6, ls=":")
                ax.axhline(-limit, color=line[0].get_color(), lw=0.6, ls=":")
        ax.set_ylabel("torque [N m]")
        ax.set_title(f"{obj.name}, {runs[0][0]} model: motor torques (dotted: shoulder and elbow limits)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.set_xlim(-0.35, None)
        _markers(ax, {"release_s": float(row["release_s"]) - t0, "apex_s": float(row["apex_s"]) - t0})
        ax.set_xlabel("time from the start of the throw [s] (dotted: release, dashed: apex)")
        paths.append(save(fig, store.root / f"tracking_{obj.name}.png"))
    return paths


def plot_refinement(store: RunStore, experiment: ThrowCatchConfig, summary: Mapping[str, Any]) -> Path:
    """Flight errors (ground truth) per refinement iteration, with the judge's tolerances."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(11.0, 3.4), dpi=120)
    tol_p, tol_a = experiment.judge.position_tolerance * 1e3, experiment.judge.angle_tolerance_deg
    for obj in experiment.objects:
        o = summary["objects"][obj.name]
        errors = np.asarray(o["flight_error_per_iteration"], dtype=float).reshape(-1, 3)
        it = np.arange(1, len(errors) + 1)
        ok = np.asarray(o["success_per_iteration"], dtype=bool)
        for ax, values in zip(axes, (errors[:, 0] * 1e3, errors[:, 1] * 1e3, errors[:, 2])):
            line = ax.plot(it, values, "-", lw=1.0, label=obj.name)
            ax.plot(it[ok], values[ok], "o", color=line[0].get_color(), ms=5)
            ax.plot(it[~ok], values[~ok], "x", color=line[0].get_color(), ms=7)
    for ax, name, tol in zip(axes, ("drift x [mm]", "height z [mm]", "rotation about y [deg]"), (tol_p, tol_p, tol_a)):
        ax.axhspan(-tol, tol, color="0.9")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel("iteration")
        ax.set_title(f"flight error: {name}", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Refinement from the camera: o caught with the desired grasp, x failed (grey: tolerance)", fontsize=9)
    return save(fig, store.root / "refinement.png")
