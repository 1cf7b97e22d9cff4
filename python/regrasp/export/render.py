"""Videos of recorded trials: one frame a control tick, rendered headless by MuJoCo
(``MUJOCO_GL=egl``, the package's default without a display), so that a dataset's video
has a frame for each of its rows.

Two ways to the plant's state at each tick:

* **re-run** (an experiment whose trials are flat, :meth:`Experiment.specs`: in-hand,
  scoop, four-finger): the trial runs again from its spec and seed, and the frame of tick
  ``k`` is drawn from the plant's full state right after the controller's tick ``k``
  (the state the series row of tick ``k`` records). The re-run's series must equal the
  stored ones bit for bit, else the video is refused (the code changed since the run);
* **replay** (a staged experiment, whose trials' specs come from earlier stages: the
  throw and catch, the spin): the recorded ground truth is written into the plant's
  model tick by tick. The throw's series hold the arm's joints, the left jaw and the
  object's pose (the right jaw mirrors the left, as its equality constraint holds it);
  the spin's the four joints and the disk's angle: the state the picture needs.

The rendering does not touch the trial: a re-run's frames are drawn from a copy of the
plant's state, in a model of its own with shadows, reflections and multisampling off
(MuJoCo's software GL renders a frame in about 2 ms that way instead of 25).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp.campaign.store import StoredTrial
from regrasp.datasets.video import VideoStats, VideoWriter
from regrasp.export.run import ExportError, StoredRun

__all__ = ["DEFAULT_SIZE", "FrameSink", "View", "render_episode", "rendering_unavailable"]

Array = npt.NDArray[np.float64]
DEFAULT_SIZE = (320, 240)
"""Width and height of a frame (pixels)."""


class FrameSink(Protocol):
    def append(self, frame: npt.NDArray[np.uint8]) -> None: ...


@dataclass(frozen=True)
class View:
    """A free camera: the point looked at (m), the distance to it (m), azimuth and
    elevation (deg)."""

    lookat: tuple[float, float, float]
    distance: float
    azimuth: float
    elevation: float


VIEWS: dict[str, View] = {
    "inhand": View((0.08, 0.0, 0.02), 0.32, 180.0, -60.0),
    "throwcatch": View((0.3, 0.0, 0.3), 0.85, 90.0, -10.0),
    "scoop": View((0.03, 0.0, 0.06), 0.36, 90.0, -12.0),
    "fourfinger": View((0.0, 0.0, 0.07), 0.5, 150.0, -20.0),
    "spin": View((0.13, 0.0, 0.015), 0.75, 180.0, -89.0),
}
"""Each experiment's camera (else the model's default free camera)."""


def rendering_unavailable() -> str | None:
    """Why MuJoCo cannot render here (no GL context), or None when it can."""
    try:
        model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='0.1'/></worldbody></mujoco>")
        renderer = mujoco.Renderer(model, 8, 8)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        renderer.update_scene(data)
        renderer.render()
        renderer.close()
    except Exception as e:  # GL errors come as several types (OpenGL, mujoco.FatalError, RuntimeError)
        return f"{type(e).__name__}: {e}"
    return None


class _Camera:
    """A renderer of one model: frames of a given state (``qpos``, ``mocap``), drawn
    from a scratch copy so that the caller's data is never touched."""

    def __init__(self, model: mujoco.MjModel, size: tuple[int, int], view: View | None) -> None:
        self.model = copy.copy(model)
        self.model.vis.quality.offsamples = 0
        if self.model.nlight == 0:
            # A model without lights of its own (the four-finger hand's) is lit by the headlight alone.
            self.model.vis.headlight.ambient[:] = 0.4
            self.model.vis.headlight.diffuse[:] = 0.7
        width, height = size
        self.model.vis.global_.offwidth = max(int(self.model.vis.global_.offwidth), width)
        self.model.vis.global_.offheight = max(int(self.model.vis.global_.offheight), height)
        self.renderer = mujoco.Renderer(self.model, height=height, width=width)
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
            self.renderer.scene.flags[flag] = False
        self.data = mujoco.MjData(self.model)
        self.camera = mujoco.MjvCamera()
        mujoco.mjv_defaultFreeCamera(self.model, self.camera)
        if view is not None:
            self.camera.lookat[:] = view.lookat
            self.camera.distance = view.distance
            self.camera.azimuth = view.azimuth
            self.camera.elevation = view.elevation

    def frame_of(self, source: mujoco.MjData) -> npt.NDArray[np.uint8]:
        """The picture of ``source``'s state (positions and mocap bodies)."""
        d = self.data
        d.qpos[:] = source.qpos
        if self.model.nmocap:
            d.mocap_pos[:] = source.mocap_pos
            d.mocap_quat[:] = source.mocap_quat
        return self.frame()

    def frame(self) -> npt.NDArray[np.uint8]:
        """The picture of the scratch state (:attr:`data`, positions set by the caller)."""
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)
        self.renderer.update_scene(self.data, camera=self.camera)
        frame: npt.NDArray[np.uint8] = self.renderer.render()
        return frame

    def close(self) -> None:
        self.renderer.close()


