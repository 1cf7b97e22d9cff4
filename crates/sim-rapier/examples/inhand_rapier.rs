//! One in-hand regrasp in pure Rust: the in-hand controller of "Dynamic In-Hand
//! Regrasping Using a High-Speed Robot Hand and High-Speed Vision" through
//! `ControllerTask`, the rapier plant, the camera model (700 fps, 1 ms latency, 0.3 px
//! centroid and 0.5 px outline noise at 0.25 mm a pixel) and 16-bit encoders, on rtloop's
//! simulated clock; judged from ground truth by the experiment's rules.
//!
//!     cargo run --release -p regrasp-sim-rapier --example inhand_rapier -- [A|B|C] [E1|E2|E3|E4] [seed] [substep_us]
//!
//! `substep_us` is the physics substep (default 100 us, MuJoCo's timestep). Prints the verdict and the wall time against the simulated time.

use std::time::Instant;

use regrasp_sim_rapier::{Cube, InHandTrialSetup, run_trial};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let object = args.first().map_or("A", String::as_str);
    let setting = args.get(1).map_or("E3", String::as_str);
    let seed: u64 = args.get(2).map_or(Ok(0), |s| s.parse())?;
    // The paper's Table 1 (cubes) and Table 2 (initial positions).
    let cube = match object {
        "A" => Cube { size: 0.0502, mass: 0.06 },
        "B" => Cube { size: 0.0555, mass: 0.08 },
        "C" => Cube { size: 0.0662, mass: 0.15 },
        other => return Err(format!("unknown object {other:?}: A, B or C").into()),
    };
    let (cog_x, grasp_offset) = match setting {
        "E1" => (0.104, -0.018),
        "E2" => (0.095, -0.009),
        "E3" => (0.086, 0.0),
        "E4" => (0.076, 0.010),
        other => return Err(format!("unknown setting {other:?}: E1, E2, E3 or E4").into()),
    };
    let substep_us: i64 = args.get(3).map_or(Ok(100), |s| s.parse())?;
    let mut setup = InHandTrialSetup::experiment(cube, cog_x, grasp_offset, seed);
    setup.contact.substep_ns = substep_us * 1000;
    let start = Instant::now();
    let outcome = run_trial(&setup)?;
    let wall = start.elapsed().as_secs_f64();
    let v = &outcome.verdict;
    println!("object {object}, setting {setting}, seed {seed} (rapier3d-f64 0.36.1, {substep_us} us substeps)");
    println!(
        "verdict: {} (failure {:?}); completion {:.3} s; final angle {:.1} deg, max {:.1} deg; drift {:.2} mm",
        if v.success { "success" } else { "failure" },
        v.failure,
        v.completion_s,
        v.final_angle_deg,
        v.max_angle_deg,
        v.drift_m * 1e3
    );
    let starts: Vec<String> = ["grasping", "rotating", "releasing", "catching", "holding", "fault"]
        .iter()
        .zip(outcome.phase_start_ns)
        .filter(|(_, t)| *t >= 0)
        .map(|(name, t)| format!("{name} {:.1} ms", t as f64 * 1e-6))
        .collect();
    println!("phases entered: {}", starts.join(", "));
    if let Some(e) = &outcome.controller_error {
        println!("controller error: {e}");
    }
    println!(
        "wall {:.3} s for {:.3} s simulated: {:.1}x real time",
        wall,
        outcome.simulated_s,
        outcome.simulated_s / wall
    );
    Ok(())
}
