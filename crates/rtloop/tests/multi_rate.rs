//! Multi-rate schedules on the simulated clock: exact counts and integer-ns instants,
//! checked against the closed form `offset + floor(k * 1e9 / f)`, the fixed order at
//! equal instants, and the plant stepped between instants.

mod common;

use common::{PlantLog, Recorder};
use proptest::prelude::*;
use regrasp_rtloop::{Loop, LoopConfig, NS_PER_S, Rate, SimClock, Stop, Task, TaskSpec};

fn closed_form(offset: u64, num: u128, den: u128, end: u64) -> Vec<u64> {
    (0u128..).map(|k| offset + (k * num / den) as u64).take_while(|&t| t < end).collect()
}

#[test]
fn seven_hundred_hertz_runs_seven_hundred_times_in_a_second() {
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000).unwrap())).unwrap();
    lp.add_task(TaskSpec::new("vision", Rate::from_hz(700).unwrap())).unwrap();
    lp.add_task(TaskSpec::new("camera", Rate::from_hz(30).unwrap())).unwrap();
    lp.add_task(TaskSpec::new("planner", Rate::from_hz_f64(12.5).unwrap()).offset_ns(30_000_000)).unwrap();
    let (mut a, mut b, mut c, mut d) = (Recorder::new(), Recorder::new(), Recorder::new(), Recorder::new());
    let mut plant = PlantLog::default();
    let summary = lp.run(&mut SimClock::new(), NS_PER_S, &mut plant, &mut [&mut a, &mut b, &mut c, &mut d]).unwrap();
    assert_eq!(summary.stop, Stop::Duration);
    assert_eq!(summary.end_ns, NS_PER_S);

    assert_eq!(a.runs.len(), 1000);
    assert_eq!(b.runs.len(), 700);
    assert_eq!(c.runs.len(), 30);
    // 12.5 Hz with a 30 ms phase: 30, 110, ..., 990 ms.
    assert_eq!(d.runs.len(), 13);
    assert_eq!(a.times(), closed_form(0, NS_PER_S as u128, 1000, NS_PER_S));
    assert_eq!(b.times(), closed_form(0, NS_PER_S as u128, 700, NS_PER_S));
    assert_eq!(c.times(), closed_form(0, NS_PER_S as u128, 30, NS_PER_S));
    assert_eq!(d.times(), (0..13).map(|k| 30_000_000 + k * 80_000_000).collect::<Vec<_>>());
    assert_eq!(b.runs[1].0, 1_428_571);
    assert_eq!(b.runs[699].0, 998_571_428);

    // The nominal periods of 700 Hz are whole ns that sum to the elapsed schedule.
    let periods: Vec<u64> = b.runs.iter().skip(1).map(|(_, p)| p.nominal_ns).collect();
    assert!(periods.iter().all(|&p| p == 1_428_571 || p == 1_428_572));
    assert_eq!(periods.iter().sum::<u64>(), b.runs[699].0);
    assert!(b.runs.iter().all(|(_, p)| p.elapsed_ns == p.nominal_ns && p.measured_ns == p.elapsed_ns));
    assert_eq!(b.runs[0].1.nominal_ns, 1_428_571); // first run: the rounded period

    // The plant is advanced once per instant, from the previous instant to this one.
    let mut instants: Vec<u64> = [a.times(), b.times(), c.times(), d.times()].concat();
    instants.sort_unstable();
    instants.dedup();
    assert_eq!(plant.steps.len(), instants.len());
    assert_eq!(plant.steps[0], (0, 0));
    for (w, s) in instants.windows(2).zip(&plant.steps[1..]) {
        assert_eq!(*s, (w[0], w[1]));
    }
    assert_eq!(lp.stats(1).unwrap().runs, 700);
    assert_eq!(lp.stats(1).unwrap().latency.max(), 0);
}

/// A task that appends its id to a shared log, to see the order within an instant.
struct Tag<'a>(usize, &'a std::cell::RefCell<Vec<(u64, usize)>>);
impl Task for Tag<'_> {
    fn run(&mut self, t_ns: u64, _: regrasp_rtloop::Period) -> regrasp_rtloop::TaskOutcome {
        self.1.borrow_mut().push((t_ns, self.0));
        regrasp_rtloop::TaskOutcome::Continue
    }
}

