//! Grasp mechanics of three point contacts with friction, after Yoshikawa and Nagai as
//! "Regrasping Control by Multi-fingered Robot Hand" uses it (sections 3-5):
//!
//! * [`ThreeContactGrasp`]: the grasp map `J_o` (eqs. 4-9, `T = J_oᵀ F`), the
//!   grasping-force basis `B_g` (`J_oᵀ B_g = 0`, eq. 12), the manipulating-force basis
//!   `B_m` and `F_m = B_m (J_oᵀ B_m)⁻¹ T` (eqs. 13-15), and the exact split of a
//!   measured force into grasping and manipulating parameters.
//! * [`friction_angle`] and [`in_friction_cone`]: the static-friction test of eq. 10.
//! * [`WeightedGrasp`]: the same forces and split for one set of weights, factorised
//!   once (closed forms; what a control tick uses).
//! * [`decompose_along`]: eq. 22, a fingertip force along three inter-contact
//!   directions.
//!
//! Forces are those the fingers apply to the object, in the base (world) frame; contact
//! positions are taken from the object's origin. Fixed-size storage, no allocation.
//!
//! # Choices where the paper is silent
//!
//! * `B_g`: one column per pair of contacts (i, j) in the order (0, 1), (0, 2), (1, 2):
//!   contact i pushes along the unit vector from i to j and contact j along its opposite,
//!   so `h_g >= 0` squeezes.
//! * `B_m = W J_o`, `W = diag(w_i I_3)` with positive weights: each contact carries the
//!   object's load in proportion to its weight (the experiment uses each contact's share
//!   of the grasping force, its friction capacity). With equal weights `F_m` is the
//!   least-norm force giving `T`, orthogonal to every grasping force.

mod error;
mod friction;
mod pair_decomposition;
mod three_contact;
mod weighted_grasp;

pub use error::{GraspError, GraspResult};
pub use friction::{friction_angle, in_friction_cone};
pub use pair_decomposition::{DirectionBasis, decompose_along};
pub use three_contact::{ContactForces, GraspMap, GraspingBasis, ManipulatingBasis, PAIRS, ThreeContactGrasp, Wrench};
pub use weighted_grasp::{MIN_PAIR_GRAM_DET, WeightedGrasp};
