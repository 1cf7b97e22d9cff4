//! Damped-least-squares inverse kinematics of the tip (Wampler / Nakamura: dq = Jᵀ(J Jᵀ
//! + λ² I)⁻¹ e), allocation-free, clamped to the joint ranges.

use nalgebra::{Matrix3, Matrix6, Rotation3, SMatrix, Vector3, Vector6};

use super::chain::{JointVector, SerialChain};
use super::error::{ChainError, ChainResult, finite_entries};

/// Settings of [`SerialChain::ik`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Iterations before giving up.
    pub max_iterations: usize,
    /// Stop when the error norm (m, and rad for the orientation) is below this.
    pub tolerance: f64,
    /// λ of the damped least squares: larger is steadier near singularities, slower.
    pub damping: f64,
    /// Largest joint step per iteration (rad or m), so that far targets do not overshoot.
    pub max_step: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self { max_iterations: 200, tolerance: 1e-10, damping: 1e-3, max_step: 0.5 }
    }
}

/// What [`SerialChain::ik`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Joint values reaching the target.
    pub q: JointVector,
    /// Iterations taken.
    pub iterations: usize,
    /// Final error norm.
    pub residual: f64,
}

impl IkOptions {
    fn validate(&self) -> ChainResult<()> {
        let checks = [("tolerance", self.tolerance), ("damping", self.damping), ("max_step", self.max_step)];
        for (name, value) in checks {
            if !(value.is_finite() && value > 0.0) {
                return Err(ChainError::InvalidParameter { name, value, requirement: "finite and > 0" });
            }
        }
        // Bounded above so that a call always ends (2^62 iterations would take years).
        if self.max_iterations == 0 || self.max_iterations > MAX_IK_ITERATIONS {
            return Err(ChainError::InvalidParameter {
                name: "max_iterations",
                value: self.max_iterations as f64,
                requirement: "in [1, 100000] (MAX_IK_ITERATIONS)",
            });
        }
        Ok(())
    }
}

/// The most damped-least-squares iterations one call may ask for.
pub const MAX_IK_ITERATIONS: usize = 100_000;

impl SerialChain {
    /// Joint values that put the tip at `target_pos` (world, m) and, when given, at
    /// orientation `target_rot` (world), starting from `q0`.
    ///
    /// The orientation error is the rotation vector of `target_rot * rotᵀ`. Each step is
    /// scaled so that no joint moves more than `max_step`, and joints stay within their
    /// ranges. Fails with [`ChainError::IkNotConverged`] when the error is still above
    /// the tolerance after `max_iterations`.
    pub fn ik(
        &self,
        target_pos: &Vector3<f64>,
        target_rot: Option<&Matrix3<f64>>,
        q0: &JointVector,
        options: &IkOptions,
    ) -> ChainResult<IkSolution> {
        options.validate()?;
        finite_entries("target_pos", target_pos.as_slice(), 3)?;
        if let Some(r) = target_rot {
            finite_entries("target_rot", r.as_slice(), 9)?;
            let deviation = (r.transpose() * r - Matrix3::identity()).abs().max();
            if deviation > 1e-6 || r.determinant() < 0.0 {
                return Err(ChainError::InvalidParameter {
                    name: "target_rot (deviation from a rotation matrix)",
                    value: deviation,
                    requirement: "a proper rotation (orthonormal within 1e-6, det +1)",
                });
            }
        }
        self.check_state("q0", q0)?;
        let n = self.dof();
        let mut q = *q0;
        self.clamp_to_range(&mut q);
        let lambda2 = options.damping * options.damping;
        let mut residual = f64::INFINITY;
        for iteration in 0..=options.max_iterations {
            let (pos, rot) = self.forward_kinematics(&q)?;
            let ep = target_pos - pos;
            let eo = match target_rot {
                Some(r) => rotation_vector(&(r * rot.transpose())),
                None => Vector3::zeros(),
            };
            residual = (ep.norm_squared() + eo.norm_squared()).sqrt();
            if residual <= options.tolerance {
                return Ok(IkSolution { q, iterations: iteration, residual });
            }
            if iteration == options.max_iterations {
                break;
            }
            let jac = self.jacobian(&q)?;
            let dq: JointVector = if target_rot.is_some() {
                let e = Vector6::new(ep.x, ep.y, ep.z, eo.x, eo.y, eo.z);
                let a: Matrix6<f64> = jac * jac.transpose() + Matrix6::identity() * lambda2;
                let y = a.cholesky().map(|c| c.solve(&e)).unwrap_or_else(Vector6::zeros);
                jac.transpose() * y
            } else {
                let jp: SMatrix<f64, 3, { super::chain::MAX_DOF }> = jac.fixed_rows::<3>(0).into_owned();
                let a = jp * jp.transpose() + Matrix3::identity() * lambda2;
                let y = a.cholesky().map(|c| c.solve(&ep)).unwrap_or_else(Vector3::zeros);
                jp.transpose() * y
            };
            let largest = dq.iter().take(n).fold(0.0_f64, |m, x| m.max(x.abs()));
            if !largest.is_finite() || dq.iter().take(n).any(|x| !x.is_finite()) {
                // A target near 1e308 m overflows the step (to inf, or NaN, which max
                // skips): it is out of reach, and taking the step would make q NaN.
                return Err(ChainError::IkNotConverged {
                    residual,
                    iterations: iteration,
                    tolerance: options.tolerance,
                });
            }
            let scale = if largest > options.max_step { options.max_step / largest } else { 1.0 };
            q += dq * scale;
            self.clamp_to_range(&mut q);
        }
        Err(ChainError::IkNotConverged { residual, iterations: options.max_iterations, tolerance: options.tolerance })
    }

    /// Clamps the first `dof` entries of `q` to the joint ranges.
    pub fn clamp_to_range(&self, q: &mut JointVector) {
        for (i, link) in self.links().iter().enumerate() {
            q[i] = q[i].clamp(link.range[0], link.range[1]);
        }
    }
}

/// The rotation vector (axis times angle) of the rotation matrix `r`, accurate for small
/// angles too (an `acos` of the trace loses half the digits there).
pub fn rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5;
    let sin = s.norm();
    let cos = (r.trace() - 1.0) * 0.5;
    if cos < -0.99 {
        // Near a half turn the skew part vanishes; the trace-based axis is well conditioned.
        return Rotation3::from_matrix_unchecked(*r).scaled_axis();
    }
    let angle = sin.atan2(cos);
    if sin < 1e-300 { s } else { s * (angle / sin) }
}
