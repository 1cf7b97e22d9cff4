//! The two-finger hand over the disk ("Nonprehensile Manipulation for Rapid Object
//! Spinning via Multisensory Learning from Demonstration", Fig. 1): two planar 2-DoF
//! fingers (the in-hand paper's finger, scaled) on either side of a disk turning about
//! a fixed centre, and the Jacobian-transpose feedforward of eq. 9.
//!
//! Frame R as in [`PlanarFinger`]: x away from the palm, y across it, joint angles and
//! the disk angle positive clockwise (about -z). The left finger touches the disk at its
//! +y side, the right finger at its -y side. A fingertip's tangential force is its
//! force on the disk along the disk's clockwise tangent there; its normal force points
//! into the disk.

use nalgebra::{Matrix2, Matrix4, Vector2, Vector4};
use regrasp_kinematics::{PlanarFinger, Side};

use crate::error::{ControlError, Result, positive};

/// The hand's geometry as plain data.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
pub struct HandGeometry {
    /// Link lengths (m) and the fingertip radius (m).
    pub l1: f64,
    pub l2: f64,
    pub tip_radius: f64,
    /// Distance of each finger base from the centre line (m).
    pub base_offset: f64,
    /// The disk's centre on the centre line (m) and its radius (m).
    pub disk_x: f64,
    pub disk_radius: f64,
}

impl HandGeometry {
    /// The in-hand paper's finger scaled by 3 (links 190.5 and 109.5 mm, a 25.5 mm
    /// rubber tip) with its bases 230 mm off the centre line, around a 145.5 mm
    /// aluminium disk (30 mm thick: 5.4 kg, 0.057 kg m^2) centred 200 mm from the palm.
    pub const SCALED: HandGeometry = HandGeometry {
        l1: 0.1905,
        l2: 0.1095,
        tip_radius: 0.0255,
        base_offset: 0.23,
        disk_x: 0.20,
        disk_radius: 0.1455,
    };
}

/// The validated hand: its two fingers and the disk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinHand {
    geometry: HandGeometry,
    fingers: [PlanarFinger; 2],
    center: Vector2<f64>,
}

fn finite_joints(q: &Vector4<f64>) -> Result<()> {
    for (i, name) in ["q[0]", "q[1]", "q[2]", "q[3]"].into_iter().enumerate() {
        if !q[i].is_finite() {
            return Err(ControlError::NonFiniteMeasurement { name, value: q[i] });
        }
    }
    Ok(())
}

impl SpinHand {
    pub fn new(g: HandGeometry) -> Result<Self> {
        positive("hand.disk_radius", g.disk_radius)?;
        if !g.disk_x.is_finite() {
            return Err(ControlError::InvalidConfig { name: "hand.disk_x", value: g.disk_x, requirement: "finite" });
        }
        let left = PlanarFinger::new(g.l1, g.l2, g.tip_radius, g.base_offset, Side::Left)?;
        let right = PlanarFinger::new(g.l1, g.l2, g.tip_radius, g.base_offset, Side::Right)?;
        Ok(Self { geometry: g, fingers: [left, right], center: Vector2::new(g.disk_x, 0.0) })
    }

    #[inline]
    pub fn geometry(&self) -> &HandGeometry {
        &self.geometry
    }
    #[inline]
    pub fn finger(&self, index: usize) -> &PlanarFinger {
        &self.fingers[index]
    }
    /// The disk's centre in frame R.
    #[inline]
    pub fn center(&self) -> Vector2<f64> {
        self.center
    }

    fn split(q: &Vector4<f64>) -> [Vector2<f64>; 2] {
        [Vector2::new(q[0], q[1]), Vector2::new(q[2], q[3])]
    }

    /// The two tip centres (frame R) for joint angles `q` (left theta1, theta2, right theta1, theta2).
    pub fn tip_centers(&self, q: &Vector4<f64>) -> Result<[Vector2<f64>; 2]> {
        finite_joints(q)?;
        let qs = Self::split(q);
        Ok([self.fingers[0].tip_center(&qs[0]), self.fingers[1].tip_center(&qs[1])])
    }

