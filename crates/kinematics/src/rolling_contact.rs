//! Velocity kinematics of a hemispherical fingertip rolling on a flat object face
//! ("Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision", section 2,
//! eqs. 3-13).
//!
//! The unknowns are `x = (theta1_dot, theta2_dot, sigma)`, where `sigma` is the rolling
//! rate: the object turns relative to link 2 at `sigma / r` about the contact point.
//! `A x` is the object's planar spatial velocity `(v_sx, v_sy, omega)` (eq. 4), the
//! non-zero rows of the spatial twist of eq. 9.

use core::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::error::{KinematicsError, Result, angle, finite, no_overflow};
use crate::planar_finger::PlanarFinger;

/// The planar spatial velocity of an object that translates its rotation centre `center`
/// at `(ox_dot, oy_dot)` and turns at `omega` (eq. 9): `(Oy w + Ox_dot, -Ox w + Oy_dot, w)`.
#[inline]
pub fn object_twist(center: &Vector2<f64>, velocity: &Vector3<f64>) -> Vector3<f64> {
    let omega = velocity[2];
    Vector3::new(center[1] * omega + velocity[0], -center[0] * omega + velocity[1], omega)
}

impl PlanarFinger {
    /// Angle of the contact point on the hemisphere, from the axis of link 2 (eq. 3).
    #[inline]
    pub fn theta_f(&self, q: &Vector2<f64>, theta_obj: f64) -> f64 {
        // (-1)^(n+1) * 90 deg = -sign * 90 deg.
        q[0] + q[1] + theta_obj - self.side().sign() * FRAC_PI_2
    }

    /// The contact point in frame R: on the tip circle, at the world angle
    /// `theta_f - (theta1 + theta2)`, which is the inward normal of the touched face.
    #[inline]
    pub fn contact_point(&self, q: &Vector2<f64>, theta_obj: f64) -> Vector2<f64> {
        let normal_angle = self.theta_f(q, theta_obj) - (q[0] + q[1]);
        let (s, c) = normal_angle.sin_cos();
        self.tip_center(q) + self.tip_radius() * Vector2::new(c, s)
    }

    /// The rolling-contact matrix A of eqs. 4-8.
    #[inline]
    pub fn rolling_jacobian(&self, q: &Vector2<f64>, theta_obj: f64) -> Matrix3<f64> {
        let (l1, l2, r) = (self.l1(), self.l2(), self.tip_radius());
        let sd = self.side().sign() * self.base_offset(); // (-1)^n d
        let theta_f = self.theta_f(q, theta_obj);
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        let (s12f, c12f) = (q[0] + q[1] - theta_f).sin_cos(); // eqs. 7-8
        Matrix3::new(
            -sd,
            l1 * s1 - sd,
            (-l2 * s12 - l1 * s1 + sd) / r - s12f,
            0.0,
            l1 * c1,
            (-l2 * c12 - l1 * c1) / r - c12f,
            -1.0,
            -1.0,
            1.0 / r,
        )
    }

    /// det A in closed form (eq. 11): `-(L1 / r) (r sin(theta2 - theta_f) + L2 sin theta2)`.
    #[inline]
    pub fn rolling_det(&self, q: &Vector2<f64>, theta_obj: f64) -> f64 {
        let theta_f = self.theta_f(q, theta_obj);
        let r = self.tip_radius();
        -(self.l1() / r) * (r * (q[1] - theta_f).sin() + self.l2() * q[1].sin())
    }

