//! Regrasping by shifting the grasping force from one finger to another ("Regrasping
//! Control by Multi-fingered Robot Hand"): a four-finger, 13-joint hand holds an object
//! with three fingers and hands the grasp to another three, either at once or by the
//! linear shift of the grasping parameters (eqs. 20-21).
//!
//! * [`FourFingerHand`]: the hand's four chains (thumb 4 joints, three fingers 3).
//! * [`FourFingerConfig`]: the parameters (defaults from the paper where it gives them).
//! * [`FourFingerController`]: the pose PID, the linearising compensator, the grasping-
//!   and manipulating-force laws and the regrasp schedule, on the
//!   [`Controller`](crate::Controller) trait.

mod config;
mod controller;
mod error;
mod hand;
mod measurements;
mod phase;
mod pose_estimate;
mod schedule;

pub use config::{FourFingerConfig, RegraspMode};
pub use controller::{FourFingerCommand, FourFingerController, JointTorques, MANIPULATING_WEIGHTS};
pub use error::{FourFingerError, Result};
pub use hand::{FINGER_DOF, FINGERS, FIRST_JOINT, FingerState, FourFingerHand, JOINTS, THUMB_OPPOSITION_JOINT};
pub use measurements::FourFingerMeasurements;
pub use phase::FourFingerPhase;
pub use pose_estimate::object_displacement;
pub use schedule::{approach_end, approach_force, load_shares, minimum_jerk, shares};
