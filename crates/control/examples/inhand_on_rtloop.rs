//! The in-hand controller of seed 000 as a task of the rtloop scheduler, at 1 kHz on the
//! wall clock: the shape of a real-robot deployment, where `Hand` talks to the hand's
//! driver and camera instead of the stand-in below.
//!
//!     cargo run --release -p regrasp-control --example inhand_on_rtloop
//!
//! The stand-in hand is four joints of inertia J driven by the torques (no contact), and
//! its camera reports a cube turning at 15 rad/s from the start of rotating until 90 deg;
//! there is no contact physics here (the MuJoCo experiments have it). The point is the wiring: encoders and camera
//! in, torques out, once per millisecond, with a compute budget and libfranka's rule of a
//! safe stop after 20 consecutive overruns.

use nalgebra::{Vector2, Vector4};
use regrasp_control::strategies::inhand::{
    HandJoints, InHandConfig, InHandController, InHandMeasurements, ObjectEstimate,
};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::{
    Loop, LoopConfig, OverrunPolicy, Period, Rate, Task, TaskOutcome, TaskSpec, Verdict, WallClock, WallConfig,
};

/// What a robot driver gives the controller: encoder readings, the newest camera
/// estimate, and a place to put torques.
trait Hand {
    fn encoders(&mut self, t_ns: i64) -> HandJoints;
    fn camera(&mut self, t_ns: i64) -> Option<ObjectEstimate>;
    fn command(&mut self, torque: &HandJoints);
}

/// A stand-in for the hand (joints of inertia J, no contact) and its camera.
struct StandInHand {
    q: HandJoints,
    qd: HandJoints,
    torque: HandJoints,
}

const INERTIA: f64 = 3e-4; // kg m^2, armature and links
const DT: f64 = 1e-3;

impl Hand for StandInHand {
    fn encoders(&mut self, _t_ns: i64) -> HandJoints {
        self.qd += self.torque / INERTIA * DT;
        self.q += self.qd * DT;
        self.q
    }
    fn camera(&mut self, t_ns: i64) -> Option<ObjectEstimate> {
        // Rotating starts after the controller's 20 ms of grasping.
        let turned = (15.0 * ((t_ns - 20_000_000).max(0) as f64 * 1e-9)).min(core::f64::consts::FRAC_PI_2);
        let quarter = core::f64::consts::FRAC_PI_2;
        let wrapped = turned - quarter * (turned / quarter).round();
        Some(ObjectEstimate { t_ns, x: 0.104, y: 0.0, theta: wrapped })
    }
    fn command(&mut self, torque: &HandJoints) {
        self.torque = *torque;
    }
}

/// The controller as an rtloop task: computes in `run`, sends on `Apply`.
struct Control<'a, H: Hand> {
    controller: InHandController,
    hand: &'a mut H,
    pending: HandJoints,
    started: bool,
    errors: u32,
}

impl<H: Hand> Task for Control<'_, H> {
    fn run(&mut self, t_ns: u64, _period: Period) -> TaskOutcome {
        let t = t_ns as i64;
        let joints = self.hand.encoders(t);
        if !self.started {
            if self.controller.reset(t, &joints).is_err() {
                return TaskOutcome::Finish;
            }
            self.started = true;
        }
        let m = InHandMeasurements { joints, camera: self.hand.camera(t) };
        match self.controller.update(t, &m) {
            Ok(command) => self.pending = command.torque,
            Err(_) => {
                self.errors += 1;
                self.pending = HandJoints::zeros();
            }
        }
        TaskOutcome::Continue
    }
    fn complete(&mut self, verdict: Verdict) {
        if verdict == Verdict::Apply {
            self.hand.command(&self.pending);
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow())?;
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow())?;
    let q0 = Vector4::new(ql[0], ql[1], qr[0], qr[1]);
    let mut hand = StandInHand { q: q0, qd: HandJoints::zeros(), torque: HandJoints::zeros() };
    let controller = InHandController::new(InHandConfig::paper(0.0502))?;
    let mut control = Control { controller, hand: &mut hand, pending: HandJoints::zeros(), started: false, errors: 0 };

    let mut lp = Loop::new(LoopConfig::default())?;
    lp.add_task(TaskSpec::new("control", Rate::from_hz(1000)?).budget_ns(500_000).policy(OverrunPolicy::LIBFRANKA))?;
    let mut clock = WallClock::new(WallConfig::default());
    let summary = lp.run(&mut clock, 300_000_000, &mut (), &mut [&mut control])?;
    let stats = lp.stats(0).expect("one task");
    let starts = control.controller.diagnostics().phase_start_ns;
    println!(
        "stop: {:?} after {} runs; phase {:?}; phase starts (ns) {:?}",
        summary.stop,
        stats.runs,
        control.controller.phase(),
        starts
    );
    println!(
        "wake-up latency p50 {} us, p99 {} us, max {} us; compute p99 {} us; overruns {}, late wake-ups {}",
        stats.latency.quantile(0.5) / 1000,
        stats.latency.quantile(0.99) / 1000,
        stats.latency.max() / 1000,
        stats.compute.quantile(0.99) / 1000,
        stats.overruns,
        stats.late_wakeups
    );
    Ok(())
}
