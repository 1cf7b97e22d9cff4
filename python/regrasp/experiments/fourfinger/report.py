"""Figures of the four-finger reproduction, analogues of the paper's Figs. 8-15: the lift
(finger 1's joint angles against their reference, each finger's friction angle against
atan(mu)) and the two headline regrasps (the grasping forces of fingers 3 and 4, the
grasping parameters of the final grasp), instantaneous and smooth."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import numpy.typing as npt

from regrasp.experiments.fourfinger import judge
from regrasp.experiments.fourfinger.trial import FourFingerTrial, reference_joints
from regrasp.plotting import pyplot, save

__all__ = ["plot_lift", "plot_regrasp"]

Array = npt.NDArray[np.float64]


def plot_lift(root: Path, series: Mapping[str, Array], params: FourFingerTrial) -> Path:
    """Figs. 8 and 9: finger 1's joints, reference and output; friction angles."""
    plt = pyplot()
    t = series["t"]
    ref = reference_joints(params, series)
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 3.8), dpi=120)
    for j in range(4):
        axes[0].plot(t, np.degrees(series[f"q{j}"]), label=f"joint {j + 1} output")
        axes[0].plot(t, np.degrees(ref[:, j]), "--", color="k", lw=0.8)
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel("finger 1 joint angle [deg] (dashed: reference)")
    axes[0].set_title("Fig. 8 analogue: finger 1 during the 20 mm lift")
    axes[0].legend(fontsize=7)
    angles = judge.friction_angles(series)
    for k in params.initial:
        axes[1].plot(t, angles[:, k], label=f"finger {k + 1}")
    limit = math.atan(params.config.object.friction)
    axes[1].axhline(limit, color="r", ls="--", label=f"atan(mu) = {limit:.3f} rad")
    axes[1].set_xlabel("time [s]")
    axes[1].set_ylabel("friction angle [rad]")
    axes[1].set_title("Fig. 9 analogue: friction angles of the lift")
    axes[1].legend(fontsize=7)
    for ax in axes:
        ax.grid(alpha=0.3)
    return save(fig, root / "fig08_09_lift.png")


def plot_regrasp(root: Path, series: Mapping[str, Array], params: FourFingerTrial) -> Path:
    """Figs. 10-12 (instantaneous) or 13-15 (smooth): |f| of fingers 3 and 4 and the
    final grasp's grasping parameters (ground truth)."""
    plt = pyplot()
    t = series["t"]
    fig, axes = plt.subplots(1, 3, figsize=(14.0, 3.6), dpi=120)
    for ax, k in zip(axes[:2], (2, 3)):
        f = np.linalg.norm(np.stack([series[f"f{k}_{a}"] for a in "xyz"], axis=1), axis=1)
        ax.plot(t, f)
        ax.set_title(f"grasping force of finger {k + 1}")
        ax.set_ylabel("|f| [N]")
    sel = t >= params.config.release_time
    h = judge.grasping_parameters(series, params.final, sel)
    labels = [f"h_{params.final[i] + 1}{params.final[j] + 1}" for i, j in ((0, 1), (0, 2), (1, 2))]
    for p in range(3):
        axes[2].plot(t[sel], h[:, p], label=labels[p])
    axes[2].set_title(f"grasping parameters of fingers {', '.join(str(f + 1) for f in params.final)}")
    axes[2].set_ylabel("h_g [N]")
    axes[2].legend(fontsize=7)
    start = params.transition_start
    for ax in axes:
        ax.axvspan(start, start + params.config.vibration_window, color="k", alpha=0.06)
        ax.axvline(params.switch_end, color="k", ls=":", lw=0.8)
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
    figs = "10-12" if params.mode == "instantaneous" else "13-15"
    fig.suptitle(f"Figs. {figs} analogue: {params.mode} regrasp {{1,2,4}} -> {{1,2,3}}")
    name = "fig10_12_instantaneous.png" if params.mode == "instantaneous" else "fig13_15_smooth.png"
    return save(fig, root / name)
