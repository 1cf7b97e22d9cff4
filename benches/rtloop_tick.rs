//! Criterion bench of the scheduler's own cost per tick on the simulated clock: a 1 kHz
//! task that does nothing, no plant, so what is timed is the loop (next instant, dispatch,
//! budget check, statistics, trace hash). Run with
//! `cargo bench -p regrasp-rtloop --bench rtloop_tick`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use regrasp_rtloop::{Loop, LoopConfig, OverrunPolicy, Period, Rate, SimClock, Task, TaskOutcome, TaskSpec};

struct Noop;
impl Task for Noop {
    #[inline]
    fn run(&mut self, t_ns: u64, period: Period) -> TaskOutcome {
        black_box((t_ns, period));
        TaskOutcome::Continue
    }
}

const TICKS: u64 = 1000;
const MS: u64 = 1_000_000;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("rtloop_tick");
    group.throughput(Throughput::Elements(TICKS));

    // One 1 kHz task with a budget and the libfranka policy: 1000 ticks per iteration.
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000).unwrap()).budget_ns(MS).policy(OverrunPolicy::LIBFRANKA))
        .unwrap();
    let mut clock = SimClock::new();
    let mut task = Noop;
    group.bench_function("one_task", |b| b.iter(|| lp.run(&mut clock, TICKS * MS, &mut (), &mut [&mut task]).unwrap()));

    // The multi-rate schedule of the experiments: 1 kHz, 700 Hz, 30 Hz, 12.5 Hz (1000
    // control ticks, 1 s of sim time, 1 699 instants per iteration).
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000).unwrap()).budget_ns(MS).policy(OverrunPolicy::LIBFRANKA))
        .unwrap();
    lp.add_task(TaskSpec::new("vision", Rate::from_hz(700).unwrap()).budget_ns(MS)).unwrap();
    lp.add_task(TaskSpec::new("camera", Rate::from_hz(30).unwrap())).unwrap();
    lp.add_task(TaskSpec::new("plan", Rate::from_hz_f64(12.5).unwrap())).unwrap();
    let mut clock = SimClock::new();
    let (mut a, mut b2, mut c2, mut d) = (Noop, Noop, Noop, Noop);
    group.bench_function("four_rates", |b| {
        b.iter(|| lp.run(&mut clock, TICKS * MS, &mut (), &mut [&mut a, &mut b2, &mut c2, &mut d]).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
