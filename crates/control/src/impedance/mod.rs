//! Joint-space impedance control for direct-drive joints (the design's impedance law,
//! "High-Speed Scooping through Dynamic Manipulation: Model and Practice" (Cha, Lee, Seo) section
//! IV-B).
//!
//! * [`ImpedanceLaw`]: `tau = sat(K (q* - q) + D (qd* - qd) + tau_ff)` with per-joint
//!   torque limits, driven by a [`StiffnessSchedule`] whose gains move toward their
//!   target no faster than a [`GainRateLimit`].
//! * [`JointGains`]: stiffness and damping, also from a position-velocity cascade
//!   ([`JointGains::from_cascade`]), the form direct-drive motor drives expose.
//! * [`VelocityEstimator`]: joint velocity from encoder samples.
//! * [`CollisionDetector`]: contact from encoder deviation or motor effort.
//! * [`ReflexController`]: approach with low gains; on collision, command the goal
//!   with step-increased gains.
//!
//! Fixed-size types throughout; no tick allocates, locks or panics, and every bad input
//! is an [`ImpedanceError`] naming the quantity and its value.

mod collision;
mod error;
mod gains;
mod law;
mod reflex;
mod schedule;
mod velocity;

pub use collision::{Collision, CollisionConfig, CollisionDetector, CollisionSignal};
pub use error::{Element, ImpedanceError, Result};
pub use gains::JointGains;
pub use law::{ImpedanceConfig, ImpedanceLaw, ImpedanceOutput, Setpoint, impedance_torque};
pub use reflex::{ReflexConfig, ReflexController, ReflexOutput, ReflexPhase};
pub use schedule::{GainRateLimit, StiffnessSchedule};
pub use velocity::VelocityEstimator;
