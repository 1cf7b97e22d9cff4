//! Control laws, rigid-body dynamics, trajectories and the regrasping strategies of
//! `regrasp`.
//!
//! * [`Controller`]: the one interface of every strategy (after ros2_control's
//!   `update(time, period)`), run as an rtloop task by [`ControllerTask`].
//! * [`strategies`]: in-hand regrasping, throw and catch, scooping, the four-finger
//!   regrasp and the disk spin, one folder each.
//! * [`dynamics`]: RNEA, CRBA mass matrix, bias forces, joint losses and the
//!   inertial-parameter regressor of a serial chain.
//! * [`computed_torque`]: the computed-torque law (eq. 2 of "Dynamic Regrasping with
//!   Asynchronous Vision Feedback using a Minimalist Robotic System") with torque limits.
//! * [`impedance`]: joint impedance with a rate-bounded stiffness schedule, torque limits,
//!   collision detection from proprioception and the reflex of "High-Speed Scooping
//!   through Dynamic Manipulation: Model and Practice".
//! * [`JointServo`] and [`RateEstimator`]: the shared position servo and rate estimate.
//!
//! The shared laws and checks return [`ControlError`]; a strategy's controller returns its
//! own [`Controller::Error`], and every error says its [`ErrorKind`] through
//! [`StrategyError`]. Nothing here allocates,
//! locks, does I/O or panics inside a tick. With the `serde` feature every config
//! derives `Serialize` and `Deserialize` (unknown fields refused, defaults where the
//! config has them); range checks stay in the configs' `validated()`.

pub mod computed_torque;
mod controller;
mod controller_task;
pub mod dtw;
pub mod dynamics;
mod error;
pub mod impedance;
mod joint_servo;
#[cfg(feature = "serde")]
mod joint_values;
mod phase_enum;
mod rate_estimator;
pub mod strategies;
pub mod tick_laws;

pub use controller::Controller;
pub use controller_task::{CONTROLLER_ERROR_CODE, ControllerTask, HardwareIo};
pub use error::{ControlError, ErrorKind, Result, StrategyError, in_range, measured, non_negative, positive};
pub use joint_servo::{JointServo, ServoGains};
pub use rate_estimator::RateEstimator;
