//! The computed-torque law of "Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System", eq. 2, with torque limits:
//!
//! ```text
//! u = H̃(q) (q̈d + Kd (q̇d - q̇) + Kp (qd - q)) + C̃(q, q̇) q̇ + g̃(q)  [+ b̃ q̇ + f̃c sgn(q̇)]
//! ```
//!
//! clipped to `±torque_limit` per joint. H̃, C̃ and g̃ come from the controller's own model
//! of the arm, an identified [`SerialChain`] rather than the simulator's truth; its
//! damping and friction are compensated too unless `compensate_losses` is off. The law
//! is one RNEA pass (`H̃ y + C̃ q̇ + g̃ = rnea(q, q̇, y) + armature y`), no mass matrix.
//!
//! It reads measurements only (joint positions and velocities from the encoders) and
//! is a pure function of them and the reference: the phase machine that feeds it the
//! planned trajectory lives with the strategy.

use regrasp_kinematics::serial_chain::{JointVector, SerialChain, finite_entries};

use crate::dynamics::{DynamicsError, DynamicsResult, inverse_dynamics_unchecked};

/// Gains and limits of [`ComputedTorque`]; entries past the model's `dof` are ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorqueConfig {
    /// Diagonal of Kp (1/s^2), >= 0.
    pub kp: JointVector,
    /// Diagonal of Kd (1/s), >= 0.
    pub kd: JointVector,
    /// Largest torque magnitude per joint (N m or N), > 0; the actuators' force range.
    pub torque_limit: JointVector,
    /// Add the model's damping and Coulomb friction to the command.
    pub compensate_losses: bool,
}

/// Measured joint state (encoders).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState {
    pub q: JointVector,
    pub qd: JointVector,
}

/// Desired joint trajectory at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReference {
    pub q: JointVector,
    pub qd: JointVector,
    pub qdd: JointVector,
}

/// What the law commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueCommand {
    /// Torques to apply, within the limits.
    pub torque: JointVector,
    /// The law's torques before clipping.
    pub unclipped: JointVector,
    /// Bit `i` set when joint `i` was clipped.
    pub saturated: u8,
}

/// The computed-torque controller over a model of the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorque {
    model: SerialChain,
    config: ComputedTorqueConfig,
}

impl ComputedTorque {
    /// A controller using `model` (H̃, C̃, g̃), validated: gains finite and >= 0, limits
    /// finite and > 0.
    pub fn new(model: SerialChain, config: ComputedTorqueConfig) -> DynamicsResult<Self> {
        let n = model.dof();
        finite_entries("kp", config.kp.as_slice(), n)?;
        finite_entries("kd", config.kd.as_slice(), n)?;
        finite_entries("torque_limit", config.torque_limit.as_slice(), n)?;
        for i in 0..n {
            for (name, value, ok, requirement) in [
                ("kp", config.kp[i], config.kp[i] >= 0.0, ">= 0"),
                ("kd", config.kd[i], config.kd[i] >= 0.0, ">= 0"),
                ("torque_limit", config.torque_limit[i], config.torque_limit[i] > 0.0, "> 0"),
            ] {
                if !ok {
                    return Err(DynamicsError::InvalidParameter { name, value, requirement });
                }
            }
        }
        Ok(Self { model, config })
    }

    /// The controller's model of the arm.
    pub fn model(&self) -> &SerialChain {
        &self.model
    }

    /// Gains and limits.
    pub fn config(&self) -> &ComputedTorqueConfig {
        &self.config
    }

    /// The command for the measured `state` and the `reference`. A NaN anywhere is an
    /// error, not a torque.
    pub fn update(&self, state: &JointState, reference: &JointReference) -> DynamicsResult<TorqueCommand> {
        let m = &self.model;
        m.check_state("q", &state.q)?;
        m.check_state("qd", &state.qd)?;
        m.check_state("q_des", &reference.q)?;
        m.check_state("qd_des", &reference.qd)?;
        m.check_state("qdd_des", &reference.qdd)?;
        let c = &self.config;
        let y = reference.qdd
            + c.kd.component_mul(&(reference.qd - state.qd))
            + c.kp.component_mul(&(reference.q - state.q));
        let mut unclipped = inverse_dynamics_unchecked(m, &state.q, &state.qd, &y);
        if !c.compensate_losses {
            for (i, link) in m.links().iter().enumerate() {
                unclipped[i] -=
                    link.joint.damping * state.qd[i] + link.joint.friction * crate::dynamics::coulomb_sign(state.qd[i]);
            }
        }
        // Finite measurements near 1e300 overflow the law: an error, never a NaN torque.
        regrasp_kinematics::serial_chain::no_overflow("unclipped torque", unclipped.as_slice(), m.dof())?;
        let mut torque = JointVector::zeros();
        let mut saturated = 0u8;
        for i in 0..m.dof() {
            let limit = c.torque_limit[i];
            torque[i] = unclipped[i].clamp(-limit, limit);
            if torque[i] != unclipped[i] {
                saturated |= 1 << i;
            }
        }
        Ok(TorqueCommand { torque, unclipped, saturated })
    }
}
