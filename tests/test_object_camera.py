"""The object camera: its noise model, its angle convention, and the image-moment
estimate from a rendered frame (skipped where no GL is available)."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from regrasp.sensors.encoders import Encoders
from regrasp.sensors.object_camera import ObjectCamera, wrap_quarter


@pytest.mark.parametrize(
    ("angle", "wrapped"), [(0, 0), (44, 44), (46, -44), (90, 0), (-46, 44), (135, 45), (-135, 45), (200, 20)]
)
def test_orientation_is_known_modulo_90_deg(angle: float, wrapped: float) -> None:
    assert math.degrees(wrap_quarter(math.radians(angle))) == pytest.approx(wrapped)


def test_model_noise_has_the_stated_spread() -> None:
    cam = ObjectCamera(
        pixel_size=2e-4, centroid_noise_px=0.5, edge_noise_px=1.0, object_size=0.05, rng=np.random.default_rng(3)
    )
    est = np.array([[e.x, e.y, e.theta] for e in (cam.capture(0, 0.1, 0.0, 0.2) for _ in range(4000))])
    assert est[:, 0].mean() == pytest.approx(0.1, abs=5e-6)
    assert est[:, 0].std() == pytest.approx(0.5 * 2e-4, rel=0.05)
    assert est[:, 2].std() == pytest.approx(1.0 * 2e-4 / 0.025, rel=0.05)


def test_bad_camera_parameters_are_named() -> None:
    with pytest.raises(ValueError, match="pixel_size must be finite and > 0, got 0"):
        ObjectCamera(pixel_size=0, centroid_noise_px=0.1, edge_noise_px=0.1, object_size=0.05)
    with pytest.raises(ValueError, match="mode must be 'model' or 'image'"):
        ObjectCamera(pixel_size=1e-4, centroid_noise_px=0.1, edge_noise_px=0.1, object_size=0.05, mode="lidar")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="counts_per_rev must be > 0"):
        Encoders(0)


def test_encoders_quantise_to_their_resolution() -> None:
    enc = Encoders(4096)
    q = np.array([0.1234567, -1.0])
    read = enc.read(q)
    assert np.all(np.abs(read - q) <= np.pi / 4096 + 1e-15)
    assert np.allclose(read / (2 * np.pi / 4096), np.round(read / (2 * np.pi / 4096)))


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


@needs_gl
@pytest.mark.parametrize("yaw_deg", [0.0, 17.0, -30.0, 40.0])
def test_image_moments_recover_the_cube_pose(yaw_deg: float) -> None:
    import mujoco

    from regrasp.plants.two_finger_hand import TwoFingerHandPlant
    from regrasp.sensors.object_camera import ImageMoments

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
def test_a_trial_with_the_image_camera_and_a_video(tmp_path) -> None:
    from regrasp.experiments.inhand import InHandExperiment, run_trial
    from regrasp.experiments.inhand.config import CameraSpec
    from regrasp.experiments.inhand.report import render_video

    e = InHandExperiment(camera=CameraSpec(mode="image", fps=500))
    trial = e.trial(e.objects[0], e.settings[1]).model_copy(update={"duration": 0.25})
    result = run_trial(trial, 0)
    assert result.success, result.metrics
    path = render_video(trial.model_copy(update={"duration": 0.05}), 0, tmp_path / "t.mp4", size=(160, 120))
    assert path.stat().st_size > 1000
