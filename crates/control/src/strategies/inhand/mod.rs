//! In-hand regrasp by rolling, releasing and catching a cube ("Dynamic In-Hand Regrasping Using a
//! High-Speed Robot Hand and High-Speed Vision").

mod config;
mod controller;
mod estimator;
mod estimator_config;
mod free_spin;
mod measurements;
mod phase;
mod rolling_rate;
mod tick_history;

pub use config::{CatchTrigger, InHandConfig};
pub use controller::{InHandCommand, InHandController, InHandDiagnostics};
pub use estimator::{AngleEstimator, FrameOutcome, HISTORY_TICKS, Motion};
pub use estimator_config::{Belief, EstimatorConfig};
pub use free_spin::FreeSpin;
pub use measurements::{HandJoints, InHandMeasurements, ObjectEstimate};
pub use phase::Phase;
pub use rolling_rate::rolling_rate;
