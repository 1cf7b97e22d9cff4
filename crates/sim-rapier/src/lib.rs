//! A second physics engine's plants for `regrasp`: rapier3d (f64, enhanced determinism),
//! for cross-checks of the MuJoCo results and pure-Rust closed loops.
//!
//! [`InHandPlant`] is the scene of "Dynamic In-Hand Regrasping Using a High-Speed Robot
//! Hand and High-Speed Vision": apply torques, step to a time, read the joints (for
//! encoders) and the cube's pose, velocity and contacts (ground truth for sensors and
//! the judge).

mod encoders;
mod error;
mod in_hand_judge;
mod in_hand_plant;
mod in_hand_trial;
mod normal_deviates;
mod parameters;
mod planar_camera;

pub use encoders::Encoders;
pub use error::{Result, SimError};
pub use in_hand_judge::{Failure, InHandVerdict, JudgeRules, TruthSample, judge};
pub use in_hand_plant::{CubePose, HandJoints, InHandPlant, MAX_ADVANCE_NS};
pub use in_hand_trial::{InHandTrialOutcome, InHandTrialSetup, Randomization, SCENE_FAULT_CODE, run_trial};
pub use normal_deviates::NormalDeviates;
pub use parameters::{ContactParameters, Cube, HandParameters};
pub use planar_camera::{CameraParameters, PlanarCamera, wrap_quarter};
