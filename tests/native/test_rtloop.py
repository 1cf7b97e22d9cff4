"""regrasp.rtloop in sim mode: exact multi-rate schedules (checked against exact fractions),
order at equal instants, the plant stepped before the tasks, every overrun policy and the
stale-data watchdog by fault injection, statistics against numpy, and bit-identical
traces (hashes recomputed here with FNV-1a) over runs and under load."""

from __future__ import annotations

import math
import threading
from fractions import Fraction

import numpy as np
import pytest

from regrasp import RegraspError
from regrasp.rtloop import DelayLine, Loop, LoopFaulted, StaleData, StopLoop, TaskFault

MS = 1_000_000
S = 1_000_000_000


def releases(rate_hz: float, offset_ns: int, end_ns: int) -> list[int]:
    """offset + floor(k * 1e9 / f) for k = 0, 1, ... below end, in exact arithmetic."""
    period = Fraction(S) / Fraction(str(rate_hz))
    out, k = [], 0
    while (t := offset_ns + math.floor(k * period)) < end_ns:
        out.append(t)
        k += 1
    return out


class Log:
    """Records each call as (t, period) and returns t as the command."""

    def __init__(self) -> None:
        self.calls: list[tuple[int, int]] = []

    def __call__(self, t_ns: int, period_ns: int) -> int:
        self.calls.append((t_ns, period_ns))
        return t_ns

    @property
    def times(self) -> list[int]:
        return [t for t, _ in self.calls]


def test_multi_rate_instants_are_exact_over_one_second() -> None:
    loop = Loop()
    logs = {name: Log() for name in ("control", "vision", "camera", "planner")}
    loop.add_task("control", rate_hz=1000, callback=logs["control"])
    loop.add_task("vision", rate_hz=700, callback=logs["vision"])
    loop.add_task("camera", rate_hz=30, callback=logs["camera"])
    loop.add_task("planner", rate_hz=12.5, offset_ns=30 * MS, callback=logs["planner"])
    steps: list[tuple[int, int]] = []
    result = loop.run(S, lambda a, b: steps.append((a, b)))
    assert result["stop"] == "duration" and result["end_ns"] == S

    assert len(logs["vision"].calls) == 700
    assert logs["vision"].times == releases(700, 0, S)
    assert logs["control"].times == releases(1000, 0, S)
    assert logs["camera"].times == releases(30, 0, S)
    assert logs["planner"].times == [30 * MS + k * 80 * MS for k in range(13)]
    # period_ns: exact integer intervals summing to the elapsed schedule.
    periods = [p for _, p in logs["vision"].calls[1:]]
    assert set(periods) == {1_428_571, 1_428_572}
    assert sum(periods) == logs["vision"].times[-1]
    assert logs["camera"].calls[0][1] == round(S / 30)

    instants = sorted(set().union(*(log.times for log in logs.values())))
    assert steps == [(instants[0], instants[0])] + list(zip(instants, instants[1:]))
    stats = loop.stats()
    assert stats["tasks"]["vision"]["runs"] == 700
    assert stats["instants"] == len(instants)


def test_plant_runs_before_the_tasks_and_order_is_by_order_then_insertion() -> None:
    loop = Loop()
    events: list[tuple[str, int]] = []
    for name, order, rate in (("a", 5, 1000), ("b", -1, 500), ("c", 5, 1000), ("d", 0, 1000)):
        loop.add_task(name, rate_hz=rate, order=order, callback=lambda t, p, n=name: events.append((n, t)))
    loop.run(2 * MS, lambda a, b: events.append(("plant", b)))
    assert events == [
        ("plant", 0),
        ("b", 0),
        ("d", 0),
        ("a", 0),
        ("c", 0),
        ("plant", MS),
        ("d", MS),
        ("a", MS),
        ("c", MS),
    ]


def test_commands_are_readable_from_the_plant_while_running() -> None:
    loop = Loop()
    loop.add_task("control", rate_hz=1000, callback=lambda t, p: {"torque": t * 1e-9})
    seen: list[object] = []
    loop.run(3 * MS, lambda a, b: seen.append(loop.command("control")))
    assert seen == [None, {"torque": 0.0}, {"torque": 0.001}]
    with pytest.raises(KeyError, match="no task named 'x'"):
        loop.command("x")


