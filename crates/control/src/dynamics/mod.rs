//! Rigid-body dynamics of a [`SerialChain`](regrasp_kinematics::serial_chain::SerialChain):
//! recursive Newton-Euler inverse dynamics, the CRBA mass matrix, bias and gravity
//! forces, joint losses (armature, damping, Coulomb friction), and the regressor that
//! makes the torques linear in the dynamic parameters, for identification.
//!
//! What each function includes, compared with MuJoCo:
//!
//! | here | MuJoCo | rigid bodies | armature | damping, friction |
//! |---|---|---|---|---|
//! | [`rnea`] | `mj_rne` | yes | no | no |
//! | [`bias_forces`] | `qfrc_bias` | yes (qdd = 0) | - | no |
//! | [`mass_matrix`] | `mj_fullM` | yes | yes | - |
//! | [`inverse_dynamics`] | `mj_inverse` (no constraints) | yes | yes | yes |
//!
//! All calls are allocation-free and return an error for a NaN input.

mod crba;
mod error;
mod from_rest;
mod joint_forces;
mod parameters;
mod recursion;
mod regressor;
mod rnea;

pub use crba::mass_matrix;
pub use error::{DynamicsError, DynamicsResult};
pub use from_rest::torques_from_rest;
pub use joint_forces::{COULOMB_VELOCITY, bias_forces, coulomb_sign, gravity_forces, inverse_dynamics, joint_losses};
pub use parameters::{
    MAX_PARAMS, PARAMETER_NAMES, PARAMS_PER_LINK, ParameterVector, parameter_vector, with_parameter_vector,
};
pub use regressor::{Regressor, regressor};
pub use rnea::rnea;

pub(crate) use joint_forces::inverse_dynamics_unchecked;
