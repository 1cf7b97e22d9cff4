//! Forward kinematics, the geometric Jacobian and the Jacobian's drift term J̇q̇, all in
//! the world frame, allocation-free.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::chain::{Jacobian, JointKind, JointVector, Link, MAX_DOF, SerialChain};
use super::error::{ChainResult, no_overflow};

/// The transform of one link's joint frame in the previous frame at joint value `q`:
/// `(rotation, origin)`.
#[inline]
pub fn link_transform(link: &Link, q: f64) -> (Matrix3<f64>, Vector3<f64>) {
    match link.kind {
        JointKind::Revolute => {
            let (s, c) = q.sin_cos();
            let e = &link.rotation;
            // rotation * Rz(q), written out: only the first two columns change.
            let c0 = e.column(0) * c + e.column(1) * s;
            let c1 = e.column(1) * c - e.column(0) * s;
            let r = Matrix3::from_columns(&[c0, c1, e.column(2).into_owned()]);
            (r, link.translation)
        }
        JointKind::Prismatic => (link.rotation, link.translation + link.rotation.column(2) * q),
    }
}

/// World pose of every joint frame, base to tip: `(rotations, origins)`.
pub type FramePoses = ([Matrix3<f64>; MAX_DOF], [Vector3<f64>; MAX_DOF]);

impl SerialChain {
    /// World poses of the joint frames at `q`.
    pub fn frame_poses(&self, q: &JointVector) -> ChainResult<FramePoses> {
        Ok(self.frames_and_links(q)?.0)
    }

    /// [`frame_poses`](Self::frame_poses) at `q` and each link's local transform
    /// ([`link_transform`], identity / zero past the dof), from one pass over the joints.
    pub(super) fn frames_and_links(&self, q: &JointVector) -> ChainResult<(FramePoses, FramePoses)> {
        let mut frames = ([Matrix3::identity(); MAX_DOF], [Vector3::zeros(); MAX_DOF]);
        let mut local = ([Matrix3::identity(); MAX_DOF], [Vector3::zeros(); MAX_DOF]);
        self.frames_and_links_into(q, &mut frames, &mut local)?;
        Ok((frames, local))
    }

    /// [`frames_and_links`](Self::frames_and_links) written into `frames` and `local`
    /// (a tick's pass fills its caller's storage instead of returning kilobytes by value).
    /// Only the first `dof` entries of each are written: the caller's entries past the
    /// dof stay as they were (identity / zero from [`FramePoses`]' usual initialisation).
    #[inline]
    pub(super) fn frames_and_links_into(
        &self,
        q: &JointVector,
        frames: &mut FramePoses,
        local: &mut FramePoses,
    ) -> ChainResult<()> {
        self.check_state("q", q)?;
        let mut r_prev = Matrix3::identity();
        let mut p_prev = Vector3::zeros();
        for (i, link) in self.links().iter().enumerate() {
            let (r, t) = link_transform(link, q[i]);
            local.0[i] = r;
            local.1[i] = t;
            p_prev += r_prev * t;
            r_prev *= r;
            frames.0[i] = r_prev;
            frames.1[i] = p_prev;
        }
        Ok(())
    }

    /// Tip position (m) and orientation in the world frame at `q`.
    pub fn forward_kinematics(&self, q: &JointVector) -> ChainResult<(Vector3<f64>, Matrix3<f64>)> {
        let (rot, pos) = self.frame_poses(q)?;
        self.tip_pose(&rot, &pos)
    }

    /// The tip's position and orientation from the joint frames' world poses.
    pub(crate) fn tip_pose(
        &self,
        rot: &[Matrix3<f64>; MAX_DOF],
        pos: &[Vector3<f64>; MAX_DOF],
    ) -> ChainResult<(Vector3<f64>, Matrix3<f64>)> {
        let n = self.dof() - 1;
        let (tr, tt) = self.tip_offset();
        let (position, rotation) = (pos[n] + rot[n] * tt, rot[n] * tr);
        // A slide joint at 1e300 m gives finite inputs and an infinite tip.
        no_overflow("tip position", position.as_slice(), 3)?;
        no_overflow("tip rotation", rotation.as_slice(), 9)?;
        Ok((position, rotation))
    }

