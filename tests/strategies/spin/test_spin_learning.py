"""Learning the disk spin from demonstrations: DTW against dtw-python (the test-only GPL
oracle), GMR against the gmr package, determinism, the demonstration files and the
inputs that are refused before anything runs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from dtw import dtw as dtw_oracle
from gmr import GMM

from regrasp import _native
from regrasp.core.config_errors import ConfigError
from regrasp.experiments.registry import get
from regrasp.experiments.spin.demonstrations import (
    Demonstration,
    DemonstrationError,
    load_demonstration,
    load_demonstrations,
    save_demonstration,
)
from regrasp.experiments.spin.learning import GaussianMixtureModel, fit_mixture, gmr, learn


@pytest.mark.parametrize("width", [1, 2, 6])
def test_dtw_matches_dtw_python_symmetric1_distance_and_path(width: int) -> None:
    rng = np.random.default_rng(width)
    for _ in range(25):
        n, m = (int(v) for v in rng.integers(1, 60, size=2))
        a, b = rng.normal(size=(n, width)), rng.normal(size=(m, width))
        distance, path = _native.dtw_symmetric1(a, b)
        oracle = dtw_oracle(a, b, step_pattern="symmetric1", dist_method="euclidean")
        assert distance == pytest.approx(oracle.distance, rel=1e-12, abs=1e-12)
        np.testing.assert_array_equal(path[:, 0], oracle.index1)
        np.testing.assert_array_equal(path[:, 1], oracle.index2)


def test_dtw_of_one_dimensional_series_and_bad_inputs() -> None:
    distance, path = _native.dtw_symmetric1([0.0, 1.0, 2.0], [0.0, 2.0])
    # Closed form: (0,0) 0, (1,0) or (1,1) 1, (2,1) 0 -> 1.
    assert distance == 1.0 and path[0].tolist() == [0, 0] and path[-1].tolist() == [2, 1]
    with pytest.raises(ValueError, match="a and b must have the same width"):
        _native.dtw_symmetric1(np.zeros((3, 2)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"b\[1\] must be finite"):
        _native.dtw_symmetric1([0.0, 1.0], [0.0, math.nan])
    with pytest.raises(ValueError, match="a must hold at least one sample"):
        _native.dtw_symmetric1(np.zeros(0), [1.0])


def _mixture_data(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, 2, 600)
    y = np.column_stack([np.sin(3 * t), t**2, np.cos(t) * 2]) + 0.05 * rng.normal(size=(600, 3))
    return np.column_stack([t, y])


def test_gmr_matches_the_gmr_package_to_1e_6() -> None:
    model = fit_mixture(_mixture_data(0), 5, seed=0)
    oracle = GMM(n_components=5, priors=model.priors, means=model.means, covariances=model.covariances)
    t = np.linspace(-0.2, 2.2, 41)
    mean, cov = gmr(model, t)
    np.testing.assert_allclose(mean, oracle.predict(np.array([0]), t[:, None]), atol=1e-6, rtol=0)
    for i in (0, 7, 20, 33, 40):
        collapsed = oracle.condition(np.array([0]), np.array([t[i]])).to_mvn()
        np.testing.assert_allclose(mean[i], collapsed.mean, atol=1e-6, rtol=0)
        np.testing.assert_allclose(cov[i], collapsed.covariance, atol=1e-6, rtol=0)


def test_gmr_of_one_gaussian_is_the_linear_regression() -> None:
    # Closed form: one component, E[y | t] = mu_y + S_yt / S_tt (t - mu_t).
    cov = np.array([[2.0, 0.6], [0.6, 1.0]])
    model = GaussianMixtureModel(np.array([1.0]), np.array([[1.0, -1.0]]), cov[None], 0.0)
    mean, var = gmr(model, np.array([0.0, 3.0]))
    np.testing.assert_allclose(mean[:, 0], [-1.0 - 0.3, -1.0 + 0.6], atol=1e-12)
    np.testing.assert_allclose(var[:, 0, 0], [1.0 - 0.18, 1.0 - 0.18], atol=1e-12)


def _synthetic(seed: int, stretch: float, warp: float = 1.0) -> Demonstration:
    """A demonstration whose phase runs as (t / stretch)^warp: unevenly warped in time."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 1.0 * stretch, 0.002)
    u = (t / stretch) ** warp
    theta = np.column_stack([np.sin(2 * np.pi * u + k) for k in range(4)]) + 0.01 * rng.normal(size=(len(t), 4))
    force = np.column_stack([np.exp(-(((u - 0.6) / 0.05) ** 2))] * 2) * 3.0
    return Demonstration(t, theta, force)


