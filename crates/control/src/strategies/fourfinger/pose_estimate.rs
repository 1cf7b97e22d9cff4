//! The object's motion from the fingers' kinematics alone (eq. 9, `J_o v = J_f qd`): with
//! point contacts that do not slip, the object's material point at each contact moves
//! with the fingertip's material point there. A hemispherical tip rolls, so the tip's
//! point at the contact moves by `J_lin dq + (J_ang dq) x (c - centre)`, not as the tip's
//! centre. The object's twist over a tick is the least-squares solution over the
//! contacts in the grasp (three or four: nine or twelve equations for six unknowns).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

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
    let mut a = Matrix6::zeros();
    let mut b = Vector6::zeros();
    for k in 0..n {
        // J_o,k = [I, -[c_k]x]: the point's displacement for the twist (dp, dtheta).
        let s = -skew(&contacts[k]);
        let mut j = nalgebra::SMatrix::<f64, 3, 6>::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
        j.fixed_view_mut::<3, 3>(0, 3).copy_from(&s);
        a += j.transpose() * j;
        b += j.transpose() * moves[k];
    }
    let x = a.cholesky()?.solve(&b);
    if x.iter().all(|v| v.is_finite()) { Some(x) } else { None }
}
