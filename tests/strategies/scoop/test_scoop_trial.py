"""Scoop trials end to end: determinism, what a result holds, the judge's verdicts, the
encoder model, and the paper's headline in a quick mode."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from regrasp.core.trial import TrialResult
from regrasp.experiments.scoop import TABLE_II, ScoopTrial, config_for, run_trial
from regrasp.experiments.scoop.trial import motor_encoders


def test_a_trial_is_a_pure_function_of_config_and_seed() -> None:
    config = ScoopTrial(alpha_deg=50.0)
    a, b = run_trial(config, 7), run_trial(config, 7)
    assert a.key == b.key and a.success == b.success and a.failure == b.failure
    assert a.metrics.keys() == b.metrics.keys()
    for k in a.metrics:
        va, vb = a.metrics[k], b.metrics[k]
        assert va == vb or (isinstance(va, float) and math.isnan(va) and math.isnan(float(vb))), k
    for k in a.series:
        assert np.array_equal(a.series[k], b.series[k]), k
    c = run_trial(config, 8)
    assert c.metrics["card_x0"] != a.metrics["card_x0"]
    assert c.metrics["friction_card_tip"] != a.metrics["friction_card_tip"]


def test_what_a_result_holds() -> None:
    r = run_trial(ScoopTrial(alpha_deg=40.0, d=0.005), 3)
    assert isinstance(r, TrialResult)
    assert r.key["alpha_deg"] == 40.0 and r.key["d"] == 0.005 and r.key["seed"] == 3
    assert r.success and r.failure is None
    m: dict[str, Any] = dict(r.metrics)
    assert m["final_phase"] == "done" and m["collision_time"] < m["strike_time"] < 0.05
    assert 1.0 < m["vx"] < 3.0 and m["card_lowest_final"] >= 0.01
    assert m["card_max_penetration"] < 0.1 * 0.00076
    t = r.series["t"]
    assert np.all(np.diff(t) > 0) and len(t) == len(r.series["card_z"])
    assert r.series["card_z"][-1] > 0.01


def test_no_collision_is_judged_a_failure() -> None:
    # Started too high to reach the table before the approach times out.
    r = run_trial(ScoopTrial(approach_height=0.1), 0)
    assert not r.success and r.failure == "no_collision" and r.metrics["final_phase"] == "missed"


def test_a_steep_thumb_pushes_the_card() -> None:
    r = run_trial(ScoopTrial(alpha_deg=70.0), 0)
    assert not r.success and r.failure == "pushed"
    assert float(r.metrics["card_max_lift"]) < 2 * 0.00076


def test_the_controller_gets_quantised_delayed_encoder_readings() -> None:
    config = ScoopTrial(encoder_latency_samples=2, encoder_noise_counts=1.0)
    channel = motor_encoders(config, np.random.default_rng(0))
    count = 2 * math.pi / 2**config.encoder_bits
    period_ns = 1_000_000
    truth = [np.array([0.1, 0.2, 0.3, 0.4]) + 0.01 * k for k in range(2000)]
    readings = np.array([channel.read(k * period_ns, q) for k, q in enumerate(truth)])
    assert np.allclose(readings / count, np.round(readings / count), atol=1e-9)  # whole counts
    # Two ticks old (the first ticks repeat the first reading).
    errors = readings[2:] - np.array(truth[:-2])
    assert abs(errors.mean()) < 0.1 * count
    assert 0.8 * count < errors.std() < 1.4 * count
    np.testing.assert_array_equal(readings[0], readings[1])


@pytest.mark.slow
def test_quick_mode_shows_the_papers_headline() -> None:
    """A few trials per setting (the campaign runs 30): success falls with alpha and d,
    and on a tilted table swivel tips get the thumb under the card where fixed ones push
    it (the paper's "allowing the thumb to reliably penetrate the space beneath the
    object"). At the swivel rows' mapped gain (the paper's 60, 1.14 m/s) the swivel's
    pinch then holds about 40 % of the time over the evaluation seeds (the paper: 29 and
    28 of 30), too few for four trials: penetration is what is compared here."""
    n = 4

    def rate(setting: dict[str, object]) -> int:
        return sum(run_trial(config_for(setting), s).success for s in range(n))

    def failures(setting: dict[str, object]) -> list[str | None]:
        return [run_trial(config_for(setting), s).failure for s in range(n)]

    alpha = {s["alpha_deg"]: rate(s) for s in TABLE_II["alpha"] if s["alpha_deg"] in (40.0, 70.0)}
    d = {s["d"]: rate(s) for s in TABLE_II["d"] if s["d"] in (0.005, 0.028)}
    assert alpha[40.0] >= n - 1 and alpha[70.0] <= 1, alpha
    assert d[0.005] >= n - 1 and d[0.028] <= 1, d
    for beta in (15.0, 25.0):
        swivel = failures({**TABLE_II["swivel"][0], "beta_deg": beta, "tip": "swivel"})
        fixed = failures({**TABLE_II["swivel"][0], "beta_deg": beta, "tip": "fixed"})
        assert "pushed" not in swivel and fixed == ["pushed"] * n, (beta, swivel, fixed)
