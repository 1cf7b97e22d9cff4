//! Control laws, rigid-body dynamics, trajectories and the strategy phase machines of
//! `regrasp`.
//!
//! * [`inhand`]: the rotate-release-catch phase machine of seed 000 over a joint servo.
//! * [`dynamics`]: RNEA, CRBA mass matrix, bias forces, joint losses and the
//!   inertial-parameter regressor of a serial chain.
//! * [`computed_torque`]: the computed-torque law of seed 001 (eq. 2) with torque limits.
//! * [`impedance`]: joint impedance with a rate-bounded stiffness schedule, torque limits,
//!   collision detection from proprioception and the reflex of seed 004.
//! * [`scoop`]: the high-speed scooping phase machine of seed 004 and its five-bar digits.
//! * [`throwcatch`]: seed 001's throw-and-catch regrasp: Algorithm 1, vision feedback
//!   and its phase machine over the computed-torque law.
//!
//! Controllers follow one interface, after ros2_control and robosuite: construct from a
//! validated config, `reset`, then `update(t, measurements) -> command` each tick.
//! Nothing here allocates, locks, does I/O or panics inside a tick.

pub mod computed_torque;
pub mod dynamics;
mod error;
pub mod inhand;
mod joint_servo;
mod rate_estimator;
pub mod throwcatch;

pub use error::{ControlError, Result, in_range, measured, non_negative, positive};
pub use joint_servo::{JointServo, ServoGains};
pub use rate_estimator::RateEstimator;

pub mod impedance;
pub mod scoop;
