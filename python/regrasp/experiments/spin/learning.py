"""Learning the spin from demonstrations ("Nonprehensile Manipulation for Rapid Object
Spinning via Multisensory Learning from Demonstration", sections 3 and 4.2):

1. every demonstration is resampled onto a uniform grid (``dt``) and aligned in time to
   a reference demonstration by dynamic time warping with the paper's recursion (eq. 8,
   the symmetric1 step pattern; :func:`regrasp._native.dtw_symmetric1`, in Rust), over
   the joint angles and tangential forces scaled to unit spread;
2. a Gaussian mixture with ``K`` components (scikit-learn's ``GaussianMixture``, EM from
   k-means, full covariances) is fitted to the aligned samples ``(t, theta, f)``;
3. Gaussian mixture regression (eqs. 5-7) gives ``theta_d(t)`` and ``F_d(t)``: each
   component conditioned on ``t``, weighted by its responsibility ``h_k(t)``, and the
   mixture collapsed to one Gaussian (mean and the law of total covariance, as gmr's
   ``GMM.condition(...).to_mvn()``; the tests check this code against gmr to 1e-6).

The result, :class:`LearnedProfile`, is saved to the run directory (``profile.npz``)
and handed to the Rust controller as its table (:meth:`LearnedProfile.controller_profile`).
Everything is deterministic for a seed: DTW is exact, the mixture's EM starts from a
k-means seeded by ``seed``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from sklearn.mixture import GaussianMixture

from regrasp import _native
from regrasp.experiments.spin.demonstrations import Demonstration, DemonstrationError

__all__ = [
    "Alignment",
    "GaussianMixtureModel",
    "LearnedProfile",
    "align",
    "clear_of_disk",
    "fit_mixture",
    "gmr",
    "learn",
    "phase_times",
    "resample",
]

Array = npt.NDArray[np.float64]


def resample(demo: Demonstration, dt: float) -> Array:
    """``demo``'s samples (n, 6: theta, f) on the grid ``0, dt, ...`` up to its last time
    (linear interpolation), with the grid's time as column 0: (n, 7)."""
    t = np.arange(0.0, demo.t[-1] + 1e-12, dt)
    cols = [np.interp(t, demo.t, demo.theta[:, j]) for j in range(4)]
    cols += [np.interp(t, demo.t, demo.force[:, j]) for j in range(2)]
    return np.column_stack([t, *cols])


def _straight_path(n: int, m: int) -> npt.NDArray[np.int64]:
    """The warping path of time merely stretched: the steps closest to the straight line
    from (0, 0) to (n - 1, m - 1). A valid symmetric1 path, so its cost bounds DTW's."""
    path = [(0, 0)]
    i, j = 0, 0
    while (i, j) != (n - 1, m - 1):
        # The step whose end lies nearest the line i (m - 1) = j (n - 1).
        steps = [(i + 1, j + 1), (i + 1, j), (i, j + 1)]
        steps = [(a, b) for a, b in steps if a < n and b < m]
        i, j = min(steps, key=lambda s: abs(s[0] * (m - 1) - s[1] * (n - 1)))
        path.append((i, j))
    return np.array(path, dtype=np.int64)


@dataclass(frozen=True)
class Alignment:
    """The demonstrations on the reference's time base: ``aligned`` (M, n_ref, 7) with
    the reference's time in column 0; ``cost_before`` (the symmetric1 cost of the path of
    time merely stretched to the reference's length) and ``cost_after`` (the DTW
    distance, the least cost of any path), in the scaled units, per demonstration."""

    aligned: Array
    resampled: list[Array]
    reference: int
    cost_before: Array
    cost_after: Array
    scale: Array


