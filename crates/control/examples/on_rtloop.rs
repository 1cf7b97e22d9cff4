//! Any strategy's controller as a 1 kHz task of the rtloop scheduler on the wall clock,
//! through the generic `ControllerTask` and a `HardwareIo`: the shape of a real-robot
//! deployment, where the stand-in hardware below is replaced by the robot's drivers and
//! camera.
//!
//!     cargo run --release -p regrasp-control --example on_rtloop -- inhand|throwcatch|scoop
//!
//! The stand-ins have no contact physics (the MuJoCo experiments do): the in-hand hand
//! is four joints of inertia J driven by the torques, its camera reports a cube turning
//! at 15 rad/s; the throw-and-catch arm tracks its reference exactly, its camera sees the
//! object where the gripper holds it; the scoop gripper holds its approach until a
//! stand-in collision deflects one motor. Prints the phases as they were entered and the
//! loop's timing statistics (a compute budget and libfranka's rule of a safe stop after
//! 20 consecutive overruns).

use std::fmt::Debug;

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector4};
use regrasp_control::strategies::inhand::{self, HandJoints, InHandConfig, InHandController, ObjectEstimate};
use regrasp_control::strategies::scoop::{self, Encoders, ScoopConfig, ScoopController, ScoopPlan};
use regrasp_control::strategies::throwcatch::{self, PoseEstimate, ThrowCatchConfig, ThrowCatchController};
use regrasp_control::{Controller, ControllerTask, HardwareIo};
use regrasp_kinematics::serial_chain::{IkOptions, JointVector};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::{Loop, LoopConfig, OverrunPolicy, Rate, TaskSpec, WallClock, WallConfig};

#[path = "../../../benches/common/vx300s.rs"]
mod vx300s;

/// The phases a stand-in saw, with the time each began (preallocated: no allocation in
/// the tick while fewer than its capacity).
struct PhaseLog<P> {
    entered: Vec<(i64, P)>,
    now_ns: i64,
}

impl<P: Copy + PartialEq> PhaseLog<P> {
    fn new() -> Self {
        Self { entered: Vec::with_capacity(16), now_ns: 0 }
    }
    fn saw(&mut self, phase: P) {
        if self.entered.last().is_none_or(|(_, p)| *p != phase) && self.entered.len() < self.entered.capacity() {
            self.entered.push((self.now_ns, phase));
        }
    }
}

const DT: f64 = 1e-3;

/// The two-finger hand: joints of inertia J (no contact), a camera on a turning cube.
struct StandInHand {
    q: HandJoints,
    qd: HandJoints,
    torque: HandJoints,
    log: PhaseLog<inhand::Phase>,
}

impl HardwareIo for StandInHand {
    type Measurements = inhand::InHandMeasurements;
    type Command = inhand::InHandCommand;
    fn read(&mut self, t_ns: i64) -> Self::Measurements {
        self.log.now_ns = t_ns;
        self.qd += self.torque / 3e-4 * DT;
        self.q += self.qd * DT;
        // Rotating starts after the controller's 20 ms of grasping.
        let quarter = core::f64::consts::FRAC_PI_2;
        let turned = (15.0 * ((t_ns - 20_000_000).max(0) as f64 * 1e-9)).min(quarter);
        let theta = turned - quarter * (turned / quarter).round();
        Self::Measurements { joints: self.q, camera: Some(ObjectEstimate { t_ns, x: 0.104, y: 0.0, theta }) }
    }
    fn write(&mut self, command: &Self::Command) {
        self.torque = command.torque;
        self.log.saw(command.phase);
    }
}

/// The arm: it tracks the reference exactly; the camera sees the object in the gripper
/// at 30 fps.
struct StandInArm {
    m: throwcatch::ThrowCatchMeasurements,
    object: Isometry3<f64>,
    log: PhaseLog<throwcatch::Phase>,
}

impl HardwareIo for StandInArm {
    type Measurements = throwcatch::ThrowCatchMeasurements;
    type Command = throwcatch::ThrowCatchCommand;
    fn read(&mut self, t_ns: i64) -> Self::Measurements {
        self.log.now_ns = t_ns;
        self.m.camera = Some(PoseEstimate { t_ns: t_ns - t_ns % 33_333_333, pose: self.object });
        self.m
    }
    fn write(&mut self, command: &Self::Command) {
        self.m.q = command.reference.q;
        self.m.qd = command.reference.qd;
        self.log.saw(command.phase);
    }
}

/// The gripper: its motors hold the approach until a collision 60 ms in deflects one.
struct StandInGripper {
    approach: Encoders,
    log: PhaseLog<scoop::ScoopPhase>,
}

