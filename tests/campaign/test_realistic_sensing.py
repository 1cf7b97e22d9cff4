"""The realistic sensing and timing defaults, and the papers' own rules as variants: the
command delay, the encoders' delay, the in-hand camera's occlusion by the fingertips, the
in-hand catch rule switch and the throw-and-catch tolerance sweep's convergence rule."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from regrasp.campaign import StoredTrial
from regrasp.experiments.actuation import CommandDelay
from regrasp.experiments.inhand import sensing
from regrasp.experiments.inhand.config import InHandConfig, InHandTrial
from regrasp.experiments.inhand.trial import run_trial
from regrasp.experiments.scoop.config import ScoopTrial
from regrasp.experiments.throwcatch import tolerance_sweep as ts
from regrasp.experiments.throwcatch.config import ThrowCatchConfig
from regrasp.plants.two_finger_hand import TIPS, TwoFingerHandPlant
from regrasp.sensors.occlusion import FingertipOcclusion
from regrasp.sensors.pose_camera import PlanarPoseEstimator, PoseCamera


def _trial(**fields: object) -> InHandTrial:
    experiment = InHandConfig(**fields)  # type: ignore[arg-type]
    return experiment.trial(experiment.objects[0], experiment.settings[0])


# ----- the defaults are stated, and realistic -----------------------------------------
def test_defaults_are_realistic_and_each_can_be_turned_back_to_ideal() -> None:
    t = _trial()
    assert (t.encoders.delay_steps, t.command_delay_steps, t.camera.occlusion) == (1, 1, True)
    assert t.encoders.noise_counts > 0 and t.encoders.counts_per_rev == 65536
    tc = ThrowCatchConfig()
    assert (tc.encoders.delay_steps, tc.encoders.command_delay_steps) == (1, 1)
    sc = ScoopTrial()
    assert (sc.encoder_latency_samples, sc.command_delay_samples) == (1, 1)
    ideal = _trial(encoders={"noise_counts": 0.0, "delay_steps": 0}, command_delay_steps=0, camera={"occlusion": False})
    assert (ideal.encoders.delay_steps, ideal.command_delay_steps, ideal.camera.occlusion) == (0, 0, False)
    for model in (type(t), type(t.encoders), type(t.camera), type(sc)):
        for name in ("delay_steps", "command_delay_steps", "occlusion", "encoder_latency_samples"):
            field = model.model_fields.get(name)
            if field is not None:
                assert field.description and "ideal" in field.description, (model, name)


# ----- the command delay ----------------------------------------------------------------
def test_command_delay_returns_each_command_ticks_later() -> None:
    line = CommandDelay(2, -1)
    assert [line.push(k) for k in range(6)] == [-1, -1, 0, 1, 2, 3]
    assert [CommandDelay(0, -1).push(k) for k in range(3)] == [0, 1, 2]
    with pytest.raises(ValueError, match="ticks must be an int >= 0, got -1"):
        CommandDelay(-1, 0)


def test_inhand_torque_acts_one_control_period_after_it_was_computed() -> None:
    trial = _trial(duration=0.03)
    applied: list[np.ndarray] = []
    result = run_trial(trial, 3, on_tick=lambda plant, _t: applied.append(plant.data.ctrl.copy()))
    computed = np.stack([result.series[f"tau_{j}"] for j in ("left1", "left2", "right1", "right2")], axis=1)
    # on_tick(k) sees the plant as the physics of [t_(k-1), t_k) left it: the torque the
    # loop wrote for that period (its command goes through the loop, then the delay line).
    acted = np.asarray(applied)
    assert np.all(acted[:2] == 0.0)  # nothing had come through over the first period
    np.testing.assert_array_equal(acted[2:], computed[:-2])  # tick k's torque acted over [t_(k+1), t_(k+2))
    assert not np.array_equal(acted[2:], computed[1:-1])


def test_inhand_encoders_are_read_one_period_late_and_quantised() -> None:
    """The default encoders on a recorded joint series: each reading is the previous
    tick's true angle, within the quantisation and the noise (1 count, so 5 sigma)."""
    trial = _trial(duration=0.05)
    q = np.stack([run_trial(trial, 1).series[f"q_{j}"] for j in ("left1", "left2", "right1", "right2")], axis=1)
    encoders = sensing.joint_encoders(trial, np.random.default_rng(0))
    t_ns = np.arange(len(q)) * sensing.CONTROL_PERIOD_NS
    read = np.array([encoders.read(int(t), qk) for t, qk in zip(t_ns, q)])
    count = 2 * math.pi / trial.encoders.counts_per_rev
    np.testing.assert_allclose(read[1:], q[:-1], atol=5.5 * count)
    assert np.max(np.abs(read[1:] - q[1:])) > 10 * count  # the hand moves: a same-tick reading would differ
    np.testing.assert_allclose(read / count, np.round(read / count), atol=1e-6)


