"""The sensor models against closed forms: the encoder's quantisation step, noise and
latency in ticks; the pose camera's noise, angle convention, rate and latency; the force
sensor's saturation, noise and resolution; and the image-moment estimate from a
rendered frame (skipped where no GL is available)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from regrasp import rtloop
from regrasp.sensors.encoders import Encoder, counts_resolution
from regrasp.sensors.force import ForceSensor
from regrasp.sensors.pose_camera import PlanarPoseEstimator, PoseCamera, wrap_quarter

PERIOD_NS = 1_000_000


@pytest.mark.parametrize(
    ("angle", "wrapped"), [(0, 0), (44, 44), (46, -44), (90, 0), (-46, 44), (135, 45), (-135, 45), (200, 20)]
)
def test_orientation_is_known_modulo_90_deg(angle: float, wrapped: float) -> None:
    assert math.degrees(wrap_quarter(math.radians(angle))) == pytest.approx(wrapped)


def test_planar_estimates_have_the_stated_spread() -> None:
    est = PlanarPoseEstimator(
        pixel_size=2e-4, centroid_noise_px=0.5, edge_noise_px=1.0, object_size=0.05, rng=np.random.default_rng(3)
    )
    e = np.array([est.estimate(np.array([0.1, 0.0, 0.2])) for _ in range(4000)])
    assert e[:, 0].mean() == pytest.approx(0.1, abs=5e-6)
    # sigma = noise in pixels x pixel size; the angle's: edge noise over the half side.
    assert e[:, 0].std() == pytest.approx(0.5 * 2e-4, rel=0.05)
    assert e[:, 2].std() == pytest.approx(1.0 * 2e-4 / 0.025, rel=0.05)


def test_bad_sensor_parameters_are_named() -> None:
    with pytest.raises(ValueError, match="pixel_size must be finite and > 0, got 0"):
        PlanarPoseEstimator(pixel_size=0, centroid_noise_px=0.1, edge_noise_px=0.1, object_size=0.05)
    with pytest.raises(ValueError, match="mode must be 'model' or 'image'"):
        PlanarPoseEstimator(pixel_size=1e-4, centroid_noise_px=0.1, edge_noise_px=0.1, object_size=0.05, mode="lidar")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="counts_per_rev must be an int > 0, got 0"):
        counts_resolution(0)
    with pytest.raises(ValueError, match="noise_std must be finite and >= 0 \\(counts\\), got -1"):
        Encoder(1e-3, 2, noise_std=-1)
    with pytest.raises(ValueError, match="latency_ns must be an int >= 0 \\(ns\\), got 0.5"):
        Encoder(1e-3, 2, latency_ns=0.5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="noise_at must be 'counts' or 'signal', got 'after'"):
        Encoder(1e-3, 2, noise_at="after")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="range_n must be finite and > 0 \\(N\\), got 0"):
        ForceSensor(2, resolution=0.01, range_n=0)
    with pytest.raises(ValueError, match="fps must be finite and > 0, got 0"):
        PoseCamera(
            PlanarPoseEstimator(pixel_size=1e-4, centroid_noise_px=0, edge_noise_px=0, object_size=0.05),
            fps=0,
            latency_ns=0,
        )


def test_encoders_quantise_to_their_resolution() -> None:
    enc = Encoder(counts_resolution(4096), 2)
    q = np.array([0.1234567, -1.0])
    read = enc.read(0, q)
    step = 2 * np.pi / 4096
    assert np.all(np.abs(read - q) <= step / 2 + 1e-15)
    np.testing.assert_allclose(read / step, np.round(read / step), atol=1e-9)
    # The closed form: the nearest whole count.
    np.testing.assert_array_equal(read, np.round(q / step) * step)


@pytest.mark.parametrize("noise_at", ["counts", "signal"])
def test_encoder_noise_has_its_closed_form_spread(noise_at: str) -> None:
    step, sigma, n = 1e-3, 2.0, 20000
    enc = Encoder(step, 1, noise_std=sigma, noise_at=noise_at, rng=np.random.default_rng(5))  # type: ignore[arg-type]
    truth = np.array([0.25 * step])  # a quarter count off a whole count
    counts = np.array([enc.read(k, truth)[0] for k in range(n)]) / step
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-9)  # whole counts
    if noise_at == "counts":
        # round(x) + round(N(0, s)): the discrete noise's variance is s^2 + 1/12 (Sheppard).
        expected_mean, expected_var = 0.0, sigma**2 + 1 / 12
    else:
        # round(x + N(0, s)): the mean is x, the variance s^2 + 1/12.
        expected_mean, expected_var = 0.25, sigma**2 + 1 / 12
    assert counts.mean() == pytest.approx(expected_mean, abs=4 * sigma / math.sqrt(n))
    assert counts.var() == pytest.approx(expected_var, rel=0.04)


def test_noise_free_signal_encoders_draw_anyway_and_counts_encoders_do_not() -> None:
    rng_a, rng_b = np.random.default_rng(1), np.random.default_rng(1)
    Encoder(1e-3, 3, noise_at="signal", rng=rng_a).read(0, np.zeros(3))
    Encoder(1e-3, 3, noise_at="counts", rng=rng_b).read(0, np.zeros(3))
    fresh = np.random.default_rng(1)
    fresh.normal(size=3)
    assert rng_a.normal() == fresh.normal()  # the signal encoder drew three deviates
    assert rng_b.normal() == np.random.default_rng(1).normal()  # the counts encoder none


@pytest.mark.parametrize("latency_ticks", [0, 1, 3])
def test_encoder_latency_is_a_whole_number_of_ticks(latency_ticks: int) -> None:
    enc = Encoder(1e-6, 1, latency_ns=latency_ticks * PERIOD_NS, capacity=latency_ticks + 2)
    readings = [enc.read(k * PERIOD_NS, np.array([float(k)]))[0] for k in range(20)]
    # Tick k sees the sample of tick k - latency, and the first sample before that.
    assert readings == [float(max(0, k - latency_ticks)) for k in range(20)]


def test_pose_camera_delivers_each_estimate_its_latency_after_exposure() -> None:
    est = PlanarPoseEstimator(pixel_size=1e-4, centroid_noise_px=0.0, edge_noise_px=0.0, object_size=0.05)
    camera = PoseCamera(est, fps=500, latency_ns=3_000_000)
    seen = []
    loop = rtloop.Loop("sim")

    def expose(t_ns: int, _p: int) -> None:
        camera.expose(t_ns, np.array([t_ns * 1e-9, 0.0, 0.0]))

    def control(t_ns: int, _p: int) -> None:
        latest = camera.latest(t_ns)
        seen.append(None if latest is None else latest[0])

    loop.add_task("camera", callback=expose, rate_hz=500, order=0)
    loop.add_task("control", callback=control, period_ns=PERIOD_NS, order=1)
    loop.run(20 * PERIOD_NS)
    # Frames every 2 ms, visible 3 ms later: at t the newest frame exposed by t - 3 ms.
    expected = [None if k < 3 else 2_000_000 * ((k - 3) // 2) for k in range(20)]
    assert seen == expected
    assert [t for t, _ in camera.frames] == [2_000_000 * i for i in range(10)]
    np.testing.assert_allclose([e[0] for _, e in camera.frames], [0.002 * i for i in range(10)])


def test_force_sensor_saturates_adds_noise_and_quantises() -> None:
    sensor = ForceSensor(2, resolution=0.05, range_n=10.0, noise_std=0.2, rng=np.random.default_rng(2))
    readings = np.array([sensor.read(k, np.array([3.0, 25.0])) for k in range(20000)])
    np.testing.assert_allclose(readings / 0.05, np.round(readings / 0.05), atol=1e-9)
    # Noise std in N plus the quantisation's 1/12 count^2; the over-range one reads +-range.
    assert readings[:, 0].mean() == pytest.approx(3.0, abs=0.01)
    assert readings[:, 0].std() == pytest.approx(math.sqrt(0.2**2 + 0.05**2 / 12), rel=0.03)
    assert readings[:, 1].mean() == pytest.approx(10.0, abs=0.01)
    ideal = ForceSensor(1, resolution=0.01, range_n=5.0, latency_ns=2 * PERIOD_NS, capacity=4)
    out = [ideal.read(k * PERIOD_NS, np.array([0.1 * k]))[0] for k in range(6)]
    assert out == pytest.approx([0.0, 0.0, 0.0, 0.1, 0.2, 0.3])


def _gl_available() -> bool:
    os.environ.setdefault("MUJOCO_GL", "egl")
    try:
        import mujoco

        m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='.1'/></worldbody></mujoco>")
        with mujoco.Renderer(m, 8, 8) as r:
            r.render()
        return True
    except Exception:
        return False


needs_gl = pytest.mark.skipif(not _gl_available(), reason="no headless GL (EGL/OSMesa) here")


def test_predrawn_noise_continues_a_block_the_reads_started() -> None:
    # A force sensor drawing its noise 4 samples at a time, read once (as a trial's reset
    # reads it): the kernel's pre-drawn rows are the block's 3 left, then fresh draws, the
    # numbers 10 more reads would have drawn (one draw of 12 rows of the same generator).
    sensor = ForceSensor(3, resolution=0.01, range_n=50.0, noise_std=0.2, rng=np.random.default_rng(5), noise_block=4)
    sensor.read(0, np.zeros(3))
    noise = sensor.predrawn_noise(10)
    expected = np.random.default_rng(5).normal(0.0, 0.2 / 0.01, (12, 3))[1:11]
    assert noise is not None and noise.tobytes() == expected.tobytes()
    assert Encoder(0.01, 2).predrawn_noise(5) is None, "a noise-free counts encoder draws none"


@needs_gl
@pytest.mark.parametrize("yaw_deg", [0.0, 17.0, -30.0, 40.0])
def test_image_moments_recover_the_cube_pose(yaw_deg: float) -> None:
    import mujoco

    from regrasp.plants.two_finger_hand import TwoFingerHandPlant
    from regrasp.sensors.image_moments import ImageMoments

    plant = TwoFingerHandPlant(0.0555, 0.08)
    plant.place((0.095, 0.004), 0.0, 0.086)
    # Turn the cube alone (the fingers cannot follow it to 40 deg).
    adr = plant.model.joint("cube").qposadr[0]
    plant.data.qpos[adr + 3 : adr + 7] = [
        math.cos(math.radians(yaw_deg) / 2),
        0,
        0,
        math.sin(math.radians(yaw_deg) / 2),
    ]
    mujoco.mj_forward(plant.model, plant.data)
    moments = ImageMoments(plant.model, plant.data)
    x, y, theta = moments.measure()
    moments.close()
    px = plant.model.cam_fovy[plant.model.camera("top").id] / 490
    assert x == pytest.approx(0.095, abs=2 * px) and y == pytest.approx(0.004, abs=2 * px)
    assert math.degrees(theta) == pytest.approx(yaw_deg, abs=1.5)


@needs_gl
def test_a_trial_with_the_image_camera_and_a_video(tmp_path: Path) -> None:
    from regrasp.experiments.inhand import InHandConfig, run_trial
    from regrasp.experiments.inhand.config import CameraSection
    from regrasp.experiments.inhand.report import render_video

    e = InHandConfig(camera=CameraSection(mode="image", fps=500))
    trial = e.trial(e.objects[0], e.settings[1]).model_copy(update={"duration": 0.25})
    result = run_trial(trial, 0)
    assert result.success, result.metrics
    path = render_video(trial.model_copy(update={"duration": 0.05}), 0, tmp_path / "t.mp4", size=(160, 120))
    assert path.stat().st_size > 1000


@pytest.mark.parametrize("noise_at", ["counts", "signal"])
def test_the_native_sample_is_numpys_arithmetic_bit_for_bit(noise_at: str) -> None:
    """The sensor models' native arithmetic (regrasp._native.SensorBank) against the
    numpy expressions it replaced, on values that land on half counts (rounding half to
    even), beyond the saturation and across signs; noise in blocks or one sample at a
    time gives the same numbers from an unshared generator."""
    from regrasp._native import SensorBank

    rng = np.random.default_rng(11)
    step = np.array([0.5, 0.25, 1e-3, 2.0 * np.pi / 65536])
    bank = SensorBank(step.tolist(), range=3.0, noise_at=noise_at)
    for _ in range(300):
        truth = rng.choice([-1, 1], 4) * rng.integers(0, 20, 4) * step / 2 + rng.choice([0.0, 1e-13], 4)
        truth[rng.random(4) < 0.1] *= 100  # saturated
        noise = rng.normal(0.0, 0.7, 4)
        clipped = np.minimum(np.maximum(truth, -3.0), 3.0)
        if noise_at == "signal":
            expected = (clipped / step + noise).round() * step
        else:
            expected = ((clipped / step).round() + noise.round()) * step
        assert bank.sample(truth, noise).tobytes() == expected.tobytes()
    one, block = (
        ForceSensor(3, resolution=0.01, range_n=5.0, noise_std=0.2, rng=np.random.default_rng(4), noise_block=b)
        for b in (1, 7)
    )
    for k in range(30):
        truth = np.array([0.1 * k, -0.05 * k, 1.0])
        assert one.read(k, truth).tobytes() == block.read(k, truth).tobytes()
    with pytest.raises(ValueError, match=r"truth\[1\] must be finite, got NaN"):
        bank.sample([0.0, np.nan, 0.0, 0.0])
