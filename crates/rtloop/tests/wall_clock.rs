//! The wall clock, kept short (tens of ms): absolute deadlines on CLOCK_MONOTONIC, measured
//! compute times and latencies, real-time requests granted or refused with a reason.

mod common;

use common::Recorder;
use regrasp_rtloop::{
    Grant, Loop, LoopConfig, Rate, RealtimeRequest, RtloopError, Stop, TaskSpec, WallClock, WallConfig, monotonic_ns,
    reference_loop,
};

const MS: u64 = 1_000_000;

/// Busy for `ns` of wall time per run, to be measured.
fn busy(ns: u64) -> impl FnMut(u64, u64) -> regrasp_rtloop::TaskOutcome {
    move |_, _| {
        let end = monotonic_ns() + ns;
        while monotonic_ns() < end {}
        regrasp_rtloop::TaskOutcome::Continue
    }
}

#[test]
fn a_wall_clock_run_keeps_to_its_deadlines_and_measures_compute() {
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000).unwrap()).budget_ns(100_000)).unwrap();
    let mut task = Recorder::new().reporting(busy(200_000));
    let mut clock = WallClock::new(WallConfig { spin_ns: 20_000, ..WallConfig::default() });
    let t0 = monotonic_ns();
    let s = lp.run(&mut clock, 50 * MS, &mut (), &mut [&mut task]).unwrap();
    let took = monotonic_ns() - t0;
    assert_eq!(s.stop, Stop::Duration);
    // It ends after the last release (49 ms) and not long after the window.
    assert!(took >= 49 * MS, "{took}");
    let st = lp.stats(0).unwrap();
    assert_eq!(st.runs + st.missed_releases, 50);
    // 200 us of busy work measured against a 100 us budget: every run overruns.
    assert!(st.compute.min() >= 200_000, "{}", st.compute.min());
    assert_eq!(st.overruns, st.runs);
    // Releases are on the ms grid of loop time, however late the wake-up.
    assert!(task.times().iter().all(|t| t % MS == 0));
    assert_eq!(lp.wakeup().count(), s.instants);
    // A run is for the latest release at or before its start, so it starts within a period.
    assert!(st.latency.max() < MS, "latency {}", st.latency.max());
}

#[test]
fn refused_real_time_settings_are_reported_or_fail_when_strict() {
    let request = RealtimeRequest { fifo_priority: Some(1000), cpu: None, lock_memory: false };
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000).unwrap())).unwrap();
    let mut task = Recorder::new();
    let mut clock = WallClock::new(WallConfig { realtime: request.clone(), ..WallConfig::default() });
    lp.run(&mut clock, 3 * MS, &mut (), &mut [&mut task]).unwrap();
    assert_eq!(clock.realtime_status().fifo, Grant::Refused { errno: libc_einval() });
    assert_eq!(clock.realtime_status().affinity, Grant::NotRequested);

    let mut strict = WallClock::new(WallConfig { realtime: request, strict: true, ..WallConfig::default() });
    let e = lp.run(&mut strict, 3 * MS, &mut (), &mut [&mut task]).unwrap_err();
    assert_eq!(e, RtloopError::RealtimeRefused { what: "SCHED_FIFO", errno: libc_einval() });
    assert!(e.to_string().starts_with("SCHED_FIFO was refused: Invalid argument"), "{e}");
}

fn libc_einval() -> i32 {
    22
}

#[test]
fn the_reference_loop_wakes_at_each_deadline() {
    let mut latencies = vec![u64::MAX; 20];
    let t0 = monotonic_ns();
    let (wakeups, _) = reference_loop(MS, &mut latencies, &RealtimeRequest::default()).unwrap();
    assert!(monotonic_ns() - t0 >= 19 * MS);
    assert!(wakeups > 0 && wakeups <= 20);
    assert!(latencies[wakeups..].iter().all(|&l| l == u64::MAX));
    assert!(reference_loop(0, &mut latencies, &RealtimeRequest::default()).is_err());
}
