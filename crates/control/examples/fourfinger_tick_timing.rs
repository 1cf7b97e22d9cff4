//! Time of one four-finger controller tick (13 joints) on a loaded machine, in short
//! batches: 100 consecutive ticks of one controller, from the initial grasp or from the
//! start of the smooth shift, timed 3000 times; the minimum, the 10th percentile and the
//! median per tick. A batch (~0.5 ms) is shorter than a scheduler's time slice, so most
//! are not preempted, where criterion's samples (tens of ms) are on a shared machine.
//!
//! `cargo run --release -p regrasp-control --example fourfinger_tick_timing`

use std::hint::black_box;
use std::time::Instant;

use regrasp_control::Controller;
use regrasp_control::strategies::fourfinger::{FourFingerController, FourFingerMeasurements, FourFingerPhase};
use regrasp_rtloop::Period;

#[path = "../tests/common/four_finger.rs"]
mod four_finger;

const TICK: i64 = 2_000_000;
const PERIOD: Period = Period { nominal_ns: TICK as u64, elapsed_ns: TICK as u64, measured_ns: TICK as u64 };
const BATCH: i64 = 100;
const BATCHES: usize = 3000;

fn main() {
    let m = FourFingerMeasurements { joints: four_finger::grasp_joints(), tip_forces: [[0.3, 0.1, 1.0]; 4] };
    let mut controller = FourFingerController::new(four_finger::config(), four_finger::hand()).unwrap();
    Controller::reset(&mut controller, 0, &m).unwrap();
    let mut t = 0;
    Controller::update(&mut controller, t, PERIOD, &m).unwrap();
    let (initial, t_initial) = (controller, t);
    while controller.phase() != FourFingerPhase::Shifting {
        t += TICK;
        Controller::update(&mut controller, t, PERIOD, &m).unwrap();
    }
    for (name, state, t0) in [("initial grasp", initial, t_initial), ("during the shift", controller, t)] {
        let mut per_tick_us: Vec<f64> = (0..BATCHES)
            .map(|_| {
                let mut ctl = state;
                let start = Instant::now();
                for k in 1..=BATCH {
                    black_box(Controller::update(&mut ctl, t0 + k * TICK, PERIOD, black_box(&m)).unwrap());
                }
                start.elapsed().as_secs_f64() * 1e6 / BATCH as f64
            })
            .collect();
        per_tick_us.sort_by(f64::total_cmp);
        println!(
            "{name}: min {:.2} us, p10 {:.2} us, median {:.2} us per tick",
            per_tick_us[0],
            per_tick_us[BATCHES / 10],
            per_tick_us[BATCHES / 2]
        );
    }
}