def overrun_at(runs: range, ns: int = 800_000):
    return lambda n, t: ns if n in runs else 0


def test_record_counts_overruns_and_applies_commands() -> None:
    loop = Loop()
    loop.add_task("c", rate_hz=1000, budget_ns=500_000, callback=Log(), virtual_compute_ns=overrun_at(range(10, 15)))
    loop.run(100 * MS)
    st = loop.stats()["tasks"]["c"]
    assert (st["runs"], st["overruns"], st["held"], st["late_wakeups"]) == (100, 5, 0, 0)
    assert st["compute_ns"]["max"] == 800_000
    assert loop.command("c") == 99 * MS


def test_hold_keeps_the_last_command_through_overruns() -> None:
    loop = Loop()
    loop.add_task(
        "c",
        rate_hz=1000,
        budget_ns=500_000,
        policy="hold",
        callback=Log(),
        virtual_compute_ns=overrun_at(range(10, 15)),
    )
    seen: list[object] = []
    loop.run(16 * MS, lambda a, b: seen.append(loop.command("c")))
    # At instants 11..15 ms the plant still sees the command of 9 ms.
    assert seen[11:16] == [9 * MS] * 5
    assert seen[10] == 9 * MS and loop.command("c") == 15 * MS
    assert loop.stats()["tasks"]["c"]["held"] == 5


def test_skip_skips_the_next_release() -> None:
    log = Log()
    loop = Loop()
    loop.add_task(
        "c", rate_hz=1000, budget_ns=500_000, policy="skip", callback=log, virtual_compute_ns=overrun_at(range(10, 11))
    )
    loop.run(20 * MS)
    assert 11 * MS not in log.times
    assert dict(log.calls)[12 * MS] == 2 * MS  # period_ns spans the skipped release
    st = loop.stats()["tasks"]["c"]
    assert (st["runs"], st["skipped"], st["overruns"]) == (19, 1, 1)


@pytest.mark.parametrize("limit", [20, 3])
def test_fault_after_n_consecutive_overruns(limit: int) -> None:
    loop = Loop()
    loop.add_task(
        "c",
        rate_hz=1000,
        budget_ns=500_000,
        policy="fault",
        max_consecutive_overruns=limit,
        callback=Log(),
        virtual_compute_ns=overrun_at(range(100, 10**9)),
    )
    faults: list[dict] = []
    result = loop.run(S, on_fault=faults.append)
    t_fault = (100 + limit - 1) * MS
    assert result["stop"] == "fault" and result["task"] == "c"
    assert result["fault"] == faults[0] == loop.fault
    assert faults[0]["kind"] == "overruns" and faults[0]["t_ns"] == t_fault
    assert (faults[0]["count"], faults[0]["limit"]) == (limit, limit)
    assert loop.command("c") == 99 * MS  # every overrun held the last good command
    st = loop.stats()["tasks"]["c"]
    assert (st["overruns"], st["held"], st["faults"]) == (limit, limit, 1)
    with pytest.raises(LoopFaulted, match=f"safe stop\\) at t = {t_fault} ns"):
        loop.run(MS)


def test_overruns_every_other_run_never_fault() -> None:
    loop = Loop()
    loop.add_task(
        "c",
        rate_hz=1000,
        budget_ns=500_000,
        policy="fault",
        max_consecutive_overruns=2,
        callback=Log(),
        virtual_compute_ns=lambda n, t: 800_000 * (n % 2),
    )
    assert loop.run(100 * MS)["stop"] == "duration"
    assert loop.stats()["tasks"]["c"]["max_consecutive_overruns"] == 1