    /// Geometric Jacobian of the tip at `q`, world frame, rows `[linear; angular]`: the
    /// tip point's velocity is `J[0..3] qd`, the tip frame's angular velocity `J[3..6] qd`.
    pub fn jacobian(&self, q: &JointVector) -> ChainResult<Jacobian> {
        let (rot, pos) = self.frame_poses(q)?;
        let n = self.dof() - 1;
        let tip = pos[n] + rot[n] * self.tip_offset().1;
        self.jacobian_at(&rot, &pos, &tip)
    }

    /// The Jacobian from the joint frames' world poses and the tip position.
    pub(crate) fn jacobian_at(
        &self,
        rot: &[Matrix3<f64>; MAX_DOF],
        pos: &[Vector3<f64>; MAX_DOF],
        tip: &Vector3<f64>,
    ) -> ChainResult<Jacobian> {
        let mut jac = Jacobian::zeros();
        self.jacobian_into(rot, pos, tip, &mut jac)?;
        Ok(jac)
    }

    /// [`jacobian_at`](Self::jacobian_at) written into `jac` (its columns past the dof
    /// are left as they were: zero in a Jacobian made by `Jacobian::zeros`).
    #[inline]
    pub(crate) fn jacobian_into(
        &self,
        rot: &[Matrix3<f64>; MAX_DOF],
        pos: &[Vector3<f64>; MAX_DOF],
        tip: &Vector3<f64>,
        jac: &mut Jacobian,
    ) -> ChainResult<()> {
        for (i, link) in self.links().iter().enumerate() {
            let z = rot[i].column(2).into_owned();
            let col = match link.kind {
                JointKind::Revolute => {
                    let v = z.cross(&(tip - pos[i]));
                    Vector6::new(v.x, v.y, v.z, z.x, z.y, z.z)
                }
                JointKind::Prismatic => Vector6::new(z.x, z.y, z.z, 0.0, 0.0, 0.0),
            };
            jac.set_column(i, &col);
        }
        no_overflow("jacobian", jac.as_slice(), jac.len())
    }

    /// `J̇(q, qd) qd` in the world frame, rows `[linear; angular]`: the tip's linear and
    /// angular acceleration when `qdd = 0` (so the tip acceleration is `J qdd + J̇ qd`).
    pub fn jacobian_dot_qdot(&self, q: &JointVector, qd: &JointVector) -> ChainResult<Vector6<f64>> {
        self.check_state("q", q)?;
        self.check_state("qd", qd)?;
        // World-frame recursion on the joint-frame origins: angular velocity w and
        // acceleration al, origin velocity v and acceleration a (qdd = 0).
        let mut r_prev = Matrix3::identity();
        let mut p_prev = Vector3::zeros();
        let (mut w, mut al, mut v, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        for (i, link) in self.links().iter().enumerate() {
            let (r, t) = link_transform(link, q[i]);
            let d = r_prev * t; // from the previous origin to this one
            // The new origin is fixed on the previous link until this joint moves it.
            a += al.cross(&d) + w.cross(&w.cross(&d));
            v += w.cross(&d);
            p_prev += d;
            r_prev *= r;
            let z = r_prev.column(2).into_owned();
            match link.kind {
                JointKind::Revolute => {
                    let wz = z * qd[i];
                    al += w.cross(&wz);
                    w += wz;
                }
                JointKind::Prismatic => {
                    let vz = z * qd[i];
                    a += w.cross(&vz) * 2.0;
                    v += vz;
                }
            }
        }
        let d = r_prev * self.tip_offset().1;
        let a_tip = a + al.cross(&d) + w.cross(&w.cross(&d));
        let out = Vector6::new(a_tip.x, a_tip.y, a_tip.z, al.x, al.y, al.z);
        // Speeds near 1e300 overflow the centripetal terms.
        no_overflow("jacobian_dot_qdot", out.as_slice(), 6)?;
        Ok(out)
    }
}
