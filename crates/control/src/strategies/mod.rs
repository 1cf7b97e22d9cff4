//! The regrasping strategies, one folder each, every one a [`Controller`](crate::Controller)
//! with a small public face (its config, measurements, command, phase, error and
//! controller):
//!
//! * [`inhand`]: rotate, release and catch a cube in a two-finger hand ("Dynamic In-Hand
//!   Regrasping Using a High-Speed Robot Hand and High-Speed Vision").
//! * [`throwcatch`]: throw the object straight up and catch it at the apex with a changed
//!   grasp ("Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist
//!   Robotic System").
//! * [`scoop`]: slam a direct-drive gripper onto a thin object and scoop it ("High-Speed
//!   Scooping through Dynamic Manipulation: Model and Practice", Cha, Lee, Seo).
//! * [`fourfinger`]: a four-finger hand hands its grasp from one finger to another by
//!   shifting the grasping force ("Regrasping Control by Multi-fingered Robot Hand").
//! * [`spin`]: spin a disk by a move learned from demonstration and catch it at a target
//!   angle timed by vision ("Nonprehensile Manipulation for Rapid Object Spinning via
//!   Multisensory Learning from Demonstration"), and its finger-gaiting baseline.
//!
//! A new strategy is one more folder here implementing the trait with the shared laws
//! (computed torque, dynamics, impedance, joint servo, rate estimator) of the crate, its
//! failures its own error type there (the trait's `Error`, a
//! [`StrategyError`](crate::StrategyError)): no shared file lists it.

pub mod fourfinger;
pub mod inhand;
pub mod scoop;
pub mod spin;
pub mod throwcatch;