    /// The inverse solution (eq. 10): `(theta1_dot, theta2_dot, sigma) = A^-1 V` for the
    /// object velocity `velocity = (Ox_dot, Oy_dot, omega)` about the rotation centre
    /// `center = (Ox, Oy)`.
    ///
    /// Errors: a non-finite input, `|det A|` below the finger's singular tolerance
    /// (eq. 12), or finite inputs so large that the object twist or the solution
    /// overflows (never a NaN or infinite rate). A is inverted by its adjugate, whose determinant is the numeric twin of
    /// eq. 11; both agree to rounding (see the tests).
    pub fn rolling_ik(
        &self,
        q: &Vector2<f64>,
        theta_obj: f64,
        center: &Vector2<f64>,
        velocity: &Vector3<f64>,
    ) -> Result<Vector3<f64>> {
        angle("theta1", q[0])?;
        angle("theta2", q[1])?;
        angle("theta_obj", theta_obj)?;
        finite("center.x", center[0])?;
        finite("center.y", center[1])?;
        finite("velocity.x", velocity[0])?;
        finite("velocity.y", velocity[1])?;
        finite("velocity.omega", velocity[2])?;
        let twist = object_twist(center, velocity);
        no_overflow("object twist V.x", twist[0])?;
        no_overflow("object twist V.y", twist[1])?;
        let a = self.rolling_jacobian(q, theta_obj);
        let x = solve_checked(self, &a, q[1], self.theta_f(q, theta_obj), &twist)?;
        no_overflow("theta1_dot", x[0])?;
        no_overflow("theta2_dot", x[1])?;
        no_overflow("sigma", x[2])?;
        Ok(x)
    }

    /// The rotate-in-place solution (eq. 13): the object turns at `omega` about `center`
    /// with no translation of the centre.
    pub fn rotate_in_place(
        &self,
        q: &Vector2<f64>,
        theta_obj: f64,
        center: &Vector2<f64>,
        omega: f64,
    ) -> Result<Vector3<f64>> {
        self.rolling_ik(q, theta_obj, center, &Vector3::new(0.0, 0.0, omega))
    }

    /// The theta2 at which A is singular for a given theta_f (the principal root, in
    /// (-pi/2, pi/2); the other root is this one minus pi).
    ///
    /// Eq. 12 is `L2 sin(t2) + r sin(t2 - tf) = 0`, i.e.
    /// `tan t2 = r sin tf / (L2 + r cos tf)`. For the paper's finger at theta_f = 90 deg
    /// this is atan(r / L2) = 13.11 deg; the paper's 7.62 deg is atan(r / L1), which
    /// eq. 11 does not give (see the crate docs).
    #[inline]
    pub fn singular_theta2(&self, theta_f: f64) -> Result<f64> {
        finite("theta_f", theta_f)?;
        let r = self.tip_radius();
        let (sf, cf) = theta_f.sin_cos();
        Ok((r * sf).atan2(self.l2() + r * cf))
    }
}

/// Solve `a x = v` by the adjugate, refusing when |det a| is below the tolerance.
#[inline]
fn solve_checked(
    finger: &PlanarFinger,
    a: &Matrix3<f64>,
    theta2: f64,
    theta_f: f64,
    v: &Vector3<f64>,
) -> Result<Vector3<f64>> {
    // Cofactors of the first column give the determinant; the rest complete the adjugate.
    let c00 = a[(1, 1)] * a[(2, 2)] - a[(1, 2)] * a[(2, 1)];
    let c10 = a[(0, 2)] * a[(2, 1)] - a[(0, 1)] * a[(2, 2)];
    let c20 = a[(0, 1)] * a[(1, 2)] - a[(0, 2)] * a[(1, 1)];
    let det = a[(0, 0)] * c00 + a[(1, 0)] * c10 + a[(2, 0)] * c20;
    let tolerance = finger.singular_tolerance();
    if det.is_nan() || det.abs() < tolerance || det == 0.0 {
        return Err(KinematicsError::Singular { det, tolerance, theta2, theta_f });
    }
    let c01 = a[(1, 2)] * a[(2, 0)] - a[(1, 0)] * a[(2, 2)];
    let c11 = a[(0, 0)] * a[(2, 2)] - a[(0, 2)] * a[(2, 0)];
    let c21 = a[(0, 2)] * a[(1, 0)] - a[(0, 0)] * a[(1, 2)];
    let c02 = a[(1, 0)] * a[(2, 1)] - a[(1, 1)] * a[(2, 0)];
    let c12 = a[(0, 1)] * a[(2, 0)] - a[(0, 0)] * a[(2, 1)];
    let c22 = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
    let inv_det = 1.0 / det;
    Ok(Vector3::new(
        (c00 * v[0] + c10 * v[1] + c20 * v[2]) * inv_det,
        (c01 * v[0] + c11 * v[1] + c21 * v[2]) * inv_det,
        (c02 * v[0] + c12 * v[1] + c22 * v[2]) * inv_det,
    ))
}