def test_alignment_lowers_the_cost_and_learning_is_deterministic() -> None:
    demos = [_synthetic(0, 1.0), _synthetic(1, 1.15, 0.7), _synthetic(2, 0.9, 1.4)]
    hand = _native.SpinHand()
    # Phase times need tips on the disk: this only checks the statistics, so skip them.
    from regrasp.experiments.spin import learning

    resampled = [learning.resample(d, 0.005) for d in demos]
    alignment = learning.align(resampled)
    others = [m for m in range(3) if m != alignment.reference]
    assert all(alignment.cost_after[m] < 0.8 * alignment.cost_before[m] for m in others)
    assert alignment.cost_after[alignment.reference] == alignment.cost_before[alignment.reference] == 0.0
    samples = alignment.aligned.reshape(-1, 7)
    a, b = fit_mixture(samples, 5, seed=3), fit_mixture(samples, 5, seed=3)
    np.testing.assert_array_equal(a.means, b.means)
    np.testing.assert_array_equal(a.covariances, b.covariances)
    assert hand.contact_radius > 0


def test_demonstration_files_round_trip_and_bad_files_are_refused(tmp_path: Path) -> None:
    demo = _synthetic(0, 1.0)
    save_demonstration(demo, tmp_path / "d.csv")
    back = load_demonstration(tmp_path / "d.csv")
    np.testing.assert_array_equal(back.samples, demo.samples)
    np.savez(tmp_path / "d.npz", t=demo.t, theta=demo.theta, force=demo.force)
    np.testing.assert_array_equal(load_demonstration(tmp_path / "d.npz").samples, demo.samples)
    # NaN in a file: the column and the row.
    lines = (tmp_path / "d.csv").read_text().splitlines()
    cells = lines[5].split(",")
    cells[2] = "nan"
    lines[5] = ",".join(cells)
    (tmp_path / "nan.csv").write_text("\n".join(lines))
    with pytest.raises(DemonstrationError, match=r"nan.csv: theta_l2 at row 4 must be finite"):
        load_demonstration(tmp_path / "nan.csv")
    # Another width: a column missing, or arrays of another shape.
    (tmp_path / "narrow.csv").write_text("\n".join(",".join(line.split(",")[:6]) for line in lines))
    with pytest.raises(DemonstrationError, match=r"missing column\(s\) \['f_right'\]"):
        load_demonstration(tmp_path / "narrow.csv")
    np.savez(tmp_path / "wide.npz", t=demo.t, theta=np.zeros((len(demo.t), 5)), force=demo.force)
    with pytest.raises(DemonstrationError, match=r"theta must have shape \(\d+, 4\), got \(\d+, 5\)"):
        load_demonstration(tmp_path / "wide.npz")
    with pytest.raises(DemonstrationError, match="at least 2 are needed"):
        load_demonstrations([tmp_path / "d.csv"])
    with pytest.raises(DemonstrationError, match="at least 2 are needed"):
        learn([demo], 5, 0)


def test_more_components_than_samples_is_refused_by_name() -> None:
    with pytest.raises(DemonstrationError, match=r"gmm_components must be in \[1, 20\]"):
        fit_mixture(np.random.default_rng(0).normal(size=(20, 7)), 21, seed=0)


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"targets_deg": [90.0, 360.0]}, "targets_deg"),
        ({"targets_deg": [0.0]}, "targets_deg"),
        ({"targets_deg": [-10.0]}, "targets_deg"),
        ({"demonstrations": 1}, "demonstrations"),
        ({"gmm_components": 0}, "gmm_components"),
    ],
)
def test_bad_configs_are_refused_before_anything_runs(overrides: dict[str, object], field: str) -> None:
    with pytest.raises(ConfigError, match=field):
        get("spin").load_config(None, overrides)
