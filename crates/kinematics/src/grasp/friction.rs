//! The static-friction condition of eq. 10: a contact force inside the friction cone.

use nalgebra::Vector3;

use super::error::{GraspError, GraspResult, finite_all};

/// The angle (rad) between the force `f` a finger applies and the inward normal `a` of
/// the object's surface: 0 along the normal, pi/2 tangential. Errors on a non-finite
/// input, a zero force or a zero normal.
pub fn friction_angle(f: &Vector3<f64>, a: &Vector3<f64>) -> GraspResult<f64> {
    finite_all("contact force", f.as_slice())?;
    finite_all("contact normal", a.as_slice())?;
    let (sf, sa) = (f.amax(), a.amax());
    if sf <= 0.0 {
        return Err(GraspError::InvalidParameter { name: "|contact force|", value: 0.0, requirement: "> 0" });
    }
    if sa <= 0.0 {
        return Err(GraspError::InvalidParameter { name: "|contact normal|", value: 0.0, requirement: "> 0" });
    }
    // Scaled to unit size first (1e300-sized entries overflow the products), then the
    // atan2 of the tangential and normal parts: accurate near 0 where acos is not.
    let (f, a) = (f / sf, (a / sa).normalize());
    let normal = f.dot(&a);
    let tangential = (f - a * normal).norm();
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
