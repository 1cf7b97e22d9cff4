//! High-speed scooping of a thin object ("High-Speed Scooping through Dynamic Manipulation: Model
//! and Practice" (Cha, Lee, Seo)): a direct-drive two-digit gripper
//! is slammed onto the surface; on the collision, detected from its own encoders, the
//! thumb strikes under the object at the attack angle alpha while the finger presses on
//! top at distance d, and the gripper closes into a pinch and lifts.
//!
//! * [`FiveBarDigit`]: one digit's coaxial five-bar kinematics.
//! * [`ScoopConfig`]: the parameters (defaults from the paper where it gives them).
//! * [`ScoopPlan`]: the validated task: approach and goal configurations; `alpha` or `d`
//!   the gripper cannot reach is an error naming it and the range it can.
//! * [`ScoopController`]: the phase machine, built on
//!   [`ReflexController`](crate::impedance::ReflexController).

mod config;
mod controller;
mod error;
mod five_bar;
mod phase;
mod plan;

pub use config::{CascadeGains, DigitGeometry, ScoopConfig};
pub use controller::{ArmCommand, Encoders, ScoopCommand, ScoopController};
pub use error::{Result, ScoopError};
pub use five_bar::{FiveBarDigit, link_direction, motor_angles, wrap_angle};
pub use phase::ScoopPhase;
pub use plan::{JOINT_NAMES, ScoopPlan};
