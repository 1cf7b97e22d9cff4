"""The lockstep driver: the order of plant, sensors and control at one instant, when a
command acts (against the closed form of a pushed mass under MuJoCo's semi-implicit
Euler), what the controller sees through a delayed encoder, stopping, the physics time
it counts, and the recorder."""

from __future__ import annotations

import time

import mujoco
import numpy as np
import pytest

from regrasp.experiments.lockstep import Lockstep, Recorder
from regrasp.plants import physics
from regrasp.sensors.encoders import Encoder

PERIOD_NS = 1_000_000
STEP_NS = 100_000  # 0.1 ms physics: ten steps per tick

MASS = """
<mujoco>
  <option timestep="0.0001" integrator="Euler" gravity="0 0 0"/>
  <worldbody>
    <body name="mass">
      <joint name="x" type="slide" axis="1 0 0"/>
      <geom type="sphere" size="0.01" mass="2" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator><motor joint="x"/></actuator>
</mujoco>
"""


def test_an_event_acts_once_after_the_plant_reached_its_instant_and_before_the_control() -> None:
    events: list[tuple[str, int]] = []
    driver = Lockstep(lambda _p, t: events.append(("advance", t)), control_period_ns=PERIOD_NS)
    driver.add_event("release", lambda: events.append(("release", -1)), 2 * PERIOD_NS)

    def control(k: int, t: int) -> bool:
        events.append(("control", t))
        return False

    driver.run(control, 5 * PERIOD_NS)
    assert [e for e in events if e[0] == "release"] == [("release", -1)]
    at = events.index(("release", -1))
    assert events[at - 1] == ("advance", 2 * PERIOD_NS) and events[at + 1] == ("control", 2 * PERIOD_NS)
    with pytest.raises(ValueError, match="at_ns must be an int >= 0, got -1"):
        driver.add_event("late", lambda: None, -1)


def test_one_instant_runs_the_plant_then_the_sensors_then_the_control() -> None:
    events: list[tuple[str, int, int]] = []

    def advance(t_prev: int, t: int) -> None:
        events.append(("advance", t_prev, t))

    driver = Lockstep(advance, control_period_ns=PERIOD_NS)
    driver.add_sensor("camera", lambda t: events.append(("camera", t, t)), period_ns=2 * PERIOD_NS)
    driver.add_sensor("imu", lambda t: events.append(("imu", t, t)), period_ns=PERIOD_NS, offset_ns=500_000)

    def control(k: int, t: int) -> bool:
        events.append(("control", k, t))
        return False

    run = driver.run(control, 3 * PERIOD_NS)
    assert run.ticks == 3 and run.stop == "duration" and run.end_ns == 3 * PERIOD_NS
    assert events == [
        ("advance", 0, 0),
        ("camera", 0, 0),
        ("control", 0, 0),
        ("advance", 0, 500_000),
        ("imu", 500_000, 500_000),
        ("advance", 500_000, 1_000_000),
        ("control", 1, 1_000_000),
        ("advance", 1_000_000, 1_500_000),
        ("imu", 1_500_000, 1_500_000),
        ("advance", 1_500_000, 2_000_000),
        ("camera", 2_000_000, 2_000_000),
        ("control", 2, 2_000_000),
        ("advance", 2_000_000, 2_500_000),
        ("imu", 2_500_000, 2_500_000),
    ]