impl HardwareIo for StandInGripper {
    type Measurements = Encoders;
    type Command = scoop::ScoopCommand;
    fn read(&mut self, t_ns: i64) -> Encoders {
        self.log.now_ns = t_ns;
        let hit = if t_ns >= 60_000_000 { 0.05 } else { 0.0 };
        self.approach + Encoders::new(0.0, hit, 0.0, 0.0)
    }
    fn write(&mut self, command: &Self::Command) {
        self.log.saw(command.phase);
    }
}

/// Runs `controller` in front of `io` at 1 kHz for `duration_ns` on the wall clock and
/// prints what happened; `log` reads the stand-in's phase log afterwards.
fn run<C, H>(name: &str, controller: C, io: H, duration_ns: u64, log: impl Fn(&H) -> Vec<String>)
where
    C: Controller,
    C::Phase: Debug,
    H: HardwareIo<Measurements = C::Measurements, Command = C::Command>,
{
    let mut task = ControllerTask::new(controller, io);
    let mut lp = Loop::new(LoopConfig::default()).expect("a default loop");
    let spec = TaskSpec::new(name, Rate::from_hz(1000).expect("1 kHz")).budget_ns(500_000);
    lp.add_task(spec.policy(OverrunPolicy::LIBFRANKA)).expect("one task");
    let summary = lp.run(&mut WallClock::new(WallConfig::default()), duration_ns, &mut (), &mut [&mut task]);
    let stats = lp.stats(0).expect("one task");
    println!(
        "{name}: stop {:?} after {} runs; phase now {:?}",
        summary.map(|s| s.stop),
        stats.runs,
        task.controller().phase()
    );
    if let Some(e) = task.error() {
        println!("  controller error: {e}");
    }
    println!("  phases entered (ms): {}", log(task.io()).join(", "));
    println!(
        "  wake-up latency p50 {} us, p99 {} us, max {} us; compute p50 {} us, p99 {} us; overruns {}, late wake-ups {}",
        stats.latency.quantile(0.5) / 1000,
        stats.latency.quantile(0.99) / 1000,
        stats.latency.max() / 1000,
        stats.compute.quantile(0.5) / 1000,
        stats.compute.quantile(0.99) / 1000,
        stats.overruns,
        stats.late_wakeups
    );
}

fn entered<P: Debug>(log: &PhaseLog<P>) -> Vec<String> {
    log.entered.iter().map(|(t, p)| format!("{:?} at {:.1}", p, *t as f64 * 1e-6)).collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let strategy = std::env::args().nth(1).unwrap_or_else(|| "inhand".to_owned());
    match strategy.as_str() {
        "inhand" => {
            let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
            let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow())?;
            let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow())?;
            let q = Vector4::new(ql[0], ql[1], qr[0], qr[1]);
            let hand = StandInHand { q, qd: HandJoints::zeros(), torque: HandJoints::zeros(), log: PhaseLog::new() };
            let controller = InHandController::new(InHandConfig::paper(0.0502))?;
            run("inhand", controller, hand, 300_000_000, |h| entered(&h.log));
        }
        "throwcatch" => {
            let chain = vx300s::chain();
            let config = ThrowCatchConfig::default();
            let guess = JointVector::from_column_slice(&[0.0, 0.3, 0.9, 0.0, -1.2, 0.0, 0.0, 0.0]);
            let start = config.release_position - nalgebra::Vector3::new(0.0, 0.0, 0.10);
            let q0 = chain.ik(&start, Some(&nalgebra::Matrix3::identity()), &guess, &IkOptions::default())?.q;
            let (p, r) = chain.forward_kinematics(&q0)?;
            let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
            let object = Isometry3::from_parts(Translation3::from(p), rotation);
            let m = throwcatch::ThrowCatchMeasurements { q: q0, qd: JointVector::zeros(), camera: None };
            let arm = StandInArm { m, object, log: PhaseLog::new() };
            run("throwcatch", ThrowCatchController::new(chain, config)?, arm, 1_000_000_000, |h| entered(&h.log));
        }
        "scoop" => {
            let plan = ScoopPlan::new(&ScoopConfig::default())?;
            let gripper = StandInGripper { approach: *plan.approach(), log: PhaseLog::new() };
            run("scoop", ScoopController::new(plan)?, gripper, 600_000_000, |h| entered(&h.log));
        }
        other => return Err(format!("unknown strategy {other:?}: inhand, throwcatch or scoop").into()),
    }
    Ok(())
}