# ----- the in-hand camera's occlusion ------------------------------------------------------
def test_a_tip_over_the_middle_of_the_square_covers_its_disc() -> None:
    """Closed form: a disc of radius r inside a square of side D covers pi r^2 / D^2, and
    one centred at (a, 0) moves the visible centroid by -a pi r^2 / (D^2 - pi r^2)."""
    size, r = 0.06, 0.0085
    occlusion = FingertipOcclusion(size, r, max_covered=0.5, grid=200)
    share = math.pi * r * r / size**2
    hidden = occlusion.of((0.1, 0.02, 0.0), np.array([[0.1, 0.02]]))
    assert hidden.covered == pytest.approx(share, rel=0.01)
    assert (hidden.dx, hidden.dy) == (pytest.approx(0.0, abs=1e-5), pytest.approx(0.0, abs=1e-5))
    a, theta = 0.012, 0.3
    centre = np.array([0.1 + a * math.cos(theta), 0.02 + a * math.sin(theta)])
    hidden = occlusion.of((0.1, 0.02, theta), centre[None, :])
    shift = -a * share / (1 - share)
    assert hidden.dx == pytest.approx(shift * math.cos(theta), rel=0.02)
    assert hidden.dy == pytest.approx(shift * math.sin(theta), rel=0.02)
    assert not hidden.lost


def test_a_tip_touching_a_face_covers_nothing_and_one_over_the_cube_loses_it() -> None:
    size, r = 0.05, 0.0085
    occlusion = FingertipOcclusion(size, r, max_covered=0.02)
    assert occlusion.of((0.0, 0.0, 0.0), np.array([[size / 2 + r + 1e-6, 0.0]])).covered == 0.0
    assert occlusion.of((0.0, 0.0, 0.0), np.array([[size / 2 + r - 0.002, 0.0]])).covered > 0.0
    assert occlusion.of((0.0, 0.0, 0.0), np.array([[0.0, 0.0]])).lost
    camera = PoseCamera(
        PlanarPoseEstimator(
            pixel_size=2.5e-4,
            centroid_noise_px=0.0,
            edge_noise_px=0.0,
            object_size=size,
            occlusion=occlusion,
        ),
        fps=700.0,
        latency_ns=0,
    )
    assert camera.expose(0, np.array([0.1, 0.0, 0.0]), occluders=np.array([[0.1, 0.0]])) is None
    seen = camera.expose(1, np.array([0.1, 0.0, 0.0]), occluders=np.array([[0.3, 0.0]]))
    assert seen is not None and seen[0] == pytest.approx(0.1)
    estimator = camera.estimator
    assert isinstance(estimator, PlanarPoseEstimator)
    assert (estimator.occluded_frames, estimator.covered_frames) == (1, 1)


def test_the_cameras_tip_positions_are_mujocos_tips() -> None:
    """The occluders' image positions: the tips' centres from the finger kinematics, as
    MuJoCo places the tip geoms (the top camera is orthographic, looking down)."""
    plant = TwoFingerHandPlant(0.05, 0.06)
    plant.place((0.086, 0.002), 0.1, 0.086)
    plant.data.qpos[:4] += [0.1, -0.2, 0.15, 0.05]
    mujoco.mj_forward(plant.model, plant.data)
    tips = sensing.tip_centres(plant.fingers, plant.joint_positions())
    truth = np.array([plant.data.geom_xpos[plant.model.geom(t).id][:2] for t in TIPS])
    np.testing.assert_allclose(tips, truth, atol=1e-12)
    cam = plant.model.camera("top")
    assert int(plant.model.cam_projection[cam.id]) == int(mujoco.mjtProjection.mjPROJ_ORTHOGRAPHIC)