def test_a_missed_period_is_a_late_wake_up_not_an_overrun() -> None:
    loop = Loop()
    slow, after = Log(), Log()
    loop.add_task("slow", rate_hz=1000, callback=slow, virtual_compute_ns=overrun_at(range(10, 11), 2_500_000))
    loop.add_task("after", rate_hz=1000, budget_ns=500_000, order=1, callback=after)
    loop.run(20 * MS)
    st = loop.stats()["tasks"]["after"]
    assert (st["overruns"], st["late_wakeups"], st["missed_releases"]) == (0, 1, 2)
    assert st["latency_ns"]["max"] == 500_000
    assert dict(after.calls)[12 * MS] == 3 * MS
    assert 11 * MS not in after.times


def test_stale_camera_data_makes_a_safe_stop() -> None:
    camera = DelayLine(20 * MS, 2, 8, limit_ns=100 * MS)
    frames = releases(30, 0, S)

    def plant(t_prev: int, t: int) -> None:
        for ts in frames:
            # The camera drops out after 0.5 s.
            if (t_prev < ts <= t or ts == t == 0) and ts <= 500 * MS:
                camera.push(ts, [ts * 1e-9, 1.0])

    seen: list[int] = []

    def control(t: int, period: int) -> None:
        sample = camera.latest(t)
        if sample is not None:
            seen.append(sample[0])

    loop = Loop()
    loop.add_task("control", rate_hz=1000, callback=control)
    result = loop.run(S, plant)
    assert result["stop"] == "fault"
    fault = result["fault"]
    assert fault is not None and fault["t_ns"] == 601 * MS and fault["kind"] == "task"
    assert "StaleData" in fault["message"] and "nothing fresh for 101000000 ns" in fault["message"]
    assert seen[0] == 0 and max(seen) == 500 * MS


def test_a_watchdog_task_checks_a_channel() -> None:
    line = DelayLine(0, 1, 4, limit_ns=5 * MS)
    loop = Loop()
    loop.add_watchdog("imu_watchdog", line, rate_hz=1000)
    loop.add_task("control", rate_hz=1000, callback=Log())
    result = loop.run(S, lambda a, b: line.push(b, [1.0]) if b < 10 * MS else None)
    assert result["fault"] is not None and result["fault"]["t_ns"] == 15 * MS
    assert result["task"] == "imu_watchdog"


def test_stop_loop_and_task_fault_from_callbacks() -> None:
    def stop_at_5(t: int, p: int) -> None:
        if t == 5 * MS:
            raise StopLoop

    loop = Loop()
    loop.add_task("a", rate_hz=1000, callback=stop_at_5)
    result = loop.run(S)
    assert result["stop"] == "finished" and result["task"] == "a" and loop.now_ns == 5 * MS

    def fault_at_2(t: int, p: int) -> None:
        if t == 2 * MS:
            raise TaskFault("gripper lost the object")

    loop = Loop()
    loop.add_task("a", rate_hz=1000, callback=fault_at_2)
    result = loop.run(S)
    assert result["fault"] is not None
    assert result["fault"]["message"] == "fault at t = 2000000 ns: task 'a' raised TaskFault: gripper lost the object"


def test_other_exceptions_make_a_safe_stop_and_propagate() -> None:
    def broken(t: int, p: int) -> None:
        if t == 3 * MS:
            raise ZeroDivisionError("bug")

    stopped: list[dict] = []
    loop = Loop()
    loop.add_task("a", rate_hz=1000, callback=broken)
    with pytest.raises(ZeroDivisionError, match="bug"):
        loop.run(S, on_fault=stopped.append)
    assert stopped and stopped[0]["t_ns"] == 3 * MS
    with pytest.raises(LoopFaulted):
        loop.run(MS)


def test_calling_the_loop_from_its_own_callback_is_refused_clearly() -> None:
    loop = Loop()
    loop.add_task("a", rate_hz=1000, callback=lambda t, p: loop.stats())
    with pytest.raises(RuntimeError, match="stats\\(\\) cannot be called while run\\(\\) is in progress"):
        loop.run(MS)


