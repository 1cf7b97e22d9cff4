"""One scoop trial: plant, sensors, the Rust controller on the rtloop scheduler, and the
judge.

The loop (:class:`regrasp.rtloop.Loop` in sim mode) releases the control task at the
control rate; before each instant it advances the plant with the last command. The task
reads the encoders (quantised and noisy, :class:`regrasp.sensors.encoders.Encoders`,
delivered after their latency by a :class:`regrasp.rtloop.DelayLine`), lets the judge
observe the plant, and asks the Rust controller for four motor torques and the arm's
reference. The controller never sees the plant; the judge reads only the plant's ground
truth. Randomness (card pose, friction, encoder noise) comes from
:func:`regrasp.experiments.trial.trial_rngs`, so a trial is a pure function of
(config, seed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from regrasp import _native, rtloop
from regrasp.experiments.scoop.config import ScoopConfig
from regrasp.experiments.scoop.judge import ScoopJudge
from regrasp.experiments.scoop.models import cage_energy, caging_angle, strike_energy
from regrasp.experiments.trial import TrialResult, trial_rngs
from regrasp.plants.scoop_gripper import CardPose, Friction, ScoopGripperModel, ScoopGripperPlant
from regrasp.sensors.encoders import Encoders

__all__ = ["PHASES", "EncoderChannel", "Scene", "build_scene", "run_trial", "trial_key"]

PHASES = ("approach", "strike", "lift", "hold", "done", "missed")
_MAX_DURATION = 1.0  # s of simulated time; a scoop takes about 0.4 s


def trial_key(config: ScoopConfig, seed: int) -> dict[str, bool | int | float | str]:
    """What identifies a trial: the swept parameters and the seed."""
    return {
        "alpha_deg": config.alpha_deg,
        "d": config.d,
        "beta_deg": config.beta_deg,
        "tip": config.tip,
        "single_digit": config.single_digit,
        "strike_gain_finger": config.strike_gains[0],
        "strike_gain_thumb": config.strike_gains[1],
        "seed": seed,
    }


def _uniform(rng: np.random.Generator, bounds: tuple[float, float]) -> float:
    return float(rng.uniform(bounds[0], bounds[1]))


def _plant_model(config: ScoopConfig, friction: Friction) -> ScoopGripperModel:
    return ScoopGripperModel(
        swivel=config.tip == "swivel",
        card_width=config.card_width,
        card_length=config.card_length,
        card_thickness=config.card_thickness,
        card_mass=config.card_mass,
        table_tilt=math.radians(config.beta_deg),
        friction=friction,
        timestep=config.timestep,
    )


@dataclass
class _Command:
    """The command the plant holds between control ticks, and the tick count."""

    torque: np.ndarray
    arm_z: float
    arm_v: float
    phase: str = "approach"
    ticks: int = 0


class EncoderChannel:
    """The four motor encoders as the controller gets them: read at the control rate
    (quantised to 2**encoder_bits counts per turn, with noise), visible
    ``encoder_latency_samples`` ticks later. Before the first reading is visible the
    controller gets the first reading (a drive reports its last value)."""

    def __init__(self, config: ScoopConfig, rng: np.random.Generator) -> None:
        self.encoders = Encoders(2**config.encoder_bits, config.encoder_noise_counts, rng=rng)
        period_ns = round(1e9 / config.control_rate)
        samples = config.encoder_latency_samples
        self.line = rtloop.DelayLine(samples * period_ns, 4, samples + 2)
        self._first: np.ndarray | None = None

    def read(self, t_ns: int, true_angles: np.ndarray) -> np.ndarray:
        sample = self.encoders.read(true_angles)
        self.line.push(t_ns, sample)
        if self._first is None:
            self._first = sample
        seen = self.line.latest(t_ns)
        return self._first if seen is None else seen[1]


@dataclass(frozen=True)
class Scene:
    """A trial's world before its first tick: the plant with the settled gripper above
    the randomly placed card, and what was drawn."""

    plant: ScoopGripperPlant
    plan: _native.ScoopPlan
    z0: float  # carriage height at the start (m); the arm's reference is relative to it
    pose: CardPose
    friction: Friction
    settled: np.ndarray  # motor angles after settling (rad)
    rng_noise: np.random.Generator


def build_scene(config: ScoopConfig, seed: int) -> Scene:
    """The plant of trial `seed`, settled and ready; all randomness from `trial_rngs`."""
    rng_pose, rng_friction, rng_noise = trial_rngs(seed, 3)
    plan = config.plan
    friction = Friction(
        card_table=_uniform(rng_friction, config.friction_card_table),
        card_tip=_uniform(rng_friction, config.friction_card_tip),
        tip_table=_uniform(rng_friction, config.friction_tip_table),
    )
    plant = ScoopGripperPlant(_plant_model(config, friction))
    params = plant.params
    # The gripper has settled in its approach pose under the approach gains.
    approach = plan.approach()
    k_approach = config.velocity_gain * np.array([config.approach_gains[1]] * 2 + [config.approach_gains[0]] * 2)
    q0 = plant.equilibrium_motor_angles(approach, k_approach)
    plant.set_carriage(0.0, 0.0)
    plant.forward()
    # Height: the lowest point of the thumb's edge `approach_height` above the (tilted)
    # table under it; the table rises by tan(beta) per metre of +y.
    tip = plant.tip_position("thumb")
    edge_drop = 0.5 * params.tip_width * math.tan(params.table_tilt)
    z0 = config.approach_height + edge_drop - tip[2]
    plant.set_carriage(z0, -config.approach_speed)
    # The card: its near edge `strike_gap` ahead of the thumb's tip, with random error.
    pose = CardPose(
        x=float(tip[0])
        + config.strike_gap
        + config.card_width / 2
        + float(rng_pose.uniform(-1, 1)) * config.card_offset_x,
        y=float(rng_pose.uniform(-1, 1)) * config.card_offset_y,
        yaw=math.radians(float(rng_pose.uniform(-1, 1)) * config.card_yaw_deg),
    )
    plant.place_card(pose)
    plant.forward()
    return Scene(plant=plant, plan=plan, z0=float(z0), pose=pose, friction=friction, settled=q0, rng_noise=rng_noise)


def run_trial(config: ScoopConfig, seed: int) -> TrialResult:
    """Run one scoop and judge it."""
    scene = build_scene(config, seed)
    plant, plan, z0, pose, friction = scene.plant, scene.plan, scene.z0, scene.pose, scene.friction
    approach, q0, rng_noise = plan.approach(), scene.settled, scene.rng_noise

    encoders = EncoderChannel(config, rng_noise)
    controller = _native.ScoopController(plan)
    judge = ScoopJudge(plant, config.min_lift, 1.0 / config.control_rate)

    period_ns = round(1e9 / config.control_rate)
    step_ns = round(config.timestep * 1e9)
    n_max = int(_MAX_DURATION * config.control_rate)
    t_axis = np.empty(n_max)
    phase_log = np.empty(n_max)
    card_z = np.empty(n_max)
    card_x = np.empty(n_max)
    thumb_xz = np.empty((n_max, 2))
    torque_log = np.empty((n_max, 4))
    arm_log = np.empty((n_max, 2))
    held = _Command(torque=np.zeros(4), arm_z=0.0, arm_v=-config.approach_speed)

    def advance(t_prev_ns: int, t_ns: int) -> None:
        # Zero-order hold of the last command over [t_prev, t).
        steps = (t_ns - t_prev_ns) // step_ns
        if judge.awaiting_strike:
            for _ in range(steps):
                plant.step(held.torque, z0 + held.arm_z, held.arm_v, 1)
                judge.watch_step()
        elif steps:
            plant.step(held.torque, z0 + held.arm_z, held.arm_v, steps)

    def control(t_ns: int, _period_ns: int) -> None:
        k = held.ticks
        if k > 0:
            judge.observe()
        reading = encoders.read(t_ns, plant.motor_angles())
        torque, arm_z, arm_v, phase = controller.update(t_ns, reading)
        held.torque, held.arm_z, held.arm_v, held.phase, held.ticks = torque, arm_z, arm_v, phase, k + 1
        t_axis[k] = t_ns * 1e-9
        phase_log[k] = PHASES.index(phase)
        card_x[k], _, card_z[k] = plant.card_position()
        thumb = plant.tip_position("thumb")
        thumb_xz[k] = thumb[0], thumb[2]
        torque_log[k] = torque
        arm_log[k] = arm_z, arm_v
        if phase in ("done", "missed") or k + 1 >= n_max:
            raise rtloop.StopLoop

    loop = rtloop.Loop("sim")
    loop.add_task("control", callback=control, period_ns=period_ns)
    loop.run(n_max * period_ns, plant=advance)
    n, phase = held.ticks, held.phase

    collision = controller.collision
    verdict = judge.verdict(collided=collision is not None)
    vx = float(verdict.metrics["vx"])
    finger = plan.finger()
    q_goal = plan.goal()
    metrics: dict[str, float | bool | str] = {
        **verdict.metrics,
        "collision_time": collision[0] if collision else math.nan,
        "collision_joint": collision[1] if collision else -1,
        "final_phase": phase,
        "duration": float(t_axis[n - 1]) if n else 0.0,
        "friction_card_table": friction.card_table,
        "friction_card_tip": friction.card_tip,
        "friction_tip_table": friction.tip_table,
        "card_x0": pose.x,
        "card_y0": pose.y,
        "card_yaw0_deg": math.degrees(pose.yaw),
        "settle_sag_max": float(np.max(np.abs(q0 - approach))),
        "strike_energy": strike_energy(config.card_mass, vx) if math.isfinite(vx) else math.nan,
        "cage_energy": _cage_energy(config, finger, q_goal),
        "caging_angle_deg": math.degrees(caging_angle(math.radians(config.alpha_deg), config.d / config.card_width)),
    }
    series = {
        "t": t_axis[:n].copy(),
        "phase": phase_log[:n].copy(),
        "card_x": card_x[:n].copy(),
        "card_z": card_z[:n].copy(),
        "thumb_x": thumb_xz[:n, 0].copy(),
        "thumb_z": thumb_xz[:n, 1].copy(),
        **{f"torque_{i}": torque_log[:n, i].copy() for i in range(4)},
        "arm_z": arm_log[:n, 0].copy(),
        "arm_v": arm_log[:n, 1].copy(),
    }
    return TrialResult(
        key=trial_key(config, seed),
        success=verdict.success,
        metrics=metrics,
        failure=verdict.failure,
        series=series,
    )


def _cage_energy(config: ScoopConfig, finger: _native.FiveBarDigit, q_goal: np.ndarray) -> float:
    """E_cage (eq. 3) with the finger's vertical tip stiffness under its strike gains at
    its goal configuration: k_z = 1 / (J K^-1 J^T)_zz."""
    if config.single_digit:
        return math.nan
    jac = finger.tip_jacobian(float(q_goal[2]), float(q_goal[3]))
    k = config.velocity_gain * config.strike_gains[0]
    if k <= 0:
        return math.nan
    compliance = jac @ jac.T / k
    stiffness = 1.0 / compliance[1, 1]
    return cage_energy(math.radians(config.alpha_deg), config.d, config.card_width, config.card_mass, stiffness)