def test_tips_on_the_faces_of_a_placed_cube_do_not_cover_it() -> None:
    """The geometric argument of regrasp.sensors.occlusion: tips touching the faces (the
    grasp the plant places) cover none of the square."""
    plant = TwoFingerHandPlant(0.0555, 0.08)
    q = plant.place((0.095, 0.0), 0.1, 0.086)
    occlusion = FingertipOcclusion(0.0555, plant.hand.tip_radius, max_covered=0.25)
    x, y, _z, yaw = plant.cube_pose()
    assert occlusion.of((x, y, yaw), sensing.tip_centres(plant.fingers, q)).covered == 0.0


# ----- the in-hand catch rule ------------------------------------------------------------------
def test_paper_catch_rule_switches_to_the_70_degree_trigger_without_extrapolation() -> None:
    ours = _trial().native_controller_config(0.05)
    paper = _trial(catch_rule="paper").native_controller_config(0.05)
    assert (ours["catch_trigger"], ours["extrapolate_vision"]) == ("predicted", True)
    assert (paper["catch_trigger"], paper["extrapolate_vision"]) == ("angle", False)
    assert paper["catch_theta_obj"] == pytest.approx(math.radians(70.0))
    assert {k: v for k, v in paper.items() if k not in ("catch_trigger", "extrapolate_vision")} == {
        k: v for k, v in ours.items() if k not in ("catch_trigger", "extrapolate_vision")
    }


# ----- the throw-and-catch tolerance sweep -----------------------------------------------------
def test_convergence_needs_k_consecutive_throws_within_tolerance() -> None:
    ok = [False, True, True, False, True, True, True, False]
    assert ts.converged_at(ok, 3) == 5
    assert ts.converged_at(ok, 2) == 2
    assert ts.converged_at(ok, 4) is None
    assert ts.converged_at([], 1) is None
    with pytest.raises(ValueError):
        ts.converged_at(ok, 0)


def _stored(index: int, stage: str, err: tuple[float, float, float], held: bool = True) -> StoredTrial:
    row = {"object": "cube", "stage": stage, "iteration": index, "held": held}
    for prefix in ("flight_err", "grasp_err"):
        row.update({f"{prefix}_x": err[0], f"{prefix}_z": err[1], f"{prefix}_pitch_deg": err[2]})
    return StoredTrial(index, 0, False, None, row)  # type: ignore[arg-type]


def test_sweep_rejudges_a_synthetic_residual_series_at_each_tolerance() -> None:
    """A residual that shrinks 5, 3.5, 2.5, 1.8, 1.2, 1, 1 mm (pitch 0.5 deg): with k = 3
    it converges at iteration 1 for 6 mm, 2 for 4 mm, 3 for 3 mm and 4 for 2 mm."""
    errors = [0.005, 0.0035, 0.0025, 0.0018, 0.0012, 0.001, 0.001]
    trials = [_stored(i, "refine", (e, -e / 2, 0.5)) for i, e in enumerate(errors)]
    trials += [_stored(10 + i, "evaluate", (e, 0.0, 0.5), held=i != 0) for i, e in enumerate((0.001, 0.0025, 0.005))]
    trials += [_stored(20 + i, "baseline", (0.0045, 0.0, 0.5)) for i in range(4)]
    rows = ts.sweep(trials, ["cube"], angles_deg=(1.5,))
    by_tol = {r["position_tolerance_m"]: r for r in rows}
    assert {p: by_tol[p]["converged_at"] for p in ts.POSITION_TOLERANCES_M} == {
        0.002: 4,
        0.003: 3,
        0.004: 2,
        0.006: 1,
    }
    # The first evaluation throw was dropped: success needs the object held.
    assert [by_tol[p]["successes_after"] for p in ts.POSITION_TOLERANCES_M] == [0, 1, 1, 2]
    assert [by_tol[p]["successes_without_refinement"] for p in ts.POSITION_TOLERANCES_M] == [0, 0, 0, 4]
    assert (
        by_tol[0.006]["converged_at_without_refinement"] == 1
        and by_tol[0.004]["converged_at_without_refinement"] is None
    )
    assert ts.sweep(trials, ["cube"], angles_deg=(0.4,))[0]["converged_at"] is None


