//! In-hand regrasp by rolling, releasing and catching a cube ("Dynamic In-Hand Regrasping Using a
//! High-Speed Robot Hand and High-Speed Vision").

mod config;
mod controller;
mod measurements;
mod phase;

pub use config::{CatchTrigger, InHandConfig};
pub use controller::{InHandCommand, InHandController, InHandDiagnostics};
pub use measurements::{HandJoints, InHandMeasurements, ObjectEstimate};
pub use phase::Phase;