def align(resampled: Sequence[Array], reference: int | None = None) -> Alignment:
    """DTW of every demonstration (resampled, (n_m, 7)) onto the reference (by default
    the one of median length). Each reference sample takes the mean of the
    demonstration's samples the warping path matches to it."""
    if len(resampled) < 2:
        raise DemonstrationError(f"demonstrations: at least 2 are needed to learn from, got {len(resampled)}")
    widths = {r.shape[1] for r in resampled}
    if len(widths) != 1:
        raise DemonstrationError(f"demonstrations must all have the same width, got widths {sorted(widths)}")
    if reference is None:
        lengths = [len(r) for r in resampled]
        reference = int(np.argsort(lengths, kind="stable")[len(lengths) // 2])
    stacked = np.vstack(resampled)[:, 1:]
    scale = stacked.std(axis=0)
    scale[scale <= 0] = 1.0
    ref = resampled[reference]
    ref_features = ref[:, 1:] / scale
    aligned = np.empty((len(resampled), len(ref), ref.shape[1]))
    before, after = np.empty(len(resampled)), np.empty(len(resampled))
    for m, demo in enumerate(resampled):
        features = demo[:, 1:] / scale
        distance, path = _native.dtw_symmetric1(ref_features, features)
        straight = _straight_path(len(ref), len(demo))
        before[m] = float(np.linalg.norm(ref_features[straight[:, 0]] - features[straight[:, 1]], axis=1).sum())
        after[m] = distance
        sums = np.zeros((len(ref), features.shape[1]))
        counts = np.zeros(len(ref))
        np.add.at(sums, path[:, 0], demo[path[:, 1], 1:])
        np.add.at(counts, path[:, 0], 1.0)
        aligned[m, :, 1:] = sums / counts[:, None]
        aligned[m, :, 0] = ref[:, 0]
    return Alignment(aligned, list(resampled), reference, before, after, scale)


@dataclass(frozen=True)
class GaussianMixtureModel:
    """A fitted mixture in the data's own units: ``priors`` (K,), ``means`` (K, D),
    ``covariances`` (K, D, D); ``log_likelihood`` is the mean log-likelihood per sample
    of the data it was fitted to."""

    priors: Array
    means: Array
    covariances: Array
    log_likelihood: float

    def as_json(self) -> dict[str, Any]:
        return {
            "components": int(len(self.priors)),
            "log_likelihood_per_sample": self.log_likelihood,
            "priors": self.priors.tolist(),
            "means": self.means.tolist(),
        }


def fit_mixture(samples: Array, components: int, seed: int) -> GaussianMixtureModel:
    """EM for a K-component full-covariance mixture of ``samples`` (N, D) (scikit-learn),
    fitted on the samples scaled to unit spread and mapped back exactly."""
    n = samples.shape[0]
    if components < 1 or components > n:
        raise DemonstrationError(f"gmm_components must be in [1, {n}] (the samples learned from), got {components}")
    mean, spread = samples.mean(axis=0), samples.std(axis=0)
    spread[spread <= 0] = 1.0
    z = (samples - mean) / spread
    model = GaussianMixture(
        n_components=components, covariance_type="full", random_state=seed, n_init=1, reg_covar=1e-6, max_iter=500
    )
    model.fit(z)
    d = np.diag(spread)
    means = model.means_ * spread + mean
    covariances = np.array([d @ c @ d for c in model.covariances_])
    # The log-likelihood in the data's units: the scaled one minus log |det D| per sample.
    log_likelihood = float(model.score(z) - np.log(spread).sum())
    return GaussianMixtureModel(model.weights_.copy(), means, covariances, log_likelihood)


def gmr(model: GaussianMixtureModel, t: Array) -> tuple[Array, Array]:
    """Gaussian mixture regression of dimensions 1.. on dimension 0 at the inputs ``t``
    (n,): the conditional means (n, D-1) and covariances (n, D-1, D-1), each mixture
    collapsed to one Gaussian (module docs)."""
    t = np.asarray(t, dtype=float)
    mu_i = model.means[:, 0]
    mu_o = model.means[:, 1:]
    s_ii = model.covariances[:, 0, 0]
    s_oi = model.covariances[:, 1:, 0]
    s_oo = model.covariances[:, 1:, 1:]
    # Responsibilities h_k(t) (eq. 7), in logs for the far tails.
    log_p = -0.5 * ((t[:, None] - mu_i) ** 2 / s_ii + np.log(2 * np.pi * s_ii)) + np.log(model.priors)
    log_p -= log_p.max(axis=1, keepdims=True)
    h = np.exp(log_p)
    h /= h.sum(axis=1, keepdims=True)
    # Each component's conditional mean and covariance (eq. 6).
    means_k = mu_o[None, :, :] + (s_oi / s_ii[:, None])[None, :, :] * (t[:, None] - mu_i)[:, :, None]
    cov_k = s_oo - np.einsum("ki,kj->kij", s_oi, s_oi) / s_ii[:, None, None]
    mean = np.einsum("nk,nki->ni", h, means_k)
    second = np.einsum("nk,kij->nij", h, cov_k) + np.einsum("nk,nki,nkj->nij", h, means_k, means_k)
    cov = second - np.einsum("ni,nj->nij", mean, mean)
    return mean, cov


def phase_times(hand: _native.SpinHand, t: Array, theta: Array, margin: float = 0.001) -> tuple[float, float, float]:
    """Where the learned profile's phases begin: ``t_contact`` when both tips first come
    within ``margin`` of the disk's surface, ``t_spin`` the end of the wind-up (the tips'
    polar angle at its counter-clockwise extreme while in contact), ``t_release`` when the
    tips turn fastest clockwise after that, before either leaves the surface. Found from the profile's positions (forward
    kinematics), so recorded demonstrations need no labels. ``theta`` is the mean of the
    aligned demonstrations' joint angles."""
    centre = np.array([hand.geometry()["disk_x"], 0.0])
    tips = np.array([hand.tip_centers(q) for q in theta])
    radius = np.linalg.norm(tips - centre, axis=2).max(axis=1)
    touching = radius <= hand.contact_radius + margin
    if not touching.any():
        raise DemonstrationError("the learned profile never brings both tips onto the disk")
    first = int(np.argmax(touching))
    beta = np.arctan2(tips[:, 0, 1] - centre[1], tips[:, 0, 0] - centre[0])
    after = np.nonzero(~touching[first:])[0]
    last = first + (int(after[0]) if after.size else len(t) - first) - 1
    spin = first + int(np.argmax(beta[first : last + 1]))
    # The fling lets go where the tips turn fastest clockwise: later, they slow down and
    # would brake the disk they still touch.
    rate = -np.gradient(beta, t)
    release = spin + int(np.argmax(rate[spin : last + 1]))
    return float(t[first]), float(t[spin]), float(t[release])


def clear_of_disk(hand: _native.SpinHand, t: Array, theta: Array, after: float, margin: float = 0.008) -> float:
    """The first time after ``after`` at which both tips are ``margin`` (m) off the disk
    (the profile's last time if never)."""
    centre = np.array([hand.geometry()["disk_x"], 0.0])
    tips = np.array([hand.tip_centers(q) for q in theta])
    gap = np.linalg.norm(tips - centre, axis=2).min(axis=1) - hand.contact_radius
    clear = np.nonzero((t > after) & (gap >= margin))[0]
    return float(t[clear[0]]) if clear.size else float(t[-1])


@dataclass(frozen=True)
class LearnedProfile:
    """The learned spin on a uniform grid: ``t`` (n,), ``theta`` (n, 4) and ``force``
    (n, 2) the GMR means, ``theta_var`` and ``force_var`` their variances, the phase
    times, the alignment and the mixture it came from."""

    t: Array
    theta: Array
    force: Array
    theta_var: Array
    force_var: Array
    t_contact: float
    t_spin: float
    t_release: float
    alignment: Alignment
    mixture: GaussianMixtureModel

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    def controller_profile(self) -> dict[str, Any]:
        """The ``profile`` mapping of the Rust ``SpinConfig``."""
        return {
            "dt": self.dt,
            "theta": self.theta.tolist(),
            "force": self.force.tolist(),
            "t_contact": self.t_contact,
            "t_spin": self.t_spin,
            "t_release": self.t_release,
        }

    def save(self, path: Path) -> None:
        """``profile.npz``: the table, its variances, the phase times and the aligned demonstrations."""
        np.savez(
            path,
            t=self.t,
            theta=self.theta,
            force=self.force,
            theta_var=self.theta_var,
            force_var=self.force_var,
            phase_times=np.array([self.t_contact, self.t_spin, self.t_release]),
            aligned=self.alignment.aligned,
        )

    def summary(self) -> dict[str, Any]:
        """``summary.json``'s ``learning``."""
        return {
            "demonstrations": int(self.alignment.aligned.shape[0]),
            "reference": self.alignment.reference,
            "dtw_cost_before": self.alignment.cost_before.tolist(),
            "dtw_cost_after": self.alignment.cost_after.tolist(),
            "gmm": self.mixture.as_json(),
            "phase_times_s": {"contact": self.t_contact, "spin": self.t_spin, "release": self.t_release},
        }


def learn(
    demos: Sequence[Demonstration], components: int, seed: int, dt: float = 0.005, hand: _native.SpinHand | None = None
) -> LearnedProfile:
    """DTW, GMM and GMR (module docs) of ``demos``."""
    if len(demos) < 2:
        raise DemonstrationError(f"demonstrations: at least 2 are needed to learn from, got {len(demos)}")
    resampled = [resample(d, dt) for d in demos]
    alignment = align(resampled)
    samples = alignment.aligned.reshape(-1, alignment.aligned.shape[2])
    mixture = fit_mixture(samples, components, seed)
    t = alignment.aligned[0, :, 0]
    mean, cov = gmr(mixture, t)
    variances = np.diagonal(cov, axis1=1, axis2=2)
    hand = hand or _native.SpinHand()
    # The phases from the aligned demonstrations' mean positions: the mixture's few
    # components smooth the contact's start and end, the aligned data keep them.
    mean_theta = alignment.aligned[:, :, 1:5].mean(axis=0)
    t_contact, t_spin, t_release = phase_times(hand, t, mean_theta)
    # The table ends once both tips are clear of the disk: the fingers wait there (the
    # rest of the teacher's move only opens them further).
    end = clear_of_disk(hand, t, mean_theta, t_release)
    keep = t <= end + 1e-12
    t, mean, variances = t[keep], mean[keep], variances[keep]
    return LearnedProfile(
        t=t,
        theta=mean[:, :4].copy(),
        force=mean[:, 4:].copy(),
        theta_var=variances[:, :4].copy(),
        force_var=variances[:, 4:].copy(),
        t_contact=t_contact,
        t_spin=t_spin,
        t_release=t_release,
        alignment=alignment,
        mixture=mixture,
    )
