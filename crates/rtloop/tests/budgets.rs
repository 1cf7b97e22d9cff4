//! Each overrun policy, the N-consecutive fault, late wake-ups and the stale-data watchdog,
//! driven by deterministic fault injection (virtual compute times on the simulated clock).

mod common;

use std::cell::RefCell;
use std::rc::Rc;

use common::{PlantLog, Recorder};
use regrasp_rtloop::{
    DelayLine, FaultCause, Loop, LoopConfig, NS_PER_S, OverrunPolicy, Period, Plant, Rate, RtloopError, SimClock, Stop,
    Task, TaskOutcome, TaskSpec, Verdict, WallClock, WallConfig,
};

const MS: u64 = 1_000_000;
const US: u64 = 1_000;

fn control(policy: OverrunPolicy) -> TaskSpec {
    TaskSpec::new("control", Rate::from_hz(1000).unwrap()).budget_ns(500 * US).policy(policy)
}

/// 800 us of compute (over the 500 us budget, within the 1 ms period) for runs in `range`.
fn overrunning(range: std::ops::Range<u64>) -> Recorder {
    Recorder::new().computing(move |n, _| range.contains(&n).then_some(800 * US))
}

fn run_one(spec: TaskSpec, task: &mut Recorder, duration: u64) -> (Loop, Stop) {
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(spec).unwrap();
    let s = lp.run(&mut SimClock::new(), duration, &mut (), &mut [task]).unwrap();
    (lp, s.stop)
}

#[test]
fn record_counts_overruns_and_applies_the_output() {
    let mut task = overrunning(10..15);
    let (lp, stop) = run_one(control(OverrunPolicy::Record), &mut task, 100 * MS);
    assert_eq!(stop, Stop::Duration);
    let st = lp.stats(0).unwrap();
    assert_eq!((st.runs, st.overruns, st.held, st.skipped, st.late_wakeups), (100, 5, 0, 0, 0));
    assert_eq!(st.max_consecutive_overruns, 5);
    assert!(task.verdicts.iter().all(|v| *v == Verdict::Apply));
    assert_eq!(st.compute.max(), 800 * US);
    assert_eq!(st.compute.count(), 100);
    assert_eq!(st.latency.max(), 0, "800 us of compute within a 1 ms period delays nothing");
}

#[test]
fn hold_last_drops_the_late_output_and_keeps_the_previous_command() {
    let mut task = overrunning(10..15);
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(control(OverrunPolicy::HoldLast)).unwrap();
    let mut clock = SimClock::new();
    lp.run(&mut clock, 15 * MS, &mut (), &mut [&mut task]).unwrap();
    // Runs 10..14 overran: the command is still the one of run 9 (t = 9 ms).
    assert_eq!(task.command, Some(9 * MS));
    assert_eq!(task.verdicts[10..15], [Verdict::Hold; 5]);
    assert_eq!(lp.stats(0).unwrap().held, 5);
    lp.run(&mut clock, MS, &mut (), &mut [&mut task]).unwrap();
    assert_eq!(task.command, Some(15 * MS));
}

#[test]
fn skip_next_skips_one_release_and_the_next_run_sees_the_gap() {
    let mut task = overrunning(10..11);
    let (lp, _) = run_one(control(OverrunPolicy::SkipNext), &mut task, 20 * MS);
    let st = lp.stats(0).unwrap();
    assert_eq!((st.runs, st.skipped, st.overruns), (19, 1, 1));
    let times = task.times();
    assert!(!times.contains(&(11 * MS)));
    let after = task.runs.iter().find(|(t, _)| *t == 12 * MS).unwrap().1;
    assert_eq!(after, Period { nominal_ns: MS, elapsed_ns: 2 * MS, measured_ns: 2 * MS });
}

