"""A native run releases the GIL while MuJoCo steps (``MjStepper`` as the loop's plant):
a Python thread that wakes every millisecond must wake many times during the run. The
run has two instants (its one Python task at t = 0 and at t = PERIOD) and 200 000 steps
between them; with the GIL held through the steps, the thread could wake only at the
run's edges, a few times (a C call holding the GIL for 4 s let it wake 11 times), so
the test fails if the step holds it."""

from __future__ import annotations

import threading
import time
from typing import Any

import mujoco

from regrasp.plants.physics import native_stepper
from regrasp.rtloop import Loop

TIMESTEP_NS = 100_000  # 0.1 ms: 200 000 steps in PERIOD, over 0.1 s of host time
PERIOD_NS = 20 * 1_000_000_000
XML = """
<mujoco>
  <option timestep="0.0001"/>
  <worldbody>
    <body name="link">
      <joint name="hinge" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.02" mass="0.5"/>
    </body>
  </worldbody>
</mujoco>
"""


def test_a_native_plant_steps_with_the_gil_released() -> None:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    stepper: Any = native_stepper(model, data, TIMESTEP_NS)  # a native plant, as Lockstep.run_kernel passes it
    loop = Loop("sim")
    loop.add_task("idle", period_ns=PERIOD_NS, callback=lambda t, p: None)
    wakes: list[int] = []
    stop = threading.Event()

    def wake_every_ms() -> None:
        while not stop.is_set():
            time.sleep(0.001)
            wakes.append(time.perf_counter_ns())

    thread = threading.Thread(target=wake_every_ms, daemon=True)
    thread.start()
    while not wakes:
        time.sleep(0.001)
    start = time.perf_counter_ns()
    loop.run(PERIOD_NS + 1, plant=stepper)  # instants 0 and PERIOD_NS
    end = time.perf_counter_ns()
    stop.set()
    thread.join()
    assert stepper.t_ns == PERIOD_NS and data.time > 0.99 * PERIOD_NS * 1e-9
    during = [w for w in wakes if start < w < end]
    assert end - start > 100_000_000, f"the run took {(end - start) * 1e-9:.3f} s: too short to tell"
    assert len(during) >= 20, f"{len(during)} wake-ups in {(end - start) * 1e-9:.3f} s of run"
