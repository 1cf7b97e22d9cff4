"""Fault injection, piece by piece: the ``[faults]`` table refused by field, the camera
and encoder wrappers against hand-made frames and readings, the lockstep loop's control
budget under each overrun policy (the plant receives exactly the commands the policy
lets through; 20 overruns in a row make the safe stop, libfranka's rule), and no
``[faults]``: nothing wrapped, config.json as before."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from regrasp.core.config_errors import ConfigError
from regrasp.core.control_timing import ControlTiming
from regrasp.experiments.fault_session import FaultSession
from regrasp.experiments.lockstep import Lockstep
from regrasp.experiments.registry import get
from regrasp.faults.sensors import FaultyCamera, FaultyEncoder
from regrasp.faults.spec import CameraFault, EncoderFault, Faults, TimingFault
from regrasp.faults.timing import TickTiming

MS = 1_000_000


def test_the_faults_table_is_read_from_every_experiments_config(tmp_path: Path) -> None:
    path = tmp_path / "faults.toml"
    path.write_text('[[faults.encoders]]\nkind = "stuck"\nchannel = 1\nstart = 0.05\nduration = 0.01\n')
    for name in ("inhand", "throwcatch", "scoop"):
        config, _ = get(name).load_config(path)
        assert config.faults.encoders == (EncoderFault(kind="stuck", channel=1, start=0.05, duration=0.01),)
        assert "faults" in get(name).store_config(config)
    path.write_text('[[faults.camera]]\nkind = "blur"\nstart = 0.05\nduration = 0.01\n')
    with pytest.raises(ConfigError, match=r"faults\.camera\[0\]\.kind = 'blur'"):
        get("inhand").load_config(path)
    path.write_text('[[faults.camera]]\nkind = "nan"\nstart = 0.05\nduration = 0.01\n')
    with pytest.raises(ConfigError, match="the scoop has no camera"):
        get("scoop").load_config(path)
    path.write_text("[faults.timing]\ncompute = 0.001\nstart = 0.0\nduration = -1.0\n")
    with pytest.raises(ConfigError, match=r"faults\.timing\.duration"):
        get("inhand").load_config(path)


def test_no_faults_leaves_config_json_as_it_was() -> None:
    for name in ("inhand", "throwcatch", "scoop"):
        experiment = get(name)
        config, _ = experiment.load_config(None)
        stored = experiment.store_config(config)
        assert "faults" not in stored
        assert "faults" not in stored.get("trial", {})


def test_a_span_holds_its_start_and_not_its_end() -> None:
    span = CameraFault(kind="drop", start=0.010, duration=0.005)
    assert [span.contains(t) for t in (9_999_999, 10_000_000, 14_999_999, 15_000_000)] == [False, True, True, False]


class _Frames:
    """A camera whose newest frame at ``t`` is the one exposed at the last whole ms."""

    def latest(self, t_ns: int) -> tuple[int, np.ndarray]:
        exposed = (t_ns // MS) * MS
        return exposed, np.array([exposed / MS, 0.0, 1.0])


def test_the_camera_wrapper_drops_freezes_and_nans_the_frames_exposed_in_its_span() -> None:
    def seen(kind: str) -> list[tuple[int, list[float]]]:
        camera = FaultyCamera(_Frames(), [CameraFault(kind=kind, start=0.003, duration=0.002)])  # type: ignore[arg-type]
        out = []
        for k in range(7):
            frame = camera.latest(k * MS)
            assert frame is not None
            out.append((frame[0] // MS, frame[1].tolist()))
        assert camera.frames_faulted == 2
        return out

    good = [(k, [float(k), 0.0, 1.0]) for k in range(7)]
    assert seen("drop") == [*good[:3], good[2], good[2], *good[5:]]
    assert seen("freeze") == [*good[:3], (3, good[2][1]), (4, good[2][1]), *good[5:]]
    nan = seen("nan")
    assert nan[:3] == good[:3] and nan[5:] == good[5:]
    assert [t for t, _ in nan[3:5]] == [3, 4] and np.isnan([v for _, v in nan[3:5]]).all()


class _Counts:
    def read(self, t_ns: int, true_values: np.ndarray) -> np.ndarray:
        return np.asarray(true_values, dtype=float).copy()


def test_the_encoder_wrapper_spikes_and_sticks_one_channel_in_its_span() -> None:
    faults = [
        EncoderFault(kind="spike", channel=1, offset=0.5, start=0.002, duration=0.001),
        EncoderFault(kind="stuck", channel=0, start=0.003, duration=0.002),
    ]
    encoder = FaultyEncoder(_Counts(), faults)  # type: ignore[arg-type]
    readings = [encoder.read(k * MS, np.array([k * 0.1, -k * 0.1])).tolist() for k in range(7)]
    expected = [[k * 0.1, -k * 0.1] for k in range(7)]
    expected[2][1] += 0.5
    expected[3][0] = expected[4][0] = 0.3  # stuck at its first reading in the span
    np.testing.assert_allclose(readings, expected, rtol=0, atol=1e-15)
    assert encoder.readings_faulted == 3
    wide = FaultyEncoder(_Counts(), [EncoderFault(kind="spike", channel=5, start=0.0, duration=1.0)])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"faults\.encoders\[0\]\.channel must be < 2"):
        wide.read(0, np.zeros(2))


def _run_with_timing(
    policy: str, *, start: float, duration: float, ticks: int = 60, delay_ticks: int = 0, timed: bool = True
) -> tuple[list[int], object]:
    """A plant that records, at each physics step, the command it holds: the command of
    tick k is k, through a bus delay of ``delay_ticks``. Ticks in the span compute for
    0.9 ms against a 0.8 ms budget (``timed=False``: the driver without timing)."""
    timing = TickTiming.of(
        ControlTiming(compute=0.0),
        MS,
        TimingFault(compute=0.0009, budget=0.0008, policy=policy, start=start, duration=duration),  # type: ignore[arg-type]
    )
    held: list[int] = [-1]
    applied: list[int] = []

    def advance(t_prev: int, t_ns: int) -> None:
        if t_ns > t_prev:
            applied.append(held[0])

    driver = Lockstep(advance, control_period_ns=MS, timing=timing if timed else None)
    actuate = driver.actuator(lambda k: held.__setitem__(0, k), delay_ticks=delay_ticks)

    def control(k: int, t_ns: int) -> bool:
        actuate(k)
        return False

    run = driver.run(control, ticks * MS)
    return applied, run


def test_overrunning_ticks_follow_the_policy_and_20_in_a_row_make_the_safe_stop() -> None:
    # record: every command acts in the period after its tick.
    applied, run = _run_with_timing("record", start=0.010, duration=0.005)
    assert applied == list(range(59)) and run.overruns == 5 and run.held == 0  # type: ignore[attr-defined]
    # hold: the five late commands (ticks 10..14) never act; tick 9's acts meanwhile.
    applied, run = _run_with_timing("hold", start=0.010, duration=0.005)
    assert applied == [*range(10), 9, 9, 9, 9, 9, *range(15, 59)]
    assert run.overruns == 5 and run.held == 5 and run.stop == "duration"  # type: ignore[attr-defined]
    # fault: 19 overruns in a row are held, the 20th stops the loop (libfranka's rule).
    applied, run = _run_with_timing("fault", start=0.010, duration=0.030)
    assert run.stop == "fault" and run.overruns == 20  # type: ignore[attr-defined]
    assert applied == [*range(10), *[9] * 19]
    # 19 in a row do not.
    applied, run = _run_with_timing("fault", start=0.010, duration=0.019)
    assert run.stop == "duration" and run.overruns == 19  # type: ignore[attr-defined]


def test_without_timing_the_writer_is_the_trials_own() -> None:
    def write(*_: object) -> None:
        return None

    assert Lockstep(lambda a, b: None, control_period_ns=MS).actuator(write) is write


def test_without_a_fault_the_session_wraps_nothing_and_keeps_the_default_timing() -> None:
    session = FaultSession(Faults(), MS, ControlTiming(compute=2e-6))
    sensor = object()
    assert session.camera(sensor) is sensor and session.encoders(sensor) is sensor
    timing = session.timing
    assert (timing.budget_ns, timing.policy, timing.max_consecutive_overruns) == (MS, "fault", 20)
    assert timing.virtual_compute == 2000 and timing.compute_ns(0, 0) == 2000


def test_a_timing_fault_overrides_the_default_in_its_span_only() -> None:
    fault = TimingFault(compute=0.003, budget=0.0005, policy="hold", start=0.010, duration=0.005)
    timing = FaultSession(Faults(timing=fault), MS, ControlTiming(compute=2e-6)).timing
    assert (timing.budget_ns, timing.policy) == (500_000, "hold")
    assert [timing.compute_ns(0, t * MS) for t in (9, 10, 14, 15)] == [2000, 3_000_000, 3_000_000, 2000]


def test_the_command_of_the_tick_that_ends_the_run_is_written_unless_it_was_late() -> None:
    """A run the control ends (control returns True) still sends that tick's command, as
    the trial's own writer would have; a late one is held."""
    for compute, expected in ((0.0, 4), (0.002, -1)):
        held = [-1]
        timing = TickTiming.of(ControlTiming(compute=compute), MS)
        driver = Lockstep(lambda a, b: None, control_period_ns=MS, timing=timing)
        actuate = driver.actuator(lambda k, held=held: held.__setitem__(0, k))

        def control(k: int, _t_ns: int, actuate: Callable[[int], None] = actuate) -> bool:
            actuate(k)
            return k == 4

        run = driver.run(control, 10 * MS)
        assert run.ticks == 5 and held[0] == expected


def test_with_a_command_delay_an_overrun_holds_the_previous_command_not_the_late_one() -> None:
    """The bus delay comes after the loop's publication: with a delay of one period the
    command of tick k acts over tick k + 1's period; the late commands of ticks 10..14
    never act, tick 9's acts instead (one period later than each of them would have)."""
    applied, _ = _run_with_timing("hold", start=0.010, duration=0.005, ticks=30, delay_ticks=1)
    # applied[i] is what the plant held over [i, i + 1) ms: nothing before the first command.
    assert applied == [-1, *range(10), 9, 9, 9, 9, 9, *range(15, 28)]
    # Without timing the same delay line: every command one period late.
    applied, _ = _run_with_timing("hold", start=0.010, duration=0.005, ticks=30, delay_ticks=1, timed=False)
    assert applied == [-1, *range(28)]