#[test]
fn fault_after_twenty_consecutive_overruns_like_libfranka() {
    let mut task = overrunning(100..u64::MAX);
    let mut plant = PlantLog::default();
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(control(OverrunPolicy::LIBFRANKA)).unwrap();
    let s = lp.run(&mut SimClock::new(), NS_PER_S, &mut plant, &mut [&mut task]).unwrap();
    let Stop::Fault(fault) = s.stop else { panic!("no fault: {s:?}") };
    // Runs 100..=119 overran; the 20th (t = 119 ms) faults.
    assert_eq!(fault.t_ns, 119 * MS);
    assert_eq!(fault.task, Some(0));
    assert_eq!(fault.cause, FaultCause::ConsecutiveOverruns { count: 20, limit: 20 });
    assert_eq!(fault.to_string(), "20 consecutive compute overruns reached the limit of 20 at t = 119000000 ns");
    assert_eq!(task.safe_stopped, Some(fault));
    assert_eq!(plant.safe_stopped, Some(fault));
    let st = lp.stats(0).unwrap();
    assert_eq!((st.runs, st.overruns, st.held, st.faults), (120, 20, 20, 1));
    // Every overrun held the command of run 99.
    assert_eq!(task.command, Some(99 * MS));
    assert_eq!(s.end_ns, 119 * MS);
    let again = lp.run(&mut SimClock::new(), MS, &mut plant, &mut [&mut task]);
    assert_eq!(again, Err(RtloopError::Faulted { t_ns: 119 * MS }));
}

#[test]
fn the_consecutive_limit_is_configurable_and_a_clean_run_resets_it() {
    let mut task = overrunning(50..53);
    let (_, stop) = run_one(control(OverrunPolicy::Fault { max_consecutive: 3 }), &mut task, 100 * MS);
    assert!(matches!(stop, Stop::Fault(f) if f.t_ns == 52 * MS));

    // Overrunning every other run never reaches 2 in a row.
    let mut task = Recorder::new().computing(|n, _| (n % 2 == 0).then_some(800 * US));
    let (lp, stop) = run_one(control(OverrunPolicy::Fault { max_consecutive: 2 }), &mut task, 100 * MS);
    assert_eq!(stop, Stop::Duration);
    assert_eq!(lp.stats(0).unwrap().overruns, 50);
    assert_eq!(lp.stats(0).unwrap().max_consecutive_overruns, 1);
}

#[test]
fn a_missed_period_is_a_late_wake_up_apart_from_the_overrun() {
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    let ms = Rate::from_hz(1000).unwrap();
    // "slow" computes 2.5 ms at run 10 (t = 10 ms), over its 500 us budget.
    lp.add_task(TaskSpec::new("slow", ms).budget_ns(500 * US)).unwrap();
    // "next" follows it at every instant and computes nothing: never an overrun.
    lp.add_task(TaskSpec::new("next", ms).budget_ns(500 * US).order(1)).unwrap();
    let mut slow = Recorder::new().computing(|n, _| (n == 10).then_some(2_500 * US));
    let mut next = Recorder::new();
    lp.run(&mut SimClock::new(), 20 * MS, &mut (), &mut [&mut slow, &mut next]).unwrap();

    let s = lp.stats(0).unwrap();
    let n = lp.stats(1).unwrap();
    assert_eq!((s.overruns, n.overruns), (1, 0));
    // "next" of t = 10 ms starts at 12.5 ms, after its releases of 11 and 12 ms: one late
    // wake-up, 2 releases dropped, run for 12 ms with 0.5 ms latency.
    assert_eq!((n.late_wakeups, n.missed_releases), (1, 2));
    assert_eq!(n.latency.max(), 500 * US);
    assert!(n.runs == 18 && !next.times().contains(&(11 * MS)));
    let late = next.runs.iter().find(|(t, _)| *t == 12 * MS).unwrap().1;
    assert_eq!((late.nominal_ns, late.elapsed_ns, late.measured_ns), (MS, 3 * MS, 3_500 * US));
    // "slow" itself starts at 12.5 ms for its release of 11 ms: late too, 1 dropped.
    assert_eq!((s.late_wakeups, s.missed_releases), (1, 1));
    assert_eq!(slow.times()[10..12], [10 * MS, 12 * MS]);
}

/// A camera plant that stops delivering after `dropout_ns` (fault injection).
struct Camera {
    line: Rc<RefCell<DelayLine>>,
    rate: Rate,
    k: u64,
    dropout_ns: u64,
}

impl Plant for Camera {
    fn advance(&mut self, _from: u64, to: u64) -> TaskOutcome {
        while self.rate.release_ns(self.k) <= to {
            let t = self.rate.release_ns(self.k);
            if t <= self.dropout_ns {
                self.line.borrow_mut().push(t, &[t as f64 * 1e-9, 1.0]).unwrap();
            }
            self.k += 1;
        }
        TaskOutcome::Continue
    }
}

