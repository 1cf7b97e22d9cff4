//! Kinematics for dynamic regrasping.
//!
//! * [`PlanarFinger`]: the planar 2-DoF finger with a hemispherical tip of "Dynamic In-Hand
//!   Regrasping Using a High-Speed Robot Hand and High-Speed Vision"
//!   (Fig. 3): forward kinematics, tip Jacobian, two-link inverse kinematics.
//! * Rolling contact ("Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed
//!   Vision", section 2): the matrix A of eqs. 4-8
//!   ([`PlanarFinger::rolling_jacobian`]), det A in closed form (eq. 11,
//!   [`PlanarFinger::rolling_det`]), the inverse solution of eq. 10
//!   ([`PlanarFinger::rolling_ik`]), rotation in place (eq. 13,
//!   [`PlanarFinger::rotate_in_place`]) and the singular theta2 for a given theta_f
//!   ([`PlanarFinger::singular_theta2`]).
//!
//! * [`serial_chain`]: serial chains of revolute and prismatic joints (a 6-DoF arm) built
//!   from an MJCF body tree: forward kinematics, geometric Jacobian, J̇q̇ and
//!   damped-least-squares IK, plus the links' inertial parameters for the dynamics in
//!   `regrasp-control`.
//!
//! * [`grasp`]: three point contacts with friction ("Regrasping Control by Multi-fingered
//!   Robot Hand"): grasp map, grasping and manipulating forces, friction cone, eq. 22.
//!
//! Everything is f64, SI units and radians, on fixed-size nalgebra types: no call
//! allocates or panics, and every fallible call returns a [`KinematicsError`].
//!
//! # Where this crate departs from the paper
//!
//! The in-hand paper states (section 4.3, Fig. 13) that at theta_f = 90 deg the singular
//! configuration of its finger is theta2 = 7.62 deg. Its own eq. 11,
//! `det A = -(L1 / r) (r sin(theta2 - theta_f) + L2 sin theta2)`, vanishes where
//! `tan theta2 = r sin theta_f / (L2 + r cos theta_f)`; at theta_f = 90 deg that is
//! `atan(r / L2) = atan(0.0085 / 0.0365) = 13.11 deg`. The paper's 7.62 deg equals
//! `atan(r / L1) = atan(0.0085 / 0.0635)`, which looks like L1 written for L2. This
//! crate follows the mathematics (and eq. 11, which the tests check against the
//! numeric determinant of A) and gives 13.11 deg.

pub mod cholesky6;
mod error;
pub mod grasp;
mod planar_finger;
mod rolling_contact;
pub mod serial_chain;

pub use error::{KinematicsError, MAX_ANGLE, Result, angle, finite, finite_joints, finite_state, positive};
pub use planar_finger::{
    DEFAULT_SINGULAR_TOLERANCE, Elbow, FingerGeometry, PAPER_BASE_OFFSET, PAPER_L1, PAPER_L2, PAPER_TIP_RADIUS,
    PlanarFinger, Side,
};
pub use rolling_contact::object_twist;

pub use nalgebra;
