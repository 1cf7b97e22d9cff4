//! A new strategy written only against the crate's public API: one joint driven by the
//! impedance law to a target, as a `Controller` with its own error type (its failures
//! beside the shared checks it runs, sorted by their `ErrorKind`), run by the generic
//! `ControllerTask` on rtloop's simulated clock in lockstep with a small 1-DoF plant (a
//! rotor with inertia and viscous friction, integrated here). Nothing in the crate's
//! sources names it. Judged from the plant's ground truth: the joint reaches the target
//! within a tolerance and settles there, and a joint driven past its travel stops the
//! loop with the strategy's own error. The oracle is the plant's own state and the
//! closed-form behaviour of a damped second-order system, not the controller.

use std::cell::RefCell;
use std::rc::Rc;

use nalgebra::SVector;
use regrasp_control::impedance::{GainRateLimit, ImpedanceConfig, ImpedanceError, ImpedanceLaw, JointGains, Setpoint};
use regrasp_control::{ControlError, Controller, ControllerTask, ErrorKind, HardwareIo, StrategyError, measured};
use regrasp_rtloop::{Loop, LoopConfig, Period, Plant, Rate, SimClock, Stop, TaskOutcome, TaskSpec};

type V1 = SVector<f64, 1>;

/// The plug-in strategy's config.
#[derive(Debug, Clone, Copy)]
struct ReachConfig {
    target: f64,
    stiffness: f64,
    damping: f64,
    torque_limit: f64,
    /// The joint's travel either side of zero (rad): the target must lie within it, and a
    /// joint beyond it is a fault.
    travel: f64,
    /// Within this of the target (rad) and slower than `settle_speed` (rad/s) for
    /// `settle_ticks` ticks in a row: settled.
    tolerance: f64,
    settle_speed: f64,
    settle_ticks: u32,
}