/// A controller that reads the camera through the delay line and faults on stale data.
struct Reader {
    line: Rc<RefCell<DelayLine>>,
    seen: Vec<(u64, u64)>,
}

impl Task for Reader {
    fn run(&mut self, t: u64, _: Period) -> TaskOutcome {
        match self.line.borrow().latest(t) {
            Ok(Some(s)) => {
                self.seen.push((t, s.t_sample_ns));
                TaskOutcome::Continue
            }
            Ok(None) => TaskOutcome::Continue,
            Err(e) => TaskOutcome::Fault(e),
        }
    }
}

#[test]
fn the_stale_data_watchdog_faults_when_the_camera_drops_out() {
    let line = Rc::new(RefCell::new(DelayLine::new(20 * MS, 2, 8).unwrap().with_watchdog(100 * MS, 0).unwrap()));
    let mut camera = Camera { line: line.clone(), rate: Rate::from_hz(30).unwrap(), k: 0, dropout_ns: 500 * MS };
    let mut reader = Reader { line: line.clone(), seen: Vec::new() };
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000).unwrap())).unwrap();
    let s = lp.run(&mut SimClock::new(), NS_PER_S, &mut camera, &mut [&mut reader]).unwrap();

    // The last frame is of t = 500 ms (k = 15); age > 100 ms first at the 601 ms tick.
    let Stop::Fault(f) = s.stop else { panic!("{s:?}") };
    assert_eq!(f.t_ns, 601 * MS);
    assert_eq!(
        f.cause,
        FaultCause::Task(RtloopError::StaleData { t_now_ns: 601 * MS, age_ns: 101 * MS, limit_ns: 100 * MS })
    );
    // Before that, each tick saw the newest frame at least 20 ms old, and never a newer one.
    for &(t, sample) in &reader.seen {
        let newest_visible = (0..=15u64).map(|k| k * NS_PER_S / 30).filter(|&ts| ts + 20 * MS <= t).max().unwrap();
        assert_eq!(sample, newest_visible, "tick {t}");
    }
    assert_eq!(reader.seen.first().unwrap(), &(20 * MS, 0));
    assert_eq!(lp.stats(0).unwrap().faults, 1);
}

#[test]
fn tasks_and_plants_can_finish_or_fault() {
    let mut t = Recorder::new().reporting(|n, _| if n == 4 { TaskOutcome::Finish } else { TaskOutcome::Continue });
    let (lp, stop) = run_one(TaskSpec::new("a", Rate::from_hz(1000).unwrap()), &mut t, NS_PER_S);
    assert_eq!(stop, Stop::Finished { task: Some(0) });
    assert_eq!(lp.now_ns(), 4 * MS);

    let mut t = Recorder::new().reporting(|n, _| {
        if n == 2 { TaskOutcome::Fault(RtloopError::TaskFailed { code: 7 }) } else { TaskOutcome::Continue }
    });
    let (_, stop) = run_one(TaskSpec::new("a", Rate::from_hz(1000).unwrap()), &mut t, NS_PER_S);
    let Stop::Fault(f) = stop else { panic!() };
    assert_eq!(f.to_string(), "task fault at t = 2000000 ns: task fault (code 7)");
    assert_eq!(t.safe_stopped, Some(f));
}

#[test]
fn bad_specs_and_virtual_compute_on_the_wall_clock_are_errors() {
    let ms = Rate::from_hz(1000).unwrap();
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    let e = lp.add_task(TaskSpec::new("a", ms).policy(OverrunPolicy::HoldLast)).unwrap_err();
    assert_eq!(e.to_string(), "budget_ns must be set for an overrun policy other than record, got 0");
    let e = lp.add_task(TaskSpec::new("a", ms).budget_ns(1).policy(OverrunPolicy::Fault { max_consecutive: 0 }));
    assert!(matches!(e, Err(RtloopError::InvalidValue { name: "max_consecutive_overruns", .. })));
    lp.add_task(TaskSpec::new("a", ms).virtual_compute_ns(10)).unwrap();
    let mut t = Recorder::new();
    let e = lp.run(&mut WallClock::new(WallConfig::default()), MS, &mut (), &mut [&mut t]).unwrap_err();
    assert_eq!(e, RtloopError::VirtualComputeOnWallClock { task: 0 });
}