    /// `J(theta)`: the 4 x 4 block-diagonal Jacobian of both tip centres.
    pub fn jacobian(&self, q: &Vector4<f64>) -> Result<Matrix4<f64>> {
        finite_joints(q)?;
        let qs = Self::split(q);
        let mut j = Matrix4::zeros();
        for (i, finger) in self.fingers.iter().enumerate() {
            let block: Matrix2<f64> = finger.tip_jacobian(&qs[i]);
            j.fixed_view_mut::<2, 2>(2 * i, 2 * i).copy_from(&block);
        }
        Ok(j)
    }

    /// Unit vector from the disk's centre towards `tip` (the contact normal, outwards);
    /// a tip at the centre (never reached) gives the finger's nominal side.
    pub fn outward(&self, index: usize, tip: &Vector2<f64>) -> Vector2<f64> {
        let d = tip - self.center;
        let n = d.norm();
        if n > 1e-9 { d / n } else { Vector2::new(0.0, self.fingers[index].side().sign()) }
    }

    /// The clockwise tangent of the disk at the contact of a tip at `tip`.
    pub fn clockwise_tangent(&self, index: usize, tip: &Vector2<f64>) -> Result<Vector2<f64>> {
        for (name, v) in [("tip.x", tip[0]), ("tip.y", tip[1])] {
            if !v.is_finite() {
                return Err(ControlError::NonFiniteMeasurement { name, value: v });
            }
        }
        let u = self.outward(index, tip);
        Ok(Vector2::new(u[1], -u[0]))
    }

    /// Eq. 9's feedforward `J(theta)^T F_d`: each tip pushes with `tangential[i]` (N)
    /// along the disk's clockwise tangent and `normal` (N) into the disk.
    pub fn feedforward(&self, q: &Vector4<f64>, tangential: &[f64; 2], normal: f64) -> Result<Vector4<f64>> {
        for (name, v) in [("tangential[0]", tangential[0]), ("tangential[1]", tangential[1]), ("normal", normal)] {
            if !v.is_finite() {
                return Err(ControlError::NonFiniteMeasurement { name, value: v });
            }
        }
        finite_joints(q)?;
        // Tip and Jacobian of each finger from one sin_cos per angle (a 1 kHz tick's cost).
        let mut tau = Vector4::zeros();
        for (i, finger) in self.fingers.iter().enumerate() {
            let (s1, c1) = q[2 * i].sin_cos();
            let (s12, c12) = (q[2 * i] + q[2 * i + 1]).sin_cos();
            let (l1, l2) = (finger.l1(), finger.l2());
            let tip = finger.base() + Vector2::new(l1 * c1 + l2 * c12, -l1 * s1 - l2 * s12);
            let u = self.outward(i, &tip);
            let fi = tangential[i] * Vector2::new(u[1], -u[0]) - normal * u;
            let j = Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, -l1 * c1 - l2 * c12, -l2 * c12);
            let ti = j.transpose() * fi;
            tau[2 * i] = ti[0];
            tau[2 * i + 1] = ti[1];
        }
        match tau.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(ControlError::NonFiniteCommand { name: "feedforward", index, value: tau[index] }),
            None => Ok(tau),
        }
    }

    /// Joint angles that put both tip centres at `radius` from the disk's centre, at
    /// polar angle `pi/2 + beta` (left) and `-pi/2 + beta` (right), counter-clockwise
    /// `beta` (a clockwise turn of both tips is a decreasing `beta`), elbows bent away
    /// from the disk (the in-hand paper's grasping branch).
    pub fn pose(&self, radius: f64, beta: f64) -> Result<Vector4<f64>> {
        for (name, v) in [("radius", radius), ("beta", beta)] {
            if !v.is_finite() {
                return Err(ControlError::InvalidConfig { name, value: v, requirement: "finite" });
            }
        }
        let mut q = Vector4::zeros();
        for (i, finger) in self.fingers.iter().enumerate() {
            let angle = finger.side().sign() * core::f64::consts::FRAC_PI_2 + beta;
            let target = self.center + radius * Vector2::new(angle.cos(), angle.sin());
            let qi = finger.tip_center_ik(&target, finger.side().grasping_elbow())?;
            q[2 * i] = qi[0];
            q[2 * i + 1] = qi[1];
        }
        Ok(q)
    }

    /// The radius of tip centres touching the disk (m).
    #[inline]
    pub fn contact_radius(&self) -> f64 {
        self.geometry.disk_radius + self.geometry.tip_radius
    }
}
