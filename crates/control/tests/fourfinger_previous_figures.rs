//! The four-finger tick against the figures of the implementation before its speed-up
//! (general 9 x 9 LU split, CRBA mass matrix, RNEA gravity, kinematics recomputed per
//! use): the same measurements through the lift, the instantaneous switch and the smooth
//! shift must give the same torques, pose estimates and grasping parameters to
//! floating-point accuracy. `tests/data/fourfinger_previous.csv` was written with
//! `REGRASP_WRITE_FOURFINGER_FIGURES=1` by that implementation as the behaviour work
//! left it (the non-coplanar hand, the joining finger's approach, eq. 22 in the shift),
//! before the speed-up was merged with it.

#[path = "common/four_finger.rs"]
mod four_finger;

use four_finger::{config, grasp_joints, hand};
use regrasp_control::Controller;
use regrasp_control::strategies::fourfinger::{
    FourFingerCommand, FourFingerConfig, FourFingerController, FourFingerMeasurements, JOINTS, RegraspMode,
};
use regrasp_rtloop::Period;

const TICK_NS: i64 = 2_000_000;
const TICKS: i64 = 5_000; // 10 s: the lift, the switch at 7 s, the shift over 6-8 s
const EVERY: i64 = 100;
const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fourfinger_previous.csv");

fn period() -> Period {
    Period { elapsed_ns: TICK_NS as u64, nominal_ns: TICK_NS as u64, measured_ns: TICK_NS as u64 }
}

/// Measurements that move every joint a little (so the pose estimate, the Jacobians and
/// the grasp change each tick) and fingertip forces that vary (so the split does).
fn measurements(k: i64) -> FourFingerMeasurements {
    let t = k as f64 * 2e-3;
    let q0 = grasp_joints();
    let mut joints = [0.0; JOINTS];
    for (j, q) in joints.iter_mut().enumerate() {
        *q = q0[j] + 2e-3 * (std::f64::consts::TAU * (0.3 + 0.1 * j as f64) * t).sin();
    }
    let mut tip_forces = [[0.0; 3]; 4];
    for (f, row) in tip_forces.iter_mut().enumerate() {
        for (a, v) in row.iter_mut().enumerate() {
            let base = [0.2, -0.1, 1.2][a];
            *v = base + 0.3 * (std::f64::consts::TAU * (0.7 + 0.2 * (3 * f + a) as f64) * t).cos();
        }
    }
    FourFingerMeasurements { joints, tip_forces }
}

fn row(c: &FourFingerCommand) -> Vec<f64> {
    let mut out: Vec<f64> = c.torque.iter().copied().collect();
    out.extend(c.object_position.iter());
    out.extend(c.object_rotation.iter());
    for k in 0..2 {
        out.extend(c.reference[k].iter());
        out.extend(c.measured[k].iter());
    }
    for f in &c.tip_force {
        out.extend(f.iter());
    }
    out
}

fn configs() -> [(&'static str, FourFingerConfig); 3] {
    [
        ("lift", FourFingerConfig { mode: RegraspMode::Hold, lift_height: 0.02, ..config() }),
        // The recorded figures predate the instantaneous approach.
        (
            "instantaneous",
            FourFingerConfig { mode: RegraspMode::Instantaneous, instantaneous_approach: false, ..config() },
        ),
        ("smooth", FourFingerConfig { mode: RegraspMode::Smooth, ..config() }),
    ]
}

fn figures() -> Vec<(String, Vec<f64>)> {
    let mut out = Vec::new();
    for (name, cfg) in configs() {
        let mut c = FourFingerController::new(cfg, hand()).unwrap();
        c.reset(0, &measurements(0)).unwrap();
        for k in 0..TICKS {
            let cmd = c.update(k * TICK_NS, period(), &measurements(k)).unwrap();
            if k % EVERY == 0 {
                out.push((format!("{name},{k}"), row(&cmd)));
            }
        }
    }
    out
}

#[test]
fn the_tick_gives_the_previous_implementations_figures() {
    let now = figures();
    if std::env::var_os("REGRASP_WRITE_FOURFINGER_FIGURES").is_some() {
        let text: String = now
            .iter()
            .map(|(key, v)| {
                let values: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
                format!("{key},{}\n", values.join(","))
            })
            .collect();
        std::fs::write(FIXTURE, text).unwrap();
        return;
    }
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    let previous: Vec<&str> = text.lines().collect();
    assert_eq!(previous.len(), now.len());
    let mut worst = 0.0f64;
    for (line, (key, values)) in previous.iter().zip(&now) {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(format!("{},{}", fields[0], fields[1]), *key);
        let old: Vec<f64> = fields[2..].iter().map(|s| s.parse().unwrap()).collect();
        assert_eq!(old.len(), values.len());
        for (i, (&a, &b)) in old.iter().zip(values).enumerate() {
            // Relative to the quantity's size, with a floor for entries near zero.
            let err = (a - b).abs() / a.abs().max(1e-3);
            worst = worst.max(err);
            assert!(err < 1e-9, "{key}, column {i}: previous {a:e}, now {b:e}");
        }
    }
    eprintln!("largest relative difference from the previous figures: {worst:e}");
}
