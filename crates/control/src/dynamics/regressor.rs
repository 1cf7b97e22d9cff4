//! The inverse-dynamics regressor: `inverse_dynamics(q, qd, qdd) = Y(q, qd, qdd) p` with
//! `p` the [`super::parameters`] vector (Atkeson, An and Hollerbach 1986; Khalil and
//! Dombre, Modeling, Identification and Control of Robots, ch. 12).

use nalgebra::{Matrix3, SMatrix, Vector3};
use regrasp_kinematics::serial_chain::{JointKind, JointVector, MAX_DOF, SerialChain, link_transform};

use super::error::DynamicsResult;
use super::joint_forces::coulomb_sign;
use super::parameters::{MAX_PARAMS, PARAMS_PER_LINK};
use super::recursion::{LinkMotion, carry};

/// The regressor matrix; rows past `dof` and columns past `13 dof` are zero.
pub type Regressor = SMatrix<f64, { regrasp_kinematics::serial_chain::MAX_DOF }, MAX_PARAMS>;

/// One link's spatial force as a linear map of its ten inertial parameters: rows 0-2
/// the moment about the origin, rows 3-5 the force.
type LinkBlock = SMatrix<f64, 6, 10>;

/// `L(x)` with `I x = L(x) [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`.
#[inline]
fn inertia_map(x: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    SMatrix::<f64, 3, 6>::new(
        x.x, 0.0, 0.0, x.y, x.z, 0.0, //
        0.0, x.y, 0.0, x.x, 0.0, x.z, //
        0.0, 0.0, x.z, 0.0, x.x, x.y,
    )
}

/// `Y(q, qd, qdd)`, such that [`super::inverse_dynamics`] equals `Y p`.
pub fn regressor(
    chain: &SerialChain,
    q: &JointVector,
    qd: &JointVector,
    qdd: &JointVector,
) -> DynamicsResult<Regressor> {
    chain.check_state("q", q)?;
    chain.check_state("qd", qd)?;
    chain.check_state("qdd", qdd)?;
    let links = chain.links();
    let (mut rot, mut trans) = ([Matrix3::identity(); MAX_DOF], [Vector3::zeros(); MAX_DOF]);
    let mut motion = [LinkMotion::base(-chain.gravity()); MAX_DOF];
    let mut parent = motion[0];
    for (i, link) in links.iter().enumerate() {
        (rot[i], trans[i]) = link_transform(link, q[i]);
        motion[i] = carry::<true>(link.kind, &rot[i], &trans[i], &parent, qd[i], qdd[i]);
        parent = motion[i];
    }
    let mut y = Regressor::zeros();
    for i in 0..links.len() {
        // The classical acceleration of the frame origin.
        let LinkMotion { w, dw, a: acc } = &motion[i];
        let wx: Matrix3<f64> = w.cross_matrix();
        let mut block = LinkBlock::zeros();
        block.fixed_view_mut::<3, 1>(3, 0).copy_from(acc);
        block.fixed_view_mut::<3, 3>(0, 1).copy_from(&(-acc.cross_matrix()));
        block.fixed_view_mut::<3, 3>(3, 1).copy_from(&(dw.cross_matrix() + wx * wx));
        block.fixed_view_mut::<3, 6>(0, 4).copy_from(&(inertia_map(dw) + wx * inertia_map(w)));
        let col = PARAMS_PER_LINK * i;
        for j in (0..=i).rev() {
            if j < i {
                let r = &rot[j + 1];
                let t = trans[j + 1].cross_matrix();
                let f = r * block.fixed_rows::<3>(3);
                let n = r * block.fixed_rows::<3>(0) + t * f;
                block.fixed_rows_mut::<3>(0).copy_from(&n);
                block.fixed_rows_mut::<3>(3).copy_from(&f);
            }
            let row = match links[j].kind {
                JointKind::Revolute => 2,
                JointKind::Prismatic => 5,
            };
            for k in 0..10 {
                y[(j, col + k)] = block[(row, k)];
            }
        }
        y[(i, col + 10)] = qdd[i];
        y[(i, col + 11)] = qd[i];
        y[(i, col + 12)] = coulomb_sign(qd[i]);
    }
    regrasp_kinematics::serial_chain::no_overflow("regressor", y.as_slice(), y.len())?;
    Ok(y)
}