def test_sweep_over_seeds_keeps_each_seeds_convergence_and_pools_the_successes() -> None:
    """Two seeds of the synthetic series above, the second with a larger residual: their
    convergence iterations stay per seed, the successes add up, with scipy's Wilson
    interval of the pooled count."""
    from regrasp.experiments.throwcatch.experiment import ThrowCatchPlugin
    from regrasp.statistics import wilson_interval

    def seed_summary(scale: float) -> dict[str, object]:
        errors = [scale * e for e in (0.005, 0.0035, 0.0025, 0.0018, 0.0012, 0.001, 0.001)]
        trials = [_stored(i, "refine", (e, 0.0, 0.5)) for i, e in enumerate(errors)]
        trials += [_stored(10 + i, "evaluate", (scale * 0.001, 0.0, 0.5)) for i in range(3)]
        trials += [_stored(20 + i, "baseline", (0.0045, 0.0, 0.5)) for i in range(4)]
        return {"tolerance_sweep": {"k": 3, "rows": ts.sweep(trials, ["cube"], angles_deg=(1.5,))}}

    summaries = {100: seed_summary(1.0), 101: seed_summary(2.5)}
    pooled = {r["position_tolerance_m"]: r for r in ts.over_seeds(summaries)}
    # 2.5 x the residual (12.5, 8.75, 6.25, 4.5, 3, 2.5, 2.5 mm): within 3 mm from iteration 5 on.
    assert pooled[0.003]["converged_at"] == [3, 5]
    assert pooled[0.002]["converged_at"] == [4, None]
    # Evaluation throws of 1 mm and 2.5 mm: within 3 mm on both seeds, within 2 mm on one.
    assert pooled[0.002]["after"]["successes"] == 3 and pooled[0.003]["after"]["successes"] == 6
    assert pooled[0.003]["after"]["ci95"] == wilson_interval(6, 6)
    assert pooled[0.006]["without_refinement"] == {"successes": 8, "trials": 8, "ci95": wilson_interval(8, 8)}
    table = ThrowCatchPlugin().seeds_report(ThrowCatchPlugin.config_model(), summaries)[0]
    assert [row[2] for row in table.rows] == ["4 -", "3 5", "2 5", "1 4"]  # type: ignore[union-attr]
    with pytest.raises(ValueError, match="missing on some seeds"):
        ts.over_seeds({100: summaries[100], 101: {"tolerance_sweep": {"k": 3, "rows": []}}})


# ----- the scoop plant, frozen ---------------------------------------------------------------
def test_scoop_plant_defaults_are_the_frozen_declaration() -> None:
    """Every declared plant value is the config's default: moving one fails here."""
    from regrasp.experiments.scoop.experiment import ScoopPlugin
    from regrasp.experiments.scoop.frozen_plant import FROZEN_PLANT, frozen_values
    from regrasp.experiments.scoop.settings import TABLE_I, TABLE_II, TABLE_II_THUMB_GAINS

    config = ScoopTrial()
    for name, value in frozen_values().items():
        got = getattr(config, name)
        assert (tuple(got) if isinstance(got, tuple) else got) == pytest.approx(value), name
    gains = next(p for p in FROZEN_PLANT if p.name == "TABLE_I.v.strike_gains").value
    assert tuple(s["strike_gains"][1] for s in TABLE_I["v"]) == gains
    table_ii = next(p for p in FROZEN_PLANT if p.name == "TABLE_II.thumb_gains").value
    assert tuple(TABLE_II_THUMB_GAINS.values()) == table_ii
    # Every Table II setting runs the mapped gain of the paper's.
    for sweep in TABLE_II.values():
        for s in sweep:
            assert s["strike_gains"] == (s["paper_strike_gains"][0], TABLE_II_THUMB_GAINS[s["paper_strike_gains"][1]])
    assert set(FROZEN_PLANT) <= set(ScoopPlugin.calibration)


def test_scoop_margin_table_bins_success_by_the_energy_margin() -> None:
    from regrasp.experiments.scoop import sensitivity

    def row(sweep: str, strike: float, cage: float, success: bool, table: str = "II") -> dict[str, str]:
        return {
            "table": table,
            "sweep": sweep,
            "strike_energy": str(strike),
            "cage_energy": "0.0",
            "cage_energy_preloaded": str(cage),
            "success": str(success),
        }

    rows = [
        row("d", 0.030, 0.038, False),  # -8 mJ: in [-10, 0)
        row("v", 0.030, 0.035, True),  # -5 mJ
        row("alpha", 0.030, 0.027, True),  # +3 mJ: in [0, 5)
        row("d", 0.050, 0.001, True),  # +49 mJ: in [40, inf)
        row("swivel", 0.030, 0.040, False),  # not a trend sweep: left out
        row("v", 0.030, 0.0, False, table="I"),  # not Table II: left out
        row("d", math.nan, 0.010, False),  # no strike: left out
    ]
    got = {(lo, hi): (n, k) for lo, hi, n, k in sensitivity.margin_table(rows)}
    assert got == {(-10.0, 0.0): (2, 1), (0.0, 5.0): (1, 1), (40.0, math.inf): (1, 1)}
    # Against eq. 3's E_cage (0 here) every margin is the strike energy itself.
    plain = {(lo, hi): (n, k) for lo, hi, n, k in sensitivity.margin_table(rows, "cage_energy")}
    assert plain == {(30.0, 40.0): (3, 2), (40.0, math.inf): (1, 1)}


