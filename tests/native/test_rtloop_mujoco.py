"""A MuJoCo plant stepped by the loop in lockstep: a pendulum under PD control at 1 kHz from
a 1 ms-late encoder, with a 700 Hz camera task in between. The lockstep run must equal,
bit for bit, a plain MuJoCo loop that applies the same law with the same delay and holds
each command for one millisecond (the oracle), and repeat itself exactly."""

from __future__ import annotations

import mujoco
import numpy as np

from regrasp.rtloop import DelayLine, Loop

MS = 1_000_000
DT_NS = 500_000  # the model's timestep, 0.5 ms
KP, KD = 4.0, 0.3

XML = """
<mujoco>
  <option timestep="0.0005" integrator="Euler" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="link">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0.01"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.02" mass="0.5" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator><motor joint="hinge" gear="1" ctrlrange="-5 5" ctrllimited="true"/></actuator>
</mujoco>
"""


def law(q: float, q_previous: float | None, dt_s: float) -> float:
    """PD towards q = 0 from encoder samples, the rate by finite difference."""
    dq = 0.0 if q_previous is None else (q - q_previous) / dt_s
    return -KP * q - KD * dq


def fresh() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    data.qpos[0] = 0.5
    mujoco.mj_forward(model, data)
    return model, data


def lockstep(duration_ns: int) -> tuple[np.ndarray, int, list[int]]:
    model, data = fresh()
    encoder = DelayLine(1 * MS, 1, 8, limit_ns=5 * MS)
    camera = DelayLine(30 * MS, 1, 64)
    loop = Loop("sim")
    steps = [0]

    def plant(t_prev: int, t: int) -> None:
        command = loop.command("control")
        data.ctrl[0] = 0.0 if command is None else command
        while (steps[0] + 1) * DT_NS <= t:  # the steps that end by t
            mujoco.mj_step(model, data)
            steps[0] += 1
        if t % MS == 0:
            encoder.push(t, [data.qpos[0]])
        if t % (10 * MS) == 0:
            camera.push(t, [data.qpos[0]])

    memory: dict[str, float | None] = {"q": None}

    def control(t: int, period_ns: int) -> float:
        sample = encoder.latest(t)  # raises StaleData past 5 ms without a sample
        if sample is None:
            return 0.0
        q = float(sample[1][0])
        u = law(q, memory["q"], period_ns * 1e-9)
        memory["q"] = q
        return u

    seen: list[int] = []
    loop.add_task("control", rate_hz=1000, budget_ns=MS, policy="fault", callback=control)
    loop.add_task("camera", rate_hz=700, callback=lambda t, p: seen.append(s[0]) if (s := camera.latest(t)) else None)
    result = loop.run(duration_ns, plant)
    assert result["stop"] == "duration"
    return np.concatenate([data.qpos, data.qvel]), loop.trace_hash, seen


def oracle_at(t_ns: int, delay_ms: int = 1) -> np.ndarray:
    """A plain MuJoCo loop: at each ms k the encoder samples q, the law acts on the sample
    of (k - delay_ms) ms, and its command is held for the two 0.5 ms steps up to
    (k + 1) ms; the state after the first t_ns / 0.5 ms steps."""
    model, data = fresh()
    samples: list[float] = []
    u, q_previous = 0.0, None
    steps_left = t_ns // DT_NS
    for k in range(t_ns // MS + 1):
        samples.append(float(data.qpos[0]))
        if k >= delay_ms:
            q = samples[k - delay_ms]
            u = law(q, q_previous, 1e-3)
            q_previous = q
        data.ctrl[0] = u
        for _ in range(min(MS // DT_NS, steps_left)):
            mujoco.mj_step(model, data)
            steps_left -= 1
    return np.concatenate([data.qpos, data.qvel])


def test_lockstep_mujoco_equals_a_plain_loop_bit_for_bit() -> None:
    state, trace_hash, seen = lockstep(400 * MS)
    # The loop's last instant is 399 ms: the plant stands at 399 ms (798 steps).
    expected = oracle_at(399 * MS)
    assert np.array_equal(state, expected), (state, expected)
    again, hash_again, seen_again = lockstep(400 * MS)
    assert np.array_equal(state, again) and trace_hash == hash_again and seen == seen_again
    # The camera task saw only frames at least 30 ms old, on their 10 ms grid.
    assert seen[0] == 0 and all(s % (10 * MS) == 0 for s in seen) and max(seen) == 360 * MS
    # PD control has pulled the pendulum in from 0.5 rad.
    assert abs(state[0]) < 0.25
    # The encoder's 1 ms latency matters: without it the plain loop ends elsewhere.
    assert not np.allclose(state, oracle_at(399 * MS, delay_ms=0), rtol=0, atol=1e-9)
