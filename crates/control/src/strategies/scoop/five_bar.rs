//! Kinematics of one digit of the direct-drive gripper: a coaxial five-bar linkage.
//!
//! Two motors on one axis (the digit's base) drive two proximal links; two distal links
//! join them at the distal joint. All four links have the same length `l`, so the
//! linkage is a rhombus: distal link 0 stays parallel to proximal link 1. The fingertip
//! is rigid on distal link 0 and extends it by `tip_length` beyond the distal joint.
//!
//! Planar frame: the gripper's x (from the thumb toward the finger) and z (up). A link
//! at joint angle `theta` points along `(cos theta, -sin theta)`: a positive angle turns
//! +x toward -z, the sense of a hinge about +y (MuJoCo's), and 90 degrees points down.
//! With motor angles `q = (theta0, theta1)`:
//!
//! ```text
//! knee0 = base + l u(theta0)      distal joint P = knee0 + l u(theta1)
//! tip   = P + tip_length u(theta1) = base + l u(theta0) + (l + tip_length) u(theta1)
//! ```
//!
//! so the tip is that of a serial two-link arm with absolute joint angles, and the
//! fingertip's direction is `theta1` alone.

use core::f64::consts::PI;

use nalgebra::{Matrix2, Vector2};
use regrasp_kinematics::Elbow;

use super::error::{Result, ScoopError, finite, positive};

/// Unit vector of a link at joint angle `theta`.
#[inline]
pub fn link_direction(theta: f64) -> Vector2<f64> {
    Vector2::new(theta.cos(), -theta.sin())
}

/// Derivative of [`link_direction`] with respect to `theta`.
#[inline]
fn link_direction_derivative(theta: f64) -> Vector2<f64> {
    Vector2::new(-theta.sin(), -theta.cos())
}

/// `angle` wrapped into (-pi, pi].
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    let a = (angle + PI).rem_euclid(2.0 * PI) - PI;
    if a <= -PI { a + 2.0 * PI } else { a }
}

/// One digit, validated at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiveBarDigit {
    name: &'static str,
    base: Vector2<f64>,
    link: f64,
    tip_length: f64,
    spread_min: f64,
    spread_max: f64,
    joint_min: f64,
    joint_max: f64,
}

impl FiveBarDigit {
    /// A digit named `name` (for messages) with its motor axis at `base` (m, gripper
    /// frame), link length `link` and tip extension `tip_length` (m). Configurations
    /// whose proximal links are closer than `spread_min` to aligned or `pi - spread_max`
    /// to folded are singular (`0 < spread_min < spread_max < pi`); each motor angle must
    /// lie in `[joint_min, joint_max]` (the mechanical stops, rad).
    #[allow(clippy::too_many_arguments)] // plain validated parameters, named at every call
    pub fn new(
        name: &'static str,
        base: Vector2<f64>,
        link: f64,
        tip_length: f64,
        spread_min: f64,
        spread_max: f64,
        joint_min: f64,
        joint_max: f64,
    ) -> Result<Self> {
        finite("digit base x", base.x)?;
        finite("digit base z", base.y)?;
        positive("link length", link)?;
        finite("tip length", tip_length)?;
        if tip_length < 0.0 {
            return Err(ScoopError::InvalidParameter { name: "tip length", value: tip_length, requirement: ">= 0" });
        }
        positive("spread_min", spread_min)?;
        finite("spread_max", spread_max)?;
        if !(spread_max > spread_min && spread_max < PI) {
            return Err(ScoopError::InvalidParameter {
                name: "spread_max",
                value: spread_max,
                requirement: "in (spread_min, pi) rad",
            });
        }
        finite("joint_min", joint_min)?;
        finite("joint_max", joint_max)?;
        if !(joint_max > joint_min && joint_min > -PI && joint_max <= PI) {
            return Err(ScoopError::InvalidParameter {
                name: "joint_max",
                value: joint_max,
                requirement: "in (joint_min, pi] rad with joint_min > -pi",
            });
        }
        Ok(Self { name, base, link, tip_length, spread_min, spread_max, joint_min, joint_max })
    }