def test_scoop_sensitivity_pools_the_seeds_of_a_seeds_run(tmp_path: Path) -> None:
    from regrasp.experiments.scoop import sensitivity

    for seed, success in ((100, "True"), (101, "False")):
        (tmp_path / f"seed-{seed}").mkdir()
        (tmp_path / f"seed-{seed}" / "trials.csv").write_text(f"table,sweep,setting,success\nII,d,0,{success}\n")
    rows = sensitivity.run_rows(tmp_path)
    assert [r["success"] for r in rows] == ["True", "False"]
    assert sensitivity.sweep_rates(rows)["d"][0] == 0.5
    # A single run's own trials.csv wins over any seed directories.
    (tmp_path / "trials.csv").write_text("table,sweep,setting,success\nII,d,0,True\n")
    assert len(sensitivity.run_rows(tmp_path)) == 1
    with pytest.raises(FileNotFoundError, match="no trials.csv"):
        sensitivity.run_rows(tmp_path / "seed-100" / "nothing")


def test_scoop_sensitivity_spearman_is_scipys_on_the_papers_counts() -> None:
    from regrasp.experiments.scoop import sensitivity

    rows = [
        {"table": "II", "sweep": "alpha", "setting": str(i), "success": str(k < 5 - i)}
        for i in range(5)
        for k in range(5)
    ]
    rates = sensitivity.sweep_rates(rows)
    assert rates["alpha"] == [1.0, 0.8, 0.6, 0.4, 0.2]
    assert sensitivity.spearman_with_paper("alpha", rates["alpha"]) == pytest.approx(1.0)
    assert sensitivity.spearman_with_paper("alpha", rates["alpha"][::-1]) == pytest.approx(-1.0)
    assert math.isnan(sensitivity.spearman_with_paper("alpha", [0.5] * 5))


def test_inhand_servo_compensates_the_stated_loop_delay() -> None:
    config = _trial().native_controller_config(0.05)
    assert config["delay_compensation_ns"] == 2_000_000  # 1 encoder period + 1 command period
    assert "delay_compensation_ns" not in _trial(controller={"compensate_delay": False}).native_controller_config(0.05)
    ideal = _trial(encoders={"delay_steps": 0}, command_delay_steps=0).native_controller_config(0.05)
    assert ideal["delay_compensation_ns"] == 0


def test_delay_compensation_servos_on_the_joints_predicted_over_the_delay() -> None:
    """While grasping (the reference does not depend on the joints) the compensated servo's
    torque differs from the plain one's, on the same readings, by -kp v delay: its P term
    acts on q + v delay (v the filtered velocity, here that of a steady ramp)."""
    from regrasp._native import InHandController

    base = _trial(controller={"compensate_delay": False}).native_controller_config(0.0555)
    delay_ns = 2_000_000
    plain, compensated = InHandController(base), InHandController({**base, "delay_compensation_ns": delay_ns})  # type: ignore[arg-type]
    plant = TwoFingerHandPlant(0.0555, 0.08)
    q0 = plant.place((0.095, 0.0), 0.0, 0.086)
    rate = np.array([0.05, -0.04, 0.03, 0.02])  # rad/s, slow enough to stay off the torque limit
    for c in (plain, compensated):
        c.reset(0, q0)
    kp = float(base["servo"]["kp"])  # type: ignore[index]
    for k in range(1, 15):
        q = q0 + rate * k * 1e-3
        a, b = plain.update(k * 1_000_000, q), compensated.update(k * 1_000_000, q)
    assert plain.phase == compensated.phase == "grasping"
    np.testing.assert_allclose(b - a, -kp * rate * delay_ns * 1e-9, rtol=1e-3)
