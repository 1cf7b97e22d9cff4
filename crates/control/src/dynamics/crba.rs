//! The joint-space mass matrix by the composite-rigid-body algorithm (Featherstone 2008,
//! section 6.2), armature on the diagonal as in MuJoCo's `mj_fullM`.

use nalgebra::Vector3;
use regrasp_kinematics::serial_chain::{
    JointKind, JointMatrix, JointVector, LinkInertia, MAX_DOF, SerialChain, link_transform,
};

use super::error::DynamicsResult;

/// `H(q)`: the rigid-body mass matrix plus the joints' armature on its diagonal; the
/// leading `dof x dof` block is used, the rest is zero.
pub fn mass_matrix(chain: &SerialChain, q: &JointVector) -> DynamicsResult<JointMatrix> {
    chain.check_state("q", q)?;
    let h = mass_matrix_unchecked(chain, q);
    regrasp_kinematics::serial_chain::no_overflow("mass matrix", h.as_slice(), h.len())?;
    Ok(h)
}

pub(crate) fn mass_matrix_unchecked(chain: &SerialChain, q: &JointVector) -> JointMatrix {
    let links = chain.links();
    let n = links.len();
    let mut rot = [nalgebra::Matrix3::identity(); MAX_DOF];
    let mut trans = [Vector3::zeros(); MAX_DOF];
    for (i, link) in links.iter().enumerate() {
        (rot[i], trans[i]) = link_transform(link, q[i]);
    }
    // Composite inertia of each link and everything beyond it, in its own frame.
    let mut composite = [LinkInertia::ZERO; MAX_DOF];
    for i in (0..n).rev() {
        composite[i] = links[i].inertia;
        if i + 1 < n {
            let child = composite[i + 1].transformed(&rot[i + 1], &trans[i + 1]);
            composite[i] = composite[i].plus(&child);
        }
    }
    let z = Vector3::z();
    let mut h = JointMatrix::zeros();
    for i in 0..n {
        let c = &composite[i];
        // F = I_c S_i as a spatial force (moment, force).
        let (mut moment, mut force) = match links[i].kind {
            JointKind::Revolute => (c.rotational * z, -c.first_moment.cross(&z)),
            JointKind::Prismatic => (c.first_moment.cross(&z), z * c.mass),
        };
        h[(i, i)] = project(links[i].kind, &moment, &force) + links[i].joint.armature;
        for j in (0..i).rev() {
            // Carry F from frame j+1 into frame j.
            let f = rot[j + 1] * force;
            moment = rot[j + 1] * moment + trans[j + 1].cross(&f);
            force = f;
            let hij = project(links[j].kind, &moment, &force);
            h[(i, j)] = hij;
            h[(j, i)] = hij;
        }
    }
    h
}

#[inline]
fn project(kind: JointKind, moment: &Vector3<f64>, force: &Vector3<f64>) -> f64 {
    match kind {
        JointKind::Revolute => moment.z,
        JointKind::Prismatic => force.z,
    }
}
