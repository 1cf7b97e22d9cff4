"""One scoop trial ("High-Speed Scooping through Dynamic Manipulation: Model and
Practice", Cha, Lee, Seo): plant, sensors, the Rust controller on the lockstep driver
(:mod:`regrasp.experiments.lockstep`), and the judge.

The driver releases the control tick at the control rate; before each instant it
advances the plant with the last command that has come through (commands act
``command_delay_samples`` ticks after they were computed,
:class:`regrasp.experiments.actuation.CommandDelay`) (while the thumb has yet to touch the card,
one physics step at a time, so that the judge catches the strike's first contact). The
tick lets the judge observe the plant, reads the motor encoders (quantised and noisy,
:class:`regrasp.sensors.encoders.Encoder`, visible after their latency), and asks the
Rust controller for four motor torques and the arm's reference. The controller never
sees the plant; the judge reads only the plant's ground truth. Randomness (card pose,
friction, encoder noise) comes from :func:`regrasp.core.seeds.trial_rngs`, so a
trial is a pure function of (config, seed).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from regrasp import RegraspError, _native
from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.fault_session import FaultSession
from regrasp.experiments.lockstep import Lockstep, LockstepRun, Recorder, native_tick_allowed
from regrasp.experiments.scoop.config import ScoopTrial
from regrasp.experiments.scoop.judge import ScoopJudge
from regrasp.experiments.scoop.models import cage_energy, caging_angle, strike_energy
from regrasp.plants.scoop_gripper import CardPose, Friction, ScoopGripperModel, ScoopGripperPlant
from regrasp.sensors.encoders import Encoder, counts_resolution

__all__ = ["PHASES", "SERIES", "Scene", "build_scene", "motor_encoders", "run_trial", "trial_key"]

PHASES = ("approach", "strike", "lift", "hold", "done", "missed")
SERIES = (
    "t",
    "phase",
    "card_x",
    "card_z",
    "thumb_x",
    "thumb_z",
    *(f"torque_{i}" for i in range(4)),
    "arm_z",
    "arm_v",
    # The motor encoder readings the controller got (its only input).
    *(f"enc_{i}" for i in range(4)),
)
#: The longest trial (s of simulated time; a scoop takes about 0.4 s).
MAX_DURATION_S = 1.0


def trial_key(config: ScoopTrial, seed: int) -> dict[str, bool | int | float | str]:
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


def _plant_model(config: ScoopTrial, friction: Friction) -> ScoopGripperModel:
    return ScoopGripperModel(
        swivel=config.tip == "swivel",
        card_width=config.card_width,
        card_length=config.card_length,
        card_thickness=config.card_thickness * config.plant.card_thickness_scale,
        card_mass=config.card_mass,
        table_tilt=math.radians(config.beta_deg),
        friction=friction,
        timestep=config.timestep,
    )


def motor_encoders(config: ScoopTrial, rng: np.random.Generator) -> Encoder:
    """The four motor encoders as the controller gets them: read at the control rate,
    quantised to 2**encoder_bits counts per turn with noise, visible
    ``encoder_latency_samples`` ticks later (before that, the first reading)."""
    period_ns = round(1e9 / config.control_rate)
    samples = config.encoder_latency_samples
    return Encoder(
        counts_resolution(2**config.encoder_bits),
        4,
        noise_std=config.encoder_noise_counts,
        latency_ns=samples * period_ns,
        capacity=samples + 2,
        rng=rng,
    )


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


def build_scene(config: ScoopTrial, seed: int) -> Scene:
    """The plant of trial `seed`, settled and ready; all randomness from `trial_rngs`."""
    rng_pose, rng_friction, rng_noise = trial_rngs(seed, 3)
    plan = config.plan
    moved = config.plant  # the robustness sweep's factors on the draws
    friction = Friction(
        card_table=_uniform(rng_friction, config.friction_card_table) * moved.table_friction_scale,
        card_tip=_uniform(rng_friction, config.friction_card_tip) * moved.card_friction_scale,
        tip_table=_uniform(rng_friction, config.friction_tip_table) * moved.table_friction_scale,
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


def run_trial(config: ScoopTrial, seed: int, *, hook: ControlHook | None = None) -> TrialResult:
    """Run one scoop and judge it. ``hook`` may replace the controller's command
    ``(torques, arm_z, arm_v, phase)`` (:mod:`regrasp.experiments.control_hook`;
    measurements ``(encoders,)``): the trial ends by the phase it returns."""
    scene = build_scene(config, seed)
    plant, plan, z0, pose, friction = scene.plant, scene.plan, scene.z0, scene.pose, scene.friction
    if hook is not None:
        hook.attach(plant)
    approach, q0, rng_noise = plan.approach(), scene.settled, scene.rng_noise

    faults = FaultSession(config.faults, round(1e9 / config.control_rate), config.control_timing)
    encoders = faults.encoders(motor_encoders(config, rng_noise))
    controller = _native.ScoopController(plan)
    judge = ScoopJudge(plant, config.min_lift, 1.0 / config.control_rate)

    period_ns = round(1e9 / config.control_rate)
    n_max = int(MAX_DURATION_S * config.control_rate)
    recorder = Recorder(SERIES, n_max)
    loop = _Loop(config, plant, controller, encoders, faults, judge, recorder, z0, period_ns, n_max)
    # The native tick, unless a hook acts, a fault wraps the sensors or the caller watches
    # the Python tick.
    native = hook is None and not faults.active and native_tick_allowed()
    run, phase = loop.run_native() if native else loop.run_python(hook)
    n = run.ticks  # phase: the last tick's (its command acts a period later)
    series = recorder.series(n)

    collision = controller.collision
    verdict = judge.verdict()
    vx = float(verdict["vx"])
    finger = plan.finger()
    q_goal = plan.goal()
    metrics: dict[str, float | bool | str] = {
        **verdict.metrics(),
        "collision_time": collision[0] if collision else math.nan,
        "collision_joint": collision[1] if collision else -1,
        "final_phase": phase,
        "duration": float(series["t"][n - 1]) if n else 0.0,
        "friction_card_table": friction.card_table,
        "friction_card_tip": friction.card_tip,
        "friction_tip_table": friction.tip_table,
        "card_x0": pose.x,
        "card_y0": pose.y,
        "card_yaw0_deg": math.degrees(pose.yaw),
        "settle_sag_max": float(np.max(np.abs(q0 - approach))),
        "strike_energy": strike_energy(config.card_mass, vx) if math.isfinite(vx) else math.nan,
        "cage_energy": _cage_energy(config, finger, q_goal),
        "cage_energy_preloaded": _cage_energy(
            config, finger, q_goal, config.finger_goal_press - config.finger_clearance
        ),
        "caging_angle_deg": math.degrees(caging_angle(math.radians(config.alpha_deg), config.d / config.card_width)),
    }
    result = TrialResult(
        key=trial_key(config, seed),
        success=verdict.success,
        metrics=metrics,
        failure=verdict.failure,
        series=series,
    )
    torque = np.column_stack([series[name] for name in SERIES if name.startswith("torque_")])
    return faults.annotate(result, run, torque=torque, limit=config.torque_limit, fault_phase=False)


@dataclass(frozen=True)
class _Loop:
    """A trial's lockstep loop, on the Python or the native tick: the same plant, judge,
    readings, commands and record."""

    config: ScoopTrial
    plant: ScoopGripperPlant
    controller: Any
    encoders: Any
    faults: FaultSession
    judge: ScoopJudge
    recorder: Recorder
    z0: float
    period_ns: int
    n_max: int

    def _advance(self, held: Callable[[], tuple[Any, float, float]]) -> Callable[[int, int], None]:
        """The plant's zero-order hold of the command ``held()`` over ``[t_prev, t)``
        (while the thumb has yet to touch the card, one physics step at a time, each
        watched by the judge)."""
        plant, judge, z0 = self.plant, self.judge, self.z0
        step_ns = round(self.config.timestep * 1e9)

        def advance(t_prev_ns: int, t_ns: int) -> None:
            steps = (t_ns - t_prev_ns) // step_ns
            torque, arm_z, arm_v = held()
            arm_z = z0 + arm_z
            if judge.awaiting_strike:
                for _ in range(steps):
                    plant.step(torque, arm_z, arm_v, 1)
                    judge.watch_step()
            elif steps:
                plant.step(torque, arm_z, arm_v, steps)

        return advance

    def _initial(self) -> tuple[Any, float, float, str]:
        """What the plant holds before the first command comes through."""
        return np.zeros(4), 0.0, -self.config.approach_speed, "approach"

    def run_python(self, hook: ControlHook | None) -> tuple[LockstepRun, str]:
        """The loop with the control tick in Python (a hook, or faults that wrap the
        sensors); the run and the last tick's phase."""
        plant, judge, encoders, controller, faults = self.plant, self.judge, self.encoders, self.controller, self.faults
        rows, n_max = self.recorder.rows, self.n_max
        # The command the plant holds between ticks: torques, arm reference, phase.
        held: list[Any] = list(self._initial())
        # The last command computed (a refused tick repeats it).
        last: list[Any] = [tuple(held)]

        def control(k: int, t_ns: int) -> bool:
            if k > 0:
                judge.observe()
            reading = encoders.read(t_ns, plant.motor_angles())
            try:
                computed = controller.update(t_ns, reading)
            except (RegraspError, ValueError) as e:
                # A refused tick leaves the controller as it was: this one repeats the last command.
                faults.refused(t_ns, e)
                computed = last[0]
            if hook is not None:
                computed = hook.act(k, t_ns, (reading,), computed)
            last[0] = computed
            torque, arm_z, arm_v, phase = computed
            actuate(torque, arm_z, arm_v, phase)
            # (Python floats: numpy converts them into the row faster than its own scalars.)
            card_x, _, card_z = plant.card_position().tolist()
            thumb_x, _, thumb_z = plant.tip_position("thumb").tolist()
            rows[k] = (
                t_ns * 1e-9,
                PHASES.index(phase),
                card_x,
                card_z,
                thumb_x,
                thumb_z,
                *torque.tolist(),
                arm_z,
                arm_v,
                *reading.tolist(),
            )
            return phase in ("done", "missed") or k + 1 >= n_max

        advance = self._advance(lambda: (held[0], held[1], held[2]))
        driver = Lockstep(advance, control_period_ns=self.period_ns, timing=faults.timing)
        delay = self.config.command_delay_samples
        actuate = driver.actuator(lambda *command: held.__setitem__(slice(None), command), delay_ticks=delay)
        run = driver.run(control, n_max * self.period_ns)
        return run, str(last[0][3])

    def run_native(self) -> tuple[LockstepRun, str]:
        """The loop with the native tick (:meth:`Lockstep.run_kernel`): the readings,
        commands, stop rule and record of :meth:`run_python` without a hook. The plant
        stays the Python ``advance`` (the judge watches its steps until the strike) and
        the judge observes each tick after the first as a task of the loop before the
        tick, at the same instants and state as the Python tick's first line."""
        plant, judge, recorder = self.plant, self.judge, self.recorder
        d = plant.data
        # The command the plant holds: the kernel writes the torques into ctrl and the
        # arm's reference into `arm` (the slide's servo acts on it in the plant's step).
        torque, arm_z, arm_v, _ = self._initial()
        d.ctrl[:4] = torque
        arm = np.array([arm_z, arm_v])
        views, sensed, command, recorded = plant.kernel_wiring()
        kernel = _native.TickKernel(
            [*views, arm],
            sensed,
            self.encoders.bank,
            self.encoders.predrawn_noise(self.n_max),
            [*command, (len(views), 0), (len(views), 1)],
            self.config.command_delay_samples,
            recorded,
            0,
            self.n_max,
            self.controller,
            final_phase=PHASES.index("done"),
            last_tick_ns=(self.n_max - 1) * self.period_ns,
            initial_command=[*torque.tolist(), arm_z, arm_v],  # what a refused first tick keeps
        )
        ctrl = d.ctrl
        advance = self._advance(lambda: (ctrl[:4], float(arm[0]), float(arm[1])))
        driver = Lockstep(advance, control_period_ns=self.period_ns, timing=self.faults.timing)

        def observe(t_ns: int) -> None:
            if t_ns > 0:
                judge.observe()

        driver.add_sensor("judge", observe, period_ns=self.period_ns)
        run = driver.run_kernel(kernel, advance, self.n_max * self.period_ns)
        for t_ns, error in kernel.refusals():
            self.faults.refused(t_ns, error)
        out = kernel.rows()
        n = len(out)
        # t, phase, the card's and the thumb's x and z, the command (4 torques, arm z, v), the readings.
        recorder.rows[:n] = out
        return run, PHASES[int(out[-1, 1])] if n else "approach"


def _cage_energy(config: ScoopTrial, finger: _native.FiveBarDigit, q_goal: np.ndarray, preload: float = 0.0) -> float:
    """E_cage (eq. 3) with the finger's vertical tip stiffness under its strike gains at
    its goal configuration: k_z = 1 / (J K^-1 J^T)_zz; with the finger's press on the
    flat card `preload` (m) counted when given (:func:`models.cage_energy`)."""
    if config.single_digit:
        return math.nan
    jac = finger.tip_jacobian(float(q_goal[2]), float(q_goal[3]))
    k = config.velocity_gain * config.strike_gains[0]
    if k <= 0:
        return math.nan
    compliance = jac @ jac.T / k
    stiffness = 1.0 / compliance[1, 1]
    return cage_energy(
        math.radians(config.alpha_deg), config.d, config.card_width, config.card_mass, stiffness, preload=preload
    )
