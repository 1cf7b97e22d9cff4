//! The same schedule and inputs give a bit-identical event trace: equal FNV-1a hashes over
//! several runs, also while other threads load the machine; the hash is the published
//! FNV-1a 64 of the documented event words (recomputed here independently), and a single
//! changed compute time changes it.

mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use common::{PlantLog, Recorder};
use regrasp_rtloop::{EventKind, Loop, LoopConfig, NS_PER_S, OverrunPolicy, Rate, SimClock, TaskSpec, TraceEvent};

const US: u64 = 1_000;

/// Pseudo-random but seeded compute times: a task's `n`-th run at `t` costs this much.
fn injected(seed: u64) -> impl FnMut(u64, u64) -> Option<u64> {
    move |n, t| {
        let x = (n ^ seed).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ t.rotate_left(17);
        Some(x % (900 * US))
    }
}

/// Four tasks at 1 kHz, 700 Hz, 30 Hz and 12.5 Hz with budgets and every policy, 2 s of sim
/// time; returns the trace hash, the kept events and the run times of the 700 Hz task.
fn run_schedule(tweak: Option<u64>) -> (u64, Vec<TraceEvent>, Vec<u64>) {
    let mut lp = Loop::new(LoopConfig { trace_capacity: 100_000, ..LoopConfig::default() }).unwrap();
    lp.add_task(
        TaskSpec::new("control", Rate::from_hz(1000).unwrap())
            .budget_ns(600 * US)
            .policy(OverrunPolicy::Fault { max_consecutive: 1000 }),
    )
    .unwrap();
    lp.add_task(
        TaskSpec::new("vision", Rate::from_hz(700).unwrap()).budget_ns(400 * US).policy(OverrunPolicy::SkipNext),
    )
    .unwrap();
    lp.add_task(
        TaskSpec::new("camera", Rate::from_hz(30).unwrap()).budget_ns(300 * US).policy(OverrunPolicy::HoldLast),
    )
    .unwrap();
    lp.add_task(TaskSpec::new("plan", Rate::from_hz_f64(12.5).unwrap()).offset_ns(7_000_000)).unwrap();
    let mut a = Recorder::new().computing(injected(1));
    let mut b = Recorder::new().computing(injected(2));
    let mut c = Recorder::new().computing(injected(3));
    let mut d = Recorder::new().computing(move |n, t| {
        let mut f = injected(4);
        if Some(n) == tweak { Some(f(n, t).unwrap() + 1) } else { f(n, t) }
    });
    let mut plant = PlantLog::default();
    lp.run(&mut SimClock::new(), 2 * NS_PER_S, &mut plant, &mut [&mut a, &mut b, &mut c, &mut d]).unwrap();
    (lp.trace_hash(), lp.trace().events().to_vec(), b.times())
}

fn fnv1a64(bytes: impl IntoIterator<Item = u8>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[test]
fn the_trace_hash_is_identical_over_runs_even_under_load() {
    let (reference, events, vision) = run_schedule(None);
    assert!(events.len() > 3000);
    assert!(events.iter().any(|e| e.flags != 0), "the injection must exercise the policies");
    assert!(events.iter().any(|e| e.kind == EventKind::Skip));
    // Same hash from the documented words, with an FNV-1a written here.
    let words = events.iter().flat_map(|e| e.words()).flat_map(u64::to_le_bytes);
    assert_eq!(fnv1a64(words), reference);

    let stop = Arc::new(AtomicBool::new(false));
    let load: Vec<_> = (0..3)
        .map(|i| {
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut x = i as u64;
                let mut junk = Vec::new();
                while !stop.load(Ordering::Relaxed) {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                    junk.push(x); // allocate too, to disturb the allocator
                    if junk.len() > 10_000 {
                        junk.clear();
                    }
                }
                x
            })
        })
        .collect();
    for _ in 0..5 {
        let (hash, again, v) = run_schedule(None);
        assert_eq!(hash, reference);
        assert_eq!(again, events);
        assert_eq!(v, vision);
    }
    stop.store(true, Ordering::Relaxed);
    for t in load {
        t.join().unwrap();
    }
}

#[test]
fn one_nanosecond_more_compute_in_one_run_changes_the_hash() {
    let (reference, _, _) = run_schedule(None);
    let (tweaked, _, _) = run_schedule(Some(5));
    assert_ne!(tweaked, reference);
}