/// The plug-in strategy's errors: its own failures, and the shared checks it runs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum ReachError {
    /// From a shared check (a non-finite measurement, ...).
    #[error(transparent)]
    Control(#[from] ControlError),
    /// From the impedance law: its gains, limits and setpoint, its time.
    #[error(transparent)]
    Law(#[from] ImpedanceError),
    /// The target lies outside the joint's travel.
    #[error("target = {target} rad is outside the joint's travel [-{travel}, {travel}] rad")]
    TargetOutOfTravel { target: f64, travel: f64 },
    /// The joint went past its travel (the motor drives it the wrong way, say).
    #[error("the joint is at {q} rad, beyond its travel of {travel} rad: stopped")]
    BeyondTravel { q: f64, travel: f64 },
}

impl StrategyError for ReachError {
    fn kind(&self) -> ErrorKind {
        match *self {
            Self::Control(ref e) => e.kind(),
            Self::Law(ref e) => e.kind(),
            Self::TargetOutOfTravel { target, travel } => {
                ErrorKind::OutOfReach { name: "target", value: target, min: -travel, max: travel }
            }
            Self::BeyondTravel { .. } => ErrorKind::Failed,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ReachPhase {
    Moving,
    Settled,
}

#[derive(Debug, Clone, Copy)]
struct Encoder {
    q: f64,
    qd: f64,
}

#[derive(Debug, Clone, Copy)]
struct Torque(f64);

struct Reach {
    config: ReachConfig,
    law: ImpedanceLaw<1>,
    phase: ReachPhase,
    still: u32,
}

impl Reach {
    fn new(config: ReachConfig) -> Result<Self, ReachError> {
        let gains = JointGains::new(V1::new(config.stiffness), V1::new(config.damping))?;
        let limits = ImpedanceConfig::new(V1::new(config.torque_limit), GainRateLimit::unbounded())?;
        let law = ImpedanceLaw::new(limits, gains, Setpoint::hold(V1::new(config.target))?);
        Ok(Self { config, law, phase: ReachPhase::Moving, still: 0 })
    }
}

impl Controller for Reach {
    type Config = ReachConfig;
    type Measurements = Encoder;
    type Command = Torque;
    type Phase = ReachPhase;
    type Error = ReachError;

    fn config(&self) -> &ReachConfig {
        &self.config
    }
    fn reset(&mut self, _t_ns: i64, m: &Encoder) -> Result<(), ReachError> {
        measured("q", m.q)?;
        let (target, travel) = (self.config.target, self.config.travel);
        if target.abs() > travel {
            return Err(ReachError::TargetOutOfTravel { target, travel });
        }
        let gains = *self.law.gains();
        self.law.reset(gains, Setpoint::hold(V1::new(self.config.target))?);
        self.phase = ReachPhase::Moving;
        self.still = 0;
        Ok(())
    }
    fn update(&mut self, t_ns: i64, _period: Period, m: &Encoder) -> Result<Torque, ReachError> {
        if m.q.abs() > self.config.travel {
            return Err(ReachError::BeyondTravel { q: m.q, travel: self.config.travel });
        }
        let out = self.law.update(t_ns as f64 * 1e-9, &V1::new(m.q), &V1::new(m.qd))?;
        let near = (m.q - self.config.target).abs() < self.config.tolerance && m.qd.abs() < self.config.settle_speed;
        self.still = if near { self.still + 1 } else { 0 };
        if self.still >= self.config.settle_ticks {
            self.phase = ReachPhase::Settled;
        }
        Ok(Torque(out.torque[0]))
    }
    fn phase(&self) -> ReachPhase {
        self.phase
    }
}

/// The plant's ground truth: a rotor, J qdd = tau - b qd, integrated at 10 kHz.
#[derive(Debug, Default, Clone, Copy)]
struct Rotor {
    q: f64,
    qd: f64,
    torque: f64,
    max_overshoot: f64,
}

const INERTIA: f64 = 0.01;
const FRICTION: f64 = 0.02;
const SUBSTEP_NS: u64 = 100_000;

struct RotorPlant(Rc<RefCell<Rotor>>, f64);

impl Plant for RotorPlant {
    fn advance(&mut self, from_ns: u64, to_ns: u64) -> TaskOutcome {
        let mut r = self.0.borrow_mut();
        for _ in 0..(to_ns - from_ns) / SUBSTEP_NS {
            let dt = SUBSTEP_NS as f64 * 1e-9;
            let qdd = (r.torque - FRICTION * r.qd) / INERTIA;
            r.qd += qdd * dt;
            r.q += r.qd * dt;
            r.max_overshoot = r.max_overshoot.max(r.q - self.1);
        }
        TaskOutcome::Continue
    }
}

/// The hardware face of the rotor: an encoder and a motor.
struct RotorIo(Rc<RefCell<Rotor>>);

impl HardwareIo for RotorIo {
    type Measurements = Encoder;
    type Command = Torque;
    fn read(&mut self, _t_ns: i64) -> Encoder {
        let r = self.0.borrow();
        Encoder { q: r.q, qd: r.qd }
    }
    fn write(&mut self, command: &Torque) {
        self.0.borrow_mut().torque = command.0;
    }
}

const TARGET: f64 = 0.8;

fn config() -> ReachConfig {
    // Critically damped with J = 0.01: D = 2 sqrt(K J) - b = 0.18 for K = 1.
    ReachConfig {
        target: TARGET,
        stiffness: 1.0,
        damping: 0.18,
        torque_limit: 2.0,
        travel: 1.5,
        tolerance: 0.005,
        settle_speed: 0.01,
        settle_ticks: 50,
    }
}

/// Runs the strategy for up to `duration_ns` at 1 kHz; returns the stop, the rotor and
/// the controller's phase.
fn run(config: ReachConfig, duration_ns: u64) -> (Stop, Rotor, ReachPhase) {
    let rotor = Rc::new(RefCell::new(Rotor::default()));
    let mut task = ControllerTask::new(Reach::new(config).unwrap(), RotorIo(rotor.clone()))
        .finish_when(|phase| phase == ReachPhase::Settled);
    let mut plant = RotorPlant(rotor.clone(), config.target);
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("reach", Rate::from_hz(1000).unwrap())).unwrap();
    let summary = lp.run(&mut SimClock::new(), duration_ns, &mut plant, &mut [&mut task]).unwrap();
    assert!(task.error().is_none(), "{:?}", task.error());
    let phase = task.controller().phase();
    let truth = *rotor.borrow();
    (summary.stop, truth, phase)
}

#[test]
fn the_joint_reaches_the_target_and_settles_by_ground_truth() {
    let (stop, rotor, phase) = run(config(), 5_000_000_000);
    assert_eq!(phase, ReachPhase::Settled);
    assert!(matches!(stop, Stop::Finished { task: Some(0) }), "{stop:?}");
    assert!((rotor.q - TARGET).abs() < 0.005, "q = {}", rotor.q);
    assert!(rotor.qd.abs() < 0.01, "qd = {}", rotor.qd);
    // Critically damped (omega_n = 10 rad/s): settles to 0.6 % in under a second, and a
    // 1 kHz sampled law overshoots by well under a millimetre-radian.
    assert!(rotor.max_overshoot < 1e-3, "overshoot {}", rotor.max_overshoot);
}

#[test]
fn a_wrong_sign_or_a_lost_gain_fails_the_judge() {
    // Negative stiffness is refused by the law's own checks ...
    assert!(Reach::new(ReachConfig { stiffness: -1.0, ..config() }).is_err());
    // ... and a target the law is not told about (zero stiffness) is never reached.
    let (stop, rotor, phase) = run(ReachConfig { stiffness: 0.0, ..config() }, 2_000_000_000);
    assert_eq!(stop, Stop::Duration);
    assert_eq!(phase, ReachPhase::Moving);
    assert!((rotor.q - TARGET).abs() > 0.5, "q = {}", rotor.q);
    // A torque of the wrong sign (the motor wired backwards) drives the joint away, past
    // its travel: the strategy's own error stops the loop.
    let rotor = Rc::new(RefCell::new(Rotor::default()));
    struct Backwards(RotorIo);
    impl HardwareIo for Backwards {
        type Measurements = Encoder;
        type Command = Torque;
        fn read(&mut self, t_ns: i64) -> Encoder {
            self.0.read(t_ns)
        }
        fn write(&mut self, command: &Torque) {
            self.0.write(&Torque(-command.0));
        }
    }
    let mut task = ControllerTask::new(Reach::new(config()).unwrap(), Backwards(RotorIo(rotor.clone())))
        .finish_when(|phase| phase == ReachPhase::Settled);
    let mut plant = RotorPlant(rotor.clone(), TARGET);
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("reach", Rate::from_hz(1000).unwrap())).unwrap();
    let summary = lp.run(&mut SimClock::new(), 2_000_000_000, &mut plant, &mut [&mut task]).unwrap();
    assert!(matches!(summary.stop, Stop::Fault(_)), "{:?}", summary.stop);
    assert!(rotor.borrow().q < -1.5, "q = {}", rotor.borrow().q);
    let error = task.error().expect("the strategy's error is kept");
    assert!(matches!(error, ReachError::BeyondTravel { travel: 1.5, .. }), "{error}");
    assert_eq!(error.kind(), ErrorKind::Failed);
}

#[test]
fn a_target_outside_the_travel_refuses_the_start_with_its_range() {
    let rotor = Rc::new(RefCell::new(Rotor::default()));
    let config = ReachConfig { target: 2.0, ..config() };
    let mut task = ControllerTask::new(Reach::new(config).unwrap(), RotorIo(rotor.clone()));
    let mut plant = RotorPlant(rotor.clone(), config.target);
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("reach", Rate::from_hz(1000).unwrap())).unwrap();
    let summary = lp.run(&mut SimClock::new(), 10_000_000, &mut plant, &mut [&mut task]).unwrap();
    assert!(matches!(summary.stop, Stop::Fault(_)), "{:?}", summary.stop);
    let error = task.error().expect("the reset's error is kept");
    assert_eq!(error, &ReachError::TargetOutOfTravel { target: 2.0, travel: 1.5 });
    assert_eq!(error.to_string(), "target = 2 rad is outside the joint's travel [-1.5, 1.5] rad");
    assert_eq!(error.kind(), ErrorKind::OutOfReach { name: "target", value: 2.0, min: -1.5, max: 1.5 });
    // Refused at the first run: no command ever reached the motor.
    assert_eq!((rotor.borrow().q, rotor.borrow().torque), (0.0, 0.0));
}

#[test]
fn a_controller_error_is_a_safe_stop_that_keeps_the_error() {
    let rotor = Rc::new(RefCell::new(Rotor { q: f64::NAN, ..Rotor::default() }));
    let mut task = ControllerTask::new(Reach::new(config()).unwrap(), RotorIo(rotor.clone()));
    let mut lp = Loop::new(LoopConfig::default()).unwrap();
    lp.add_task(TaskSpec::new("reach", Rate::from_hz(1000).unwrap())).unwrap();
    let summary = lp.run(&mut SimClock::new(), 10_000_000, &mut (), &mut [&mut task]).unwrap();
    assert!(matches!(summary.stop, Stop::Fault(_)), "{:?}", summary.stop);
    let error = task.error().expect("the error is kept");
    assert!(matches!(error, ReachError::Control(ControlError::NonFiniteMeasurement { name: "q", .. })), "{error}");
    assert!(error.to_string().contains("q must be finite, got NaN"));
    assert_eq!(error.kind(), ErrorKind::InvalidInput);
}
