//! The object's motion from the fingers' kinematics alone (eq. 9, `J_o v = J_f qd`): with
//! point contacts that do not slip, the object's material point at each contact moves
//! with the fingertip's material point there. A hemispherical tip rolls, so the tip's
//! point at the contact moves by `J_lin dq + (J_ang dq) x (c - centre)`, not as the tip's
//! centre. The object's twist over a tick is the least-squares solution over the
//! contacts in the grasp (three or four: nine or twelve equations for six unknowns).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use regrasp_kinematics::cholesky6::Cholesky6;

fn skew(p: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0)
}

/// The object's displacement `[dp; dtheta]` (m, rad) from the displacements `moves[k]`
/// of its material points at `contacts[k]` (from the object's origin), over the first `n`
/// (>= 3, non-collinear) contacts; `None` when they do not determine it.
pub fn object_displacement(contacts: &[Vector3<f64>; 4], moves: &[Vector3<f64>; 4], n: usize) -> Option<Vector6<f64>> {
    if n < 3 {
        return None;
    }
    // J_o,k = [I, -[c_k]x]: the point's displacement for the twist (dp, dtheta). The
    // normal equations sum J_o,kᵀ J_o,k = [[I, -[c]x], [[c]x, |c|² I - c cᵀ]] and
    // J_o,kᵀ m_k = [m_k; c_k x m_k], written out.
    let (mut sum_c, mut sum_m, mut sum_cm, mut rotational) =
        (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), Matrix3::zeros());
    for k in 0..n {
        let (c, m) = (&contacts[k], &moves[k]);
        sum_c += c;
        sum_m += m;
        sum_cm += c.cross(m);
        rotational += Matrix3::identity() * c.norm_squared() - c * c.transpose();
    }
    let s = skew(&sum_c);
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * n as f64));
    a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&rotational);
    let b = Vector6::new(sum_m.x, sum_m.y, sum_m.z, sum_cm.x, sum_cm.y, sum_cm.z);
    let x = Cholesky6::new(&a)?.solve(&b);
    if x.iter().all(|v| v.is_finite()) { Some(x) } else { None }
}
