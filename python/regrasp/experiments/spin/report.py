"""The spin campaign's figures, after the paper's: the demonstrations before and after
DTW (Figs. 3-4), the learned profiles with their variance bands beside the aligned
demonstrations and the signals one trial executed (Figs. 9-10), and the joint angles
and torques of one trial (Fig. 12)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from regrasp import plotting
from regrasp.campaign import RunStore
from regrasp.experiments.protocol import stored_trials
from regrasp.experiments.spin.config import SpinConfig
from regrasp.experiments.spin.demonstrations import COLUMNS, load_demonstration

__all__ = ["figures"]

LABELS = ("theta_l1 (rad)", "theta_l2 (rad)", "theta_r1 (rad)", "theta_r2 (rad)", "F_t left (N)", "F_t right (N)")


def _example(store: RunStore, method: str) -> tuple[float, dict[str, np.ndarray]] | None:
    """The recorded trial of ``method`` at its largest target."""
    recorded = [t for t in stored_trials(store) if t.row["method"] == method and int(t.row["trial"]) == 0]
    if not recorded:
        return None
    best = max(recorded, key=lambda t: float(t.row["target_deg"]))
    series = store.series(best.index)
    return (float(best.row["target_deg"]), series) if series else None


def figures(store: RunStore, config: SpinConfig) -> list[Path]:
    plt = plotting.pyplot()
    root = store.root
    out: list[Path] = []
    demo_files = sorted((root / "demonstrations").glob("demo_*.csv"))
    if not (root / "profile.npz").exists() or not demo_files:
        return out
    demos = [load_demonstration(p) for p in demo_files]
    with np.load(root / "profile.npz") as z:
        t, theta, force = z["t"], z["theta"], z["force"]
        theta_var, force_var, aligned = z["theta_var"], z["force_var"], z["aligned"]
    learned = np.column_stack([theta, force])
    spread = np.sqrt(np.column_stack([theta_var, force_var]))
    # Figs. 3-4: raw and aligned.
    fig, axes = plt.subplots(6, 2, figsize=(10, 13), sharex=True)
    for j in range(6):
        for d in demos:
            axes[j, 0].plot(d.t, d.samples[:, 1 + j], lw=0.8)
        for m in range(aligned.shape[0]):
            axes[j, 1].plot(aligned[m, :, 0], aligned[m, :, 1 + j], lw=0.8)
        axes[j, 0].set_ylabel(LABELS[j])
    axes[0, 0].set_title("demonstrations (raw)")
    axes[0, 1].set_title("after DTW onto the reference")
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    out.append(plotting.save(fig, root / "fig_demonstrations_dtw.png"))
    # Figs. 9-10: learned profiles, variance band, demonstrations, executed signals.
    example = _example(store, "spin")
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    for j, ax in enumerate(axes.T.reshape(-1)):
        for m in range(aligned.shape[0]):
            ax.plot(aligned[m, :, 0], aligned[m, :, 1 + j], ":", lw=0.8, color="0.4")
        ax.fill_between(t, learned[:, j] - 2 * spread[:, j], learned[:, j] + 2 * spread[:, j], color="0.85")
        ax.plot(t, learned[:, j], "-.", lw=2, color="k", label="GMR (2 sigma band)")
        if example is not None:
            s = example[1]
            column = f"q{j}" if j < 4 else ("f_left" if j == 4 else "f_right")
            keep = s["t"] <= t[-1]
            ax.plot(s["t"][keep], s[column][keep], lw=1.5, color="C3", label="executed")
        ax.set_ylabel(LABELS[j])
    axes[0, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    out.append(plotting.save(fig, root / "fig_learned_profiles.png"))
    # Fig. 12: one trial's joint angles and torques.
    if example is not None:
        target, s = example
        fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
        for i in range(4):
            axes[0].plot(s["t"], s[f"q{i}"], label=COLUMNS[1 + i])
            axes[1].plot(s["t"], s[f"tau{i}"], label=COLUMNS[1 + i])
        axes[2].plot(s["t"], s["disk_deg"], color="k")
        axes[2].axhline(target, ls="--", color="C3")
        axes[0].set_ylabel("joint angle (rad)")
        axes[1].set_ylabel("torque (N m)")
        axes[2].set_ylabel("disk rotation (deg)")
        axes[2].set_xlabel("t (s)")
        axes[0].legend(fontsize=8)
        axes[0].set_title(f"learned spin to {target:.0f} deg")
        out.append(plotting.save(fig, root / "fig_trial_joints_torques.png"))
    return out
