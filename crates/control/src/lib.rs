//! Control laws, rigid-body dynamics, trajectories and the strategy phase machines of
//! `regrasp`.
//!
//! Controllers follow one interface, after ros2_control and robosuite: construct from a
//! validated config, `reset`, then `update(t, measurements) -> command` each tick.
//! Nothing here allocates, locks, does I/O or panics inside a tick.

mod error;
pub mod inhand;
mod joint_servo;
mod rate_estimator;

pub use error::{ControlError, Result, in_range, measured, non_negative, positive};
pub use joint_servo::{JointServo, ServoGains};
pub use rate_estimator::RateEstimator;