def test_statistics_match_numpy_on_the_injected_compute_times() -> None:
    rng = np.random.default_rng(7)
    compute = rng.integers(1_000, 900_000, size=5_000)
    loop = Loop()
    loop.add_task("c", rate_hz=1000, budget_ns=600_000, callback=Log(), virtual_compute_ns=lambda n, t: int(compute[n]))
    loop.run(5 * S)
    st = loop.stats()["tasks"]["c"]
    d = st["compute_ns"]
    assert d["count"] == 5_000 and d["max"] == compute.max() and d["min"] == compute.min()
    assert d["mean"] == pytest.approx(compute.mean(), rel=1e-12)
    for key, q in (("p50", 50), ("p99", 99), ("p999", 99.9)):
        exact = np.percentile(compute, q, method="inverted_cdf")
        assert exact <= d[key] <= exact * 1.001, key
    assert st["overruns"] == int((compute > 600_000).sum())
    assert int(d["hist_count"].sum()) == 5_000
    assert np.all(d["hist_lo_ns"] <= d["hist_hi_ns"]) and np.all(np.diff(d["hist_lo_ns"].astype(np.int64)) > 0)
    # Bucket by bucket, the counts are those of the values in [lo, hi].
    for lo, hi, n in list(zip(d["hist_lo_ns"], d["hist_hi_ns"], d["hist_count"]))[::97]:
        assert n == ((compute >= lo) & (compute <= hi)).sum()


def fnv1a64(data: bytes) -> int:
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def injected_schedule(seed: int) -> Loop:
    rng = np.random.default_rng(seed)
    table = rng.integers(0, 900_000, size=(4, 3000))
    loop = Loop(trace_capacity=20_000)
    specs = [
        ("control", 1000, "fault", 600_000),
        ("vision", 700, "skip", 400_000),
        ("camera", 30, "hold", 300_000),
        ("planner", 12.5, "record", None),
    ]
    for i, (name, rate, policy, budget) in enumerate(specs):
        loop.add_task(
            name,
            rate_hz=rate,
            budget_ns=budget,
            policy=policy,
            max_consecutive_overruns=1000,
            callback=Log(),
            virtual_compute_ns=lambda n, t, i=i: int(table[i, n % 3000]),
        )
    loop.run(2 * S, lambda a, b: None)
    return loop


def test_same_schedule_same_trace_hash_over_runs_and_under_load() -> None:
    reference = injected_schedule(42)
    ref_hash = reference.stats()["trace_hash"]
    trace = reference.trace()
    words = np.stack(
        [
            trace["kind"].astype(np.uint64)
            | trace["flags"].astype(np.uint64) << np.uint64(8)
            | trace["task"].astype(np.uint64) << np.uint64(16)
            | trace["missed"].astype(np.uint64) << np.uint64(32),
            trace["release_ns"],
            trace["start_ns"],
            trace["compute_ns"],
        ],
        axis=1,
    ).astype("<u8")
    assert len(words) == reference.stats()["trace_events"]
    assert fnv1a64(words.tobytes()) == ref_hash
    assert (trace["flags"] != 0).any() and (trace["kind"] == 1).any()

    stop = threading.Event()

    def load() -> None:
        a = np.random.default_rng(0).random((200, 200))
        while not stop.is_set():
            a = a @ a.T
            a /= np.abs(a).max()

    threads = [threading.Thread(target=load) for _ in range(2)]
    for th in threads:
        th.start()
    try:
        hashes = [injected_schedule(42).trace_hash for _ in range(3)]
    finally:
        stop.set()
        for th in threads:
            th.join()
    assert hashes == [ref_hash] * 3
    assert injected_schedule(43).trace_hash != ref_hash


