//! Pinocchio's C++ RNEA and CRBA (benches/pinocchio_shim/shim.cpp, compiled by
//! crates/control/build.rs when `PINOCCHIO_PREFIX` is set) on a [`SerialChain`], for the
//! benches to time beside ours in the same run.

#![allow(dead_code)] // each of the benches rnea and mass_matrix uses half of it

use std::os::raw::{c_int, c_void};

use nalgebra::Matrix3;
use regrasp_kinematics::serial_chain::{JointKind, JointMatrix, JointVector, MAX_DOF, SerialChain};

unsafe extern "C" {
    fn regrasp_pin_new(
        dof: c_int,
        kinds: *const c_int,
        rotations: *const f64,
        translations: *const f64,
        masses: *const f64,
        coms: *const f64,
        inertias: *const f64,
        armature: *const f64,
        gravity: *const f64,
    ) -> *mut c_void;
    fn regrasp_pin_free(arm: *mut c_void);
    fn regrasp_pin_rnea(arm: *mut c_void, q: *const f64, qd: *const f64, qdd: *const f64, tau: *mut f64);
    fn regrasp_pin_crba(arm: *mut c_void, q: *const f64, mass: *mut f64, ld: c_int);
}

/// A Pinocchio model and data of a chain (joint frames, inertias and armature as ours).
pub struct PinocchioArm {
    arm: *mut c_void,
}

impl PinocchioArm {
    pub fn new(chain: &SerialChain) -> Self {
        let n = chain.dof();
        let (mut kinds, mut rot, mut trans) = (vec![0; n], vec![0.0; 9 * n], vec![0.0; 3 * n]);
        let (mut mass, mut com, mut inertia, mut armature) =
            (vec![0.0; n], vec![0.0; 3 * n], vec![0.0; 9 * n], vec![0.0; n]);
        for (i, link) in chain.links().iter().enumerate() {
            kinds[i] = match link.kind {
                JointKind::Revolute => 0,
                JointKind::Prismatic => 1,
            };
            rot[9 * i..9 * i + 9].copy_from_slice(link.rotation.as_slice());
            trans[3 * i..3 * i + 3].copy_from_slice(link.translation.as_slice());
            let m = link.inertia.mass;
            let c = link.inertia.com().unwrap_or_default();
            // About the centre of mass: I_c = I_o - m (|c|² I - c cᵀ).
            let about_com = link.inertia.rotational - (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
            mass[i] = m;
            com[3 * i..3 * i + 3].copy_from_slice(c.as_slice());
            inertia[9 * i..9 * i + 9].copy_from_slice(about_com.as_slice());
            armature[i] = link.joint.armature;
        }
        let g = chain.gravity();
        // SAFETY: every array holds the `n` entries (or 3 x 3 or 3-vectors) the shim reads.
        let arm = unsafe {
            regrasp_pin_new(
                n as c_int,
                kinds.as_ptr(),
                rot.as_ptr(),
                trans.as_ptr(),
                mass.as_ptr(),
                com.as_ptr(),
                inertia.as_ptr(),
                armature.as_ptr(),
                g.as_ptr(),
            )
        };
        assert!(!arm.is_null(), "Pinocchio refused the chain");
        Self { arm }
    }

    /// Pinocchio's `rnea` (which adds `armature * qdd`).
    #[inline]
    pub fn rnea(&self, q: &JointVector, qd: &JointVector, qdd: &JointVector) -> JointVector {
        let mut tau = JointVector::zeros();
        // SAFETY: the vectors hold MAX_DOF >= dof entries; the model lives as long as self.
        unsafe { regrasp_pin_rnea(self.arm, q.as_ptr(), qd.as_ptr(), qdd.as_ptr(), tau.as_mut_ptr()) };
        tau
    }

    /// Pinocchio's `crba`: its upper triangle (armature on the diagonal), the rest zero.
    #[inline]
    pub fn crba_upper(&self, q: &JointVector) -> JointMatrix {
        let mut h = JointMatrix::zeros();
        // SAFETY: `h` is MAX_DOF x MAX_DOF column-major, MAX_DOF >= dof.
        unsafe { regrasp_pin_crba(self.arm, q.as_ptr(), h.as_mut_ptr(), MAX_DOF as c_int) };
        h
    }
}

impl Drop for PinocchioArm {
    fn drop(&mut self) {
        // SAFETY: made by regrasp_pin_new, freed once.
        unsafe { regrasp_pin_free(self.arm) };
    }
}
