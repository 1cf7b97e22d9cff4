//! The static-friction condition of eq. 10: a contact force inside the friction cone.

use nalgebra::Vector3;

use super::error::{GraspError, GraspResult, finite_all};

/// The angle (rad) between the force `f` a finger applies and the inward normal `a` of
/// the object's surface: 0 along the normal, pi/2 tangential. Errors on a non-finite
/// input, a zero force or a zero normal.
pub fn friction_angle(f: &Vector3<f64>, a: &Vector3<f64>) -> GraspResult<f64> {
    finite_all("contact force", f.as_slice())?;
    finite_all("contact normal", a.as_slice())?;
    let (nf, na) = (f.norm(), a.norm());
    if nf <= 0.0 {
        return Err(GraspError::InvalidParameter { name: "|contact force|", value: nf, requirement: "> 0" });
    }
    if na <= 0.0 {
        return Err(GraspError::InvalidParameter { name: "|contact normal|", value: na, requirement: "> 0" });
    }
    // atan2 of the tangential and normal parts: accurate near 0 where acos is not.
    let normal = f.dot(a) / na;
    let tangential = (f - a * (f.dot(a) / (na * na))).norm();
    Ok(tangential.atan2(normal))
}

/// Eq. 10: `fᵀ a / |f| >= 1 / sqrt(1 + mu²)`, i.e. the friction angle is at most
/// `atan(mu)`.
pub fn in_friction_cone(f: &Vector3<f64>, a: &Vector3<f64>, mu: f64) -> GraspResult<bool> {
    if !(mu.is_finite() && mu >= 0.0) {
        return Err(GraspError::InvalidParameter {
            name: "friction coefficient",
            value: mu,
            requirement: "finite and >= 0",
        });
    }
    Ok(friction_angle(f, a)? <= mu.atan())
}
