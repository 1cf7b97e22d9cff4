//! The object's pose from the fingers' kinematics alone: with point contacts and no slip
//! (the paper's assumption, section 3.2) the fingertip centres in contact move with the
//! object, so the rigid motion that best carries their positions at registration onto
//! their positions now (Kabsch, an SVD of a 3 x 3 matrix) is the object's motion.

use nalgebra::{Matrix3, Vector3};

/// The rotation `R` and translation `t` minimising `sum |R a_i + t - p_i|²` over the
/// first `n` (>= 3, non-collinear) pairs; `None` when the points are degenerate.
pub fn rigid_fit(anchors: &[Vector3<f64>; 4], points: &[Vector3<f64>; 4], n: usize) -> Option<(Matrix3<f64>, Vector3<f64>)> {
    if n < 3 {
        return None;
    }
    let inv = 1.0 / n as f64;
    let (mut ca, mut cp) = (Vector3::zeros(), Vector3::zeros());
    for k in 0..n {
        ca += anchors[k] * inv;
        cp += points[k] * inv;
    }
    let mut h = Matrix3::zeros();
    for k in 0..n {
        h += (anchors[k] - ca) * (points[k] - cp).transpose();
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let mut d = Matrix3::identity();
    if (vt.transpose() * u.transpose()).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = vt.transpose() * d * u.transpose();
    if !r.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some((r, cp - r * ca))
}