#[test]
fn tasks_due_together_run_by_order_then_insertion() {
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    let ms = Rate::from_hz(1000).unwrap();
    lp.add_task(TaskSpec::new("a", ms).order(5)).unwrap(); // 0
    lp.add_task(TaskSpec::new("b", Rate::from_hz(500).unwrap()).order(-1)).unwrap(); // 1
    lp.add_task(TaskSpec::new("c", ms).order(5)).unwrap(); // 2
    lp.add_task(TaskSpec::new("d", ms)).unwrap(); // 3
    assert_eq!(lp.run_order(), &[1, 3, 0, 2]);
    let log = std::cell::RefCell::new(Vec::new());
    let (mut a, mut b, mut c, mut d) = (Tag(0, &log), Tag(1, &log), Tag(2, &log), Tag(3, &log));
    lp.run(&mut SimClock::new(), 3_000_000, &mut (), &mut [&mut a, &mut b, &mut c, &mut d]).unwrap();
    let ids: Vec<usize> = log.borrow().iter().map(|&(_, i)| i).collect();
    assert_eq!(ids, [1, 3, 0, 2, 3, 0, 2, 1, 3, 0, 2]);
}

#[test]
fn runs_resume_where_the_last_ended_and_late_tasks_join_on_the_grid() {
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("vision", Rate::from_hz(700).unwrap())).unwrap();
    let mut v = Recorder::new();
    let mut clock = SimClock::new();
    for _ in 0..10 {
        lp.run(&mut clock, NS_PER_S / 10, &mut (), &mut [&mut v]).unwrap();
    }
    assert_eq!(v.times(), closed_form(0, NS_PER_S as u128, 700, NS_PER_S));
    lp.add_task(TaskSpec::new("slow", Rate::from_hz(3).unwrap())).unwrap();
    let mut s = Recorder::new();
    lp.run(&mut clock, NS_PER_S, &mut (), &mut [&mut v, &mut s]).unwrap();
    // Joined at t = 1 s, on its own grid floor(k 1e9 / 3).
    assert_eq!(s.times(), [1_000_000_000, 1_333_333_333, 1_666_666_666]);
    assert_eq!(v.runs.len(), 1400);
}

#[test]
fn a_task_count_that_does_not_match_is_an_error() {
    let mut lp = Loop::new(LoopConfig { max_tasks: 1, ..LoopConfig::default() }).unwrap();
    lp.add_task(TaskSpec::new("a", Rate::from_hz(1).unwrap())).unwrap();
    let e = lp.add_task(TaskSpec::new("b", Rate::from_hz(1).unwrap())).unwrap_err();
    assert_eq!(e.to_string(), "tasks: the loop was built for at most 1, all in use");
    let e = lp.run(&mut SimClock::new(), 1, &mut (), &mut []).unwrap_err();
    assert_eq!(e.to_string(), "run was given 0 tasks, but 1 were added to the loop");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_rate_and_phase_follow_the_closed_form(
        period in 1_000u64..50_000_000,
        micro_hz in 1_000_000u64..2_000_000_000,
        offset in 0u64..20_000_000,
        end in 1u64..200_000_000,
    ) {
        let mut lp = Loop::new(LoopConfig::default()).unwrap();
        lp.add_task(TaskSpec::new("p", Rate::from_period_ns(period).unwrap()).offset_ns(offset)).unwrap();
        lp.add_task(TaskSpec::new("f", Rate::from_micro_hz(micro_hz).unwrap()).offset_ns(offset / 3)).unwrap();
        let (mut p, mut f) = (Recorder::new(), Recorder::new());
        lp.run(&mut SimClock::new(), end, &mut (), &mut [&mut p, &mut f]).unwrap();
        prop_assert_eq!(p.times(), closed_form(offset, period as u128, 1, end));
        prop_assert_eq!(f.times(), closed_form(offset / 3, 1_000_000_000_000_000u128, micro_hz as u128, end));
    }
}