# ----- re-run ------------------------------------------------------------------------
@contextmanager
def _drawing_every_tick(draw: Callable[[mujoco.MjModel, mujoco.MjData], None]) -> Iterator[Callable[[], int]]:
    """While inside, every control tick of a lockstep run is drawn (``draw(model,
    data)``) from the state it saw: right before the plant's next physics step, or at the
    end of the run. Yields a function that draws the ticks still pending (call it after
    the run) and returns how many ticks were drawn in all."""
    from regrasp.experiments import lockstep
    from regrasp.plants import physics

    state: dict[str, Any] = {"pending": 0, "drawn": 0, "model": None, "data": None}
    real_step = physics.step
    real_run = lockstep.Lockstep.run

    def flush() -> None:
        while state["pending"]:
            if state["model"] is None:
                raise ExportError("the trial ticked before its plant stepped: no state to draw")
            draw(state["model"], state["data"])
            state["pending"] -= 1
            state["drawn"] += 1

    def step(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
        state["model"], state["data"] = model, data
        flush()
        real_step(model, data, nstep)

    def run(self: Any, control: Callable[[int, int], bool], duration_ns: int) -> Any:
        def watched(k: int, t_ns: int) -> bool:
            stop = control(k, t_ns)
            state["pending"] += 1
            return stop

        return real_run(self, watched, duration_ns)

    def finish() -> int:
        flush()
        return int(state["drawn"])

    physics.step = step
    lockstep.Lockstep.run = run  # type: ignore[method-assign]
    try:
        # The native tick calls neither: the trial runs its Python tick (bit-identical).
        with lockstep.python_tick():
            yield finish
    finally:
        physics.step = real_step
        lockstep.Lockstep.run = real_run  # type: ignore[method-assign]


@dataclass(frozen=True)
class _Episode:
    """One episode to draw: its run, trial and series, where its frames go, their size
    and the camera's view."""

    run: StoredRun
    trial: StoredTrial
    series: Mapping[str, Array]
    sink: FrameSink
    size: tuple[int, int]
    view: View | None


def _same_series(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    if set(a) != set(b):
        return False
    return all(np.array_equal(np.asarray(a[k]), np.asarray(b[k]), equal_nan=True) for k in a)


def _rerun(e: _Episode) -> None:
    run, trial, series, sink, size, view = e.run, e.trial, e.series, e.sink, e.size, e.view
    spec = run.spec(trial.index)
    cameras: dict[int, _Camera] = {}

    def draw(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        camera = cameras.get(id(model))
        if camera is None:
            camera = cameras[id(model)] = _Camera(model, size, view)
        sink.append(camera.frame_of(data))

    try:
        with _drawing_every_tick(draw) as finish:
            result = type(run.experiment).trial_fn(spec.params, spec.seed)
            drawn = finish()
    finally:
        for camera in cameras.values():
            camera.close()
    if not _same_series(result.series, series):
        raise ExportError(
            f"{run.root}: the re-run of trial {trial.index} does not reproduce its stored series (the code "
            "changed since the run?): no video of it"
        )
    ticks = len(series["t"])
    if drawn != ticks:
        raise ExportError(f"trial {trial.index}: the re-run drew {drawn} ticks, its series hold {ticks}")


# ----- replay ------------------------------------------------------------------------
def _replay_throwcatch(e: _Episode) -> None:
    from regrasp.plants import vx300s
    from regrasp.plants.throw_scene import ObjectBody, ThrowScene

    run, trial, series, sink, size, view = e.run, e.trial, e.series, e.sink, e.size, e.view
    name = trial.row["object"]
    body = next((o for o in run.config.objects if o.name == name), None)
    if body is None:
        raise ExportError(f"{run.root}: trial {trial.index}'s object {name!r} is not in its config")
    scene = ThrowScene(ObjectBody(tuple(body.size), body.mass, body.friction))
    camera = _Camera(scene.model, size, view)
    try:
        qpos = camera.data.qpos
        arm = np.asarray(scene.qpos_index)
        finger = scene.finger_qpos
        obj, _ = scene.object_slices()
        joints = np.column_stack([series[f"q_{j}"] for j in vx300s.ARM_JOINTS])
        pose = np.column_stack([series[f"object_{a}"] for a in ("x", "y", "z", "qw", "qx", "qy", "qz")])
        jaw = np.asarray(series["finger"])
        qpos[:] = scene.data.qpos
        for k in range(len(series["t"])):
            qpos[arm] = joints[k]
            qpos[finger] = jaw[k]
            qpos[finger + 1] = -jaw[k]
            qpos[obj] = pose[k]
            sink.append(camera.frame())
    finally:
        camera.close()


def _replay_spin(e: _Episode) -> None:
    from regrasp.plants.spin_disk import JOINTS, SpinDiskPlant

    trial, series, sink, size, view = e.trial, e.series, e.sink, e.size, e.view
    plant = SpinDiskPlant()
    camera = _Camera(plant.model, size, view)
    try:
        joints = np.column_stack([series[f"q{i}"] for i in range(4)])
        # disk_deg counts from the trial's initial angle, which trials.csv keeps.
        phi0 = math.radians(float(trial.row["initial_angle_deg"]))
        disk = phi0 + np.radians(np.asarray(series["disk_deg"]))
        qpos = camera.data.qpos
        qpos[:] = plant.data.qpos
        joint_index = np.array([plant.model.joint(j).qposadr[0] for j in JOINTS])
        disk_index = int(plant.model.joint("disk").qposadr[0])
        for k in range(len(series["t"])):
            qpos[joint_index] = joints[k]
            qpos[disk_index] = disk[k]
            sink.append(camera.frame())
    finally:
        camera.close()


Replay = Callable[["_Episode"], None]
REPLAYS: dict[str, Replay] = {"throwcatch": _replay_throwcatch, "spin": _replay_spin}
"""The staged experiments' replays of recorded ground truth, by registry name."""


def can_render(run: StoredRun) -> str | None:
    """Why the trials of ``run`` cannot be rendered, or None when they can."""
    if run.experiment.name in REPLAYS or not run.experiment.is_staged():
        return None
    return f"{run.experiment.name} runs in stages and has no replay of its recorded state"


def render_episode(
    run: StoredRun,
    trial: StoredTrial,
    series: Mapping[str, Array],
    sink: FrameSink,
    size: tuple[int, int] = DEFAULT_SIZE,
) -> None:
    """Appends one frame per tick of ``trial`` (``len(series["t"])`` frames) to ``sink``
    (module docs). Raises :class:`ExportError` when the trial cannot be rendered."""
    reason = can_render(run)
    if reason is not None:
        raise ExportError(f"--video: {reason}")
    view = VIEWS.get(run.experiment.name)
    replay = REPLAYS.get(run.experiment.name)
    (replay or _rerun)(_Episode(run, trial, series, sink, size, view))


def write_video(
    path: Path, fps: float, run: StoredRun, trial: StoredTrial, series: Mapping[str, Array], size: tuple[int, int]
) -> VideoStats:
    """The MP4 of one episode at ``path`` (:func:`render_episode`, one frame a tick); a
    failed rendering leaves no file."""
    sink = VideoWriter(path, fps, expected=len(series["t"]))
    try:
        render_episode(run, trial, series, sink, size)
    except BaseException:
        sink.abort()
        raise
    return sink.close()