def test_delay_line_visibility_and_bad_input() -> None:
    line = DelayLine(5, 3, 4)
    assert line.latest(100) is None and len(line) == 0
    line.push(10, np.array([1.0, 2.0, 3.0]))
    line.push(20, (4.0, 5.0, 6.0))
    assert line.latest(14) is None
    t, v = line.latest(15)  # type: ignore[misc]
    assert t == 10 and v.dtype == np.float64 and v.tolist() == [1.0, 2.0, 3.0]
    assert line.latest(25)[0] == 20  # type: ignore[index]
    with pytest.raises(ValueError, match=r"values\[1\] must be finite, got NaN"):
        line.push(30, [0.0, math.nan, 0.0])
    with pytest.raises(ValueError, match=r"values must have shape \(3,\), got \(2,\)"):
        line.push(30, [0.0, 1.0])
    with pytest.raises(ValueError, match="t_sample_ns must not decrease: got 19 ns after 20 ns"):
        line.push(19, [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match=r"values must have shape \(3,\), got \[1, 3\]"):
        line.push(30, np.zeros((1, 3)))
    with pytest.raises(TypeError, match="got a str"):
        line.push(30, "abc")
    with pytest.raises(ValueError, match="limit_ns must be greater than latency_ns"):
        DelayLine(10, 1, 4, limit_ns=10)
    with pytest.raises(ValueError, match="capacity must be > 0"):
        DelayLine(0, 1, 0)
    short = DelayLine(100, 1, 2)
    short.push(0, [0.0])
    short.push(10, [0.0])
    with pytest.raises(ValueError, match="delay line overflow: capacity 2"):
        short.push(20, [0.0])
    stale = DelayLine(0, 1, 2, limit_ns=10)
    with pytest.raises(StaleData, match="nothing fresh for 11 ns"):
        stale.check(11)
    assert issubclass(StaleData, TaskFault) and issubclass(TaskFault, RegraspError)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"rate_hz": 1000, "period_ns": 1_000_000}, ValueError, "exactly one of rate_hz and period_ns"),
        ({}, ValueError, "exactly one of rate_hz and period_ns"),
        ({"rate_hz": 1 / 3}, ValueError, "rate_hz must be a whole number of micro-hertz"),
        ({"rate_hz": math.nan}, ValueError, "rate_hz must be finite"),
        ({"rate_hz": -5}, ValueError, "rate_hz must be finite and in"),
        ({"period_ns": 0}, ValueError, "period_ns must be >= 1, got 0"),
        ({"period_ns": -1}, ValueError, "period_ns must be >= 0 ns, got -1"),
        ({"period_ns": 1.5}, TypeError, "period_ns must be an int"),
        (
            {"rate_hz": 1000, "policy": "drop"},
            ValueError,
            "config field policy: unknown variant `drop`, expected one of `record`, `hold`, `skip`, `fault`",
        ),
        ({"rate_hz": 1000, "policy": "hold"}, ValueError, "budget_ns must be set for an overrun policy"),
        ({"rate_hz": 1000, "budget_ns": 0}, ValueError, "budget_ns must be > 0, got 0"),
        ({"rate_hz": 1000, "virtual_compute_ns": "x"}, TypeError, "virtual_compute_ns of task 't'"),
        ({"rate_hz": 1000, "max_consecutive_overruns": 0}, ValueError, "max_consecutive_overruns must be >= 1"),
    ],
)
def test_bad_task_specs_are_clear_errors(kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        Loop().add_task("t", callback=Log(), **kwargs)


def test_bad_loop_arguments_are_clear_errors() -> None:
    with pytest.raises(ValueError, match="mode must be 'sim' or 'wall', got 'real'"):
        Loop("real")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="fifo_priority apply to mode='wall' only"):
        Loop("sim", fifo_priority=10)
    loop = Loop(max_tasks=1)
    loop.add_task("a", rate_hz=1, callback=Log())
    with pytest.raises(ValueError, match="a task of that name exists already: task 0; task names must be unique"):
        loop.add_task("a", rate_hz=1, callback=Log())
    with pytest.raises(ValueError, match="the loop was built for at most 1"):
        loop.add_task("b", rate_hz=1, callback=Log())
    with pytest.raises(ValueError, match="duration_ns must be >= 0 ns, got -3"):
        loop.run(-3)
    with pytest.raises(TypeError, match="callback of task 'c' must be callable"):
        Loop().add_task("c", rate_hz=1, callback=42)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="virtual compute time, which only a simulated clock"):
        Loop("wall").add_task("v", rate_hz=1000, callback=Log(), virtual_compute_ns=10)
