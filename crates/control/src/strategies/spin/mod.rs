//! Spinning a disk by a move learned from demonstration, and catching it at a target
//! angle timed by vision ("Nonprehensile Manipulation for Rapid Object Spinning via
//! Multisensory Learning from Demonstration", Shin and Jeon, 2024), with the paper's
//! finger-gaiting baseline.
//!
//! * [`SpinHand`]: the two fingers over the disk and eq. 9's `J(theta)^T F_d`.
//! * [`ProfileTable`]: the learned profile (GMR means) as a fixed-size table.
//! * [`SpinController`]: grasp, wind-up, spin (eq. 9), release, free rotation, catch (eq. 10).
//! * [`GaitingController`]: turns of at most 25 deg with regrasps between them (Table 3).
//! * [`DiskTracker`]: camera frames unwrapped, the rate from successive frames, eq. 10.

mod config;
mod controller;
mod disk_tracker;
mod error;
mod gaiting;
mod hand;
mod measurements;
mod pd;
mod phase;
mod profile;

pub use config::{CatchTiming, GaitingConfig, PdGains, SpinConfig};
pub use controller::{SpinCommand, SpinController};
pub use disk_tracker::DiskTracker;
pub use error::{Result, SpinError};
pub use gaiting::{GaitingCommand, GaitingController};
pub use hand::{HandGeometry, SpinHand};
pub use measurements::{DiskFrame, SpinMeasurements};
pub use pd::JointPd;
pub use phase::{GaitingPhase, SpinPhase};
pub use profile::{MAX_PROFILE_SAMPLES, ProfileData, ProfileSample, ProfileTable};