def test_a_command_acts_from_its_tick_and_the_controller_sees_only_delayed_readings() -> None:
    model = mujoco.MjModel.from_xml_string(MASS)
    data = mujoco.MjData(model)
    steps = [0]
    latency_ticks = 2
    encoder = Encoder(1e-9, 1, latency_ns=latency_ticks * PERIOD_NS, capacity=latency_ticks + 2)
    forces = [1.0, -2.0, 0.5, 3.0, 0.0, -1.0, 2.0, 0.25]
    truth: list[float] = []
    seen: list[float] = []

    def advance(_t_prev: int, t: int) -> None:
        n = t // STEP_NS - steps[0]
        if n:
            physics.step(model, data, n)
            steps[0] += n

    def control(k: int, t: int) -> bool:
        truth.append(float(data.qpos[0]))
        seen.append(float(encoder.read(t, data.qpos[:1].copy())[0]))
        data.ctrl[0] = forces[k]
        return k + 1 == len(forces)

    run = Lockstep(advance, control_period_ns=PERIOD_NS).run(control, 100 * PERIOD_NS)
    assert run.ticks == len(forces) and run.stop == "finished"
    # Semi-implicit Euler under force F_j held over tick j's ten steps of h:
    # v_{n+1} = v_n + F h / m, x_{n+1} = x_n + h v_{n+1}.
    h, m = 1e-4, 2.0
    x = v = 0.0
    expected = []
    for f in forces:
        expected.append(x)
        for _ in range(10):
            v += f * h / m
            x += h * v
    np.testing.assert_allclose(truth, expected, rtol=0, atol=1e-15)
    # The controller saw the position of `latency_ticks` ticks before (the first one
    # before that), to the encoder's resolution.
    delayed = [truth[max(0, k - latency_ticks)] for k in range(len(forces))]
    np.testing.assert_allclose(seen, delayed, atol=0.5e-9)


def test_the_driver_counts_the_time_inside_physics() -> None:
    model = mujoco.MjModel.from_xml_string(MASS)
    data = mujoco.MjData(model)
    steps = [0]

    def advance(_t_prev: int, t: int) -> None:
        n = t // STEP_NS - steps[0]
        if n:
            physics.step(model, data, n)
            steps[0] += n

    def slow_control(k: int, t: int) -> bool:
        time.sleep(0.0005)  # not physics
        return False

    before = physics.physics_ns()
    start = time.perf_counter_ns()
    run = Lockstep(advance, control_period_ns=PERIOD_NS).run(slow_control, 50 * PERIOD_NS)
    wall = time.perf_counter_ns() - start
    assert steps[0] == 490 and run.ticks == 50
    assert run.physics_ns == physics.physics_ns() - before
    assert 0 < run.physics_ns < wall - 50 * 500_000  # the sleeps are not counted


def test_sensor_names_are_unique_and_need_one_rate() -> None:
    driver = Lockstep(lambda a, b: None, control_period_ns=PERIOD_NS)
    driver.add_sensor("camera", lambda t: None, rate_hz=30)
    with pytest.raises(ValueError, match="a task named 'camera' exists already"):
        driver.add_sensor("camera", lambda t: None, rate_hz=30)
    with pytest.raises(ValueError, match="a task named 'control' exists already"):
        driver.add_sensor("control", lambda t: None, rate_hz=30)
    with pytest.raises(ValueError, match="give exactly one of rate_hz and period_ns"):
        driver.add_sensor("imu", lambda t: None)
    with pytest.raises(ValueError, match="control_period_ns must be an int > 0, got 0"):
        Lockstep(lambda a, b: None, control_period_ns=0)


def test_the_recorder_gives_the_written_rows_per_series() -> None:
    rec = Recorder(("t", "q_0", "q_1", "phase"), 5)
    cols = rec.columns("q_0", 2)
    for k in range(3):
        rec.rows[k, rec.column("t")] = k * 1e-3
        rec.rows[k, cols] = (k, -k)
    rec.write(3, (9.0, 9.0, 9.0, 9.0))
    series = rec.series(3)
    assert list(series) == ["t", "q_0", "q_1", "phase"]
    np.testing.assert_array_equal(series["q_1"], [0.0, -1.0, -2.0])
    assert np.isnan(series["phase"]).all() and series["t"].flags["C_CONTIGUOUS"]
    assert rec.series(4)["phase"][3] == 9.0
    with pytest.raises(KeyError, match="no series named 'x'"):
        rec.column("x")
    with pytest.raises(ValueError, match="series names must be unique"):
        Recorder(("t", "t"), 2)
    with pytest.raises(ValueError, match="n must be in \\[0, 5\\], got 6"):
        rec.series(6)
