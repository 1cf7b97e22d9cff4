//! A tick never touches the heap: the loop's run (plant step, three tasks with budgets,
//! policies and statistics, delay-line push and read) is counted by a global allocator
//! wrapper, per thread (the test harness's own threads allocate meanwhile).

use regrasp_rtloop::alloc_counter::{CountingAllocator, allocations_on_this_thread};
mod common;

use std::cell::RefCell;

use common::Recorder;
use regrasp_rtloop::{
    DelayLine, Loop, LoopConfig, NS_PER_S, NoiseAt, OverrunPolicy, Period, Plant, Rate, SensorBank, SimClock, Task,
    TaskOutcome, TaskSpec, WallClock, WallConfig,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

struct Sensor<'a>(&'a RefCell<DelayLine>);
impl Plant for Sensor<'_> {
    fn advance(&mut self, _from: u64, to: u64) -> TaskOutcome {
        match self.0.borrow_mut().push(to, &[to as f64, 1.0, 2.0]) {
            Ok(()) => TaskOutcome::Continue,
            Err(e) => TaskOutcome::Fault(e),
        }
    }
}

struct Controller<'a>(&'a RefCell<DelayLine>, f64);
impl Task for Controller<'_> {
    fn run(&mut self, t: u64, _: Period) -> TaskOutcome {
        match self.0.borrow().latest_vector::<3>(t) {
            Ok(Some((_, v))) => {
                self.1 += v.sum();
                TaskOutcome::Continue
            }
            Ok(None) => TaskOutcome::Continue,
            Err(e) => TaskOutcome::Fault(e),
        }
    }
}

fn schedule() -> Loop {
    let mut lp =
        Loop::new(LoopConfig { trace_capacity: 1000, measure_host_compute: true, ..LoopConfig::default() }).unwrap();
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000).unwrap())).unwrap();
    lp.add_task(
        TaskSpec::new("vision", Rate::from_hz(700).unwrap()).budget_ns(100_000).policy(OverrunPolicy::SkipNext),
    )
    .unwrap();
    lp.add_task(
        TaskSpec::new("slow", Rate::from_hz_f64(12.5).unwrap()).budget_ns(100_000).policy(OverrunPolicy::LIBFRANKA),
    )
    .unwrap();
    lp
}

#[test]
fn ten_thousand_sim_ticks_do_not_allocate() {
    let line = RefCell::new(DelayLine::new(2_000_000, 3, 64).unwrap().with_watchdog(50_000_000, 0).unwrap());
    let mut plant = Sensor(&line);
    let mut control = Controller(&line, 0.0);
    let mut vision = Recorder::with_capacity(20_000).computing(|n, _| (n % 7 == 0).then_some(200_000));
    let mut slow = Recorder::with_capacity(1_000).computing(|n, _| (n % 3 == 0).then_some(150_000));
    let mut lp = schedule();
    let mut clock = SimClock::new();
    // Warm up: the first run of each kind of event.
    lp.run(&mut clock, 10_000_000, &mut plant, &mut [&mut control, &mut vision, &mut slow]).unwrap();

    let before = allocations_on_this_thread();
    let summary = lp.run(&mut clock, 10 * NS_PER_S, &mut plant, &mut [&mut control, &mut vision, &mut slow]).unwrap();
    let after = allocations_on_this_thread();
    assert_eq!(after - before, 0, "{} allocations in {} instants", after - before, summary.instants);
    assert!(summary.instants > 10_000);
    assert!(lp.stats(1).unwrap().skipped > 0 && lp.stats(2).unwrap().overruns > 0);
    assert!(control.1 > 0.0);
}

#[test]
fn a_short_wall_clock_run_does_not_allocate() {
    let mut lp = schedule();
    let (mut a, mut b, mut c) =
        (Recorder::with_capacity(100), Recorder::with_capacity(100), Recorder::with_capacity(100));
    let mut clock = WallClock::new(WallConfig::default());
    lp.run(&mut clock, 2_000_000, &mut (), &mut [&mut a, &mut b, &mut c]).unwrap();
    let before = allocations_on_this_thread();
    lp.run(&mut clock, 20_000_000, &mut (), &mut [&mut a, &mut b, &mut c]).unwrap();
    assert_eq!(allocations_on_this_thread() - before, 0);
    // Every 1 kHz release of the 22 ms either ran or was dropped as missed (a noisy machine).
    let st = lp.stats(0).unwrap();
    assert_eq!(st.runs + st.missed_releases, 22, "{st:?}");
    assert!(st.runs > 0);
}

#[test]
fn a_sensor_bank_reads_without_allocating() {
    let mut bank = SensorBank::new(&[0.01; 12], 40.0, NoiseAt::Signal, 2_000_000, 4).unwrap();
    let (truth, noise) = ([0.3; 12], [0.1; 12]);
    bank.read(0, &truth, Some(&noise)).unwrap();
    let before = allocations_on_this_thread();
    let mut sum = 0.0;
    for k in 1..1000u64 {
        sum += bank.read(k * 2_000_000, &truth, Some(&noise)).unwrap()[0];
    }
    assert_eq!(allocations_on_this_thread() - before, 0);
    assert!(sum > 0.0);
}