    #[inline]
    pub fn name(&self) -> &'static str {
        self.name
    }
    #[inline]
    pub fn base(&self) -> Vector2<f64> {
        self.base
    }
    #[inline]
    pub fn link(&self) -> f64 {
        self.link
    }
    #[inline]
    pub fn tip_length(&self) -> f64 {
        self.tip_length
    }
    #[inline]
    pub fn spread_limits(&self) -> (f64, f64) {
        (self.spread_min, self.spread_max)
    }
    #[inline]
    pub fn joint_limits(&self) -> (f64, f64) {
        (self.joint_min, self.joint_max)
    }

    /// Length of the equivalent second link, distal joint plus tip.
    #[inline]
    fn outer(&self) -> f64 {
        self.link + self.tip_length
    }

    /// Knee of proximal link `0`.
    #[inline]
    pub fn knee0(&self, q: &Vector2<f64>) -> Vector2<f64> {
        self.base + self.link * link_direction(q.x)
    }

    /// Knee of proximal link `1`.
    #[inline]
    pub fn knee1(&self, q: &Vector2<f64>) -> Vector2<f64> {
        self.base + self.link * link_direction(q.y)
    }

    /// The distal joint P, where the two distal links meet.
    #[inline]
    pub fn distal_joint(&self, q: &Vector2<f64>) -> Vector2<f64> {
        self.knee0(q) + self.link * link_direction(q.y)
    }

    /// The fingertip point.
    #[inline]
    pub fn tip(&self, q: &Vector2<f64>) -> Vector2<f64> {
        self.knee0(q) + self.outer() * link_direction(q.y)
    }

    /// Direction angle of the fingertip (it is rigid on distal link 0, parallel to
    /// proximal link 1): `theta1`.
    #[inline]
    pub fn tip_angle(&self, q: &Vector2<f64>) -> f64 {
        q.y
    }

    /// d tip / d q.
    #[inline]
    pub fn tip_jacobian(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let a = self.link * link_direction_derivative(q.x);
        let b = self.outer() * link_direction_derivative(q.y);
        Matrix2::new(a.x, b.x, a.y, b.y)
    }

    /// The angle between the two proximal links, in [0, pi].
    #[inline]
    pub fn spread(&self, q: &Vector2<f64>) -> f64 {
        wrap_angle(q.y - q.x).abs()
    }

    /// `Ok(())` if `q` is within the motors' stops and away from the linkage's singular
    /// configurations.
    pub fn check_regular(&self, q: &Vector2<f64>) -> Result<()> {
        finite("motor angle theta0", q.x)?;
        finite("motor angle theta1", q.y)?;
        for (joint, value) in [(0, q.x), (1, q.y)] {
            if value < self.joint_min || value > self.joint_max {
                return Err(ScoopError::JointLimit {
                    digit: self.name,
                    joint,
                    value,
                    min: self.joint_min,
                    max: self.joint_max,
                });
            }
        }
        let spread = self.spread(q);
        if spread < self.spread_min || spread > self.spread_max {
            return Err(ScoopError::SingularLinkage {
                digit: self.name,
                spread,
                min: self.spread_min,
                max: self.spread_max,
            });
        }
        Ok(())
    }

    /// Motor angles that put the tip at `target` on the `elbow` branch (the sign of
    /// `theta1 - theta0`), checked against the stops and for regularity. `theta0` is in
    /// (-pi, pi].
    pub fn tip_ik(&self, target: &Vector2<f64>, elbow: Elbow) -> Result<Vector2<f64>> {
        finite("tip target x", target.x)?;
        finite("tip target z", target.y)?;
        let r = target - self.base;
        let distance = r.norm();
        let (l1, l2) = (self.link, self.outer());
        let (min_reach, max_reach) = ((l1 - l2).abs(), l1 + l2);
        let cos_e = (distance * distance - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if !(-1.0..=1.0).contains(&cos_e) {
            return Err(ScoopError::OutOfReach {
                digit: self.name,
                x: target.x,
                z: target.y,
                distance,
                min_reach,
                max_reach,
            });
        }
        let sign = match elbow {
            Elbow::Positive => 1.0,
            Elbow::Negative => -1.0,
        };
        let e = sign * cos_e.acos(); // theta1 - theta0
        // r = l1 u(theta0) + l2 u(theta0 + e); u(phi) = r / |r| defines phi.
        let phi = (-r.y).atan2(r.x);
        let theta0 = wrap_angle(phi - (l2 * e.sin()).atan2(l1 + l2 * e.cos()));
        let q = Vector2::new(theta0, theta0 + e);
        self.check_regular(&q)?;
        Ok(q)
    }
}

/// The motor angles `(theta0, theta1)` (rad) of a digit if both are finite: the checked
/// entry to the infallible maps of [`FiveBarDigit`] (a NaN angle would give a NaN tip).
#[inline]
pub fn motor_angles(theta0: f64, theta1: f64) -> Result<Vector2<f64>> {
    Ok(Vector2::new(finite("theta0", theta0)?, finite("theta1", theta1)?))
}
