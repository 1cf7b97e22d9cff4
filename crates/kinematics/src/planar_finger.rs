//! Geometry of one planar 2-DoF finger with a hemispherical tip ("Dynamic In-Hand Regrasping Using
//! a High-Speed Robot Hand and High-Speed Vision", Fig. 3).
//!
//! Frame `R` of the robot: x points away from the palm, y across it; the left finger's
//! base sits at `(0, +d)`, the right finger's at `(0, -d)`. As in the paper's matrix A
//! (eq. 5), a positive joint rate turns a link clockwise (about -z): link 1 points at
//! the world angle `-theta1`, link 2 at `-(theta1 + theta2)`.

use nalgebra::{Matrix2, Vector2};

use crate::error::{KinematicsError, Result, finite, non_negative, positive};

/// Which finger of the pair: `n = 0` (left) or `n = 1` (right) in eq. 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// The paper's index `n`.
    #[inline]
    pub fn index(self) -> u8 {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    /// `(-1)^n`: +1 for the left finger, -1 for the right one.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The elbow branch on which a finger of this side touches an object between the
    /// two fingers with its hemisphere (left: theta2 > 0, right: theta2 < 0; Fig. 14).
    #[inline]
    pub fn grasping_elbow(self) -> Elbow {
        match self {
            Side::Left => Elbow::Positive,
            Side::Right => Elbow::Negative,
        }
    }
}

/// Branch of the two-link inverse kinematics, by the sign of theta2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Elbow {
    Positive,
    Negative,
}

/// Link lengths of the finger of "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and
/// High-Speed Vision", section 4.1 (m).
pub const PAPER_L1: f64 = 0.0635;
/// Second link length of the paper's finger (m).
pub const PAPER_L2: f64 = 0.0365;
/// Radius of the paper's hemispherical fingertip (m).
pub const PAPER_TIP_RADIUS: f64 = 0.0085;
/// Distance of each finger base from the hand's centre line (m).
pub const PAPER_BASE_OFFSET: f64 = 0.045;
/// Default bound on |det A| (m) below which the rolling IK reports a singularity.
/// |det A| is at most (L1 / r)(L2 + r), 0.34 m for the paper's finger.
pub const DEFAULT_SINGULAR_TOLERANCE: f64 = 1e-4;

/// A planar 2-DoF finger with a hemispherical tip, validated at construction (also when
/// deserialized: through [`FingerGeometry`] and [`PlanarFinger::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "FingerGeometry", into = "FingerGeometry")
)]
pub struct PlanarFinger {
    l1: f64,
    l2: f64,
    tip_radius: f64,
    base_offset: f64,
    side: Side,
    singular_tolerance: f64,
}

/// The numbers that make a [`PlanarFinger`], as plain data (its serialized form).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
pub struct FingerGeometry {
    pub l1: f64,
    pub l2: f64,
    pub tip_radius: f64,
    pub base_offset: f64,
    pub side: Side,
    #[cfg_attr(feature = "serde", serde(default = "default_singular_tolerance"))]
    pub singular_tolerance: f64,
}

#[cfg(feature = "serde")]
fn default_singular_tolerance() -> f64 {
    DEFAULT_SINGULAR_TOLERANCE
}

impl TryFrom<FingerGeometry> for PlanarFinger {
    type Error = KinematicsError;
    fn try_from(g: FingerGeometry) -> Result<Self> {
        PlanarFinger::new(g.l1, g.l2, g.tip_radius, g.base_offset, g.side)?
            .with_singular_tolerance(g.singular_tolerance)
    }
}

impl From<PlanarFinger> for FingerGeometry {
    fn from(f: PlanarFinger) -> Self {
        Self {
            l1: f.l1,
            l2: f.l2,
            tip_radius: f.tip_radius,
            base_offset: f.base_offset,
            side: f.side,
            singular_tolerance: f.singular_tolerance,
        }
    }
}

/// `PlanarFinger(l1=.., l2=.., tip_radius=.., base_offset=.., side="left", singular_tolerance=..)`.
impl core::fmt::Display for PlanarFinger {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let side = match self.side {
            Side::Left => "left",
            Side::Right => "right",
        };
        write!(
            f,
            "PlanarFinger(l1={}, l2={}, tip_radius={}, base_offset={}, side={side:?}, singular_tolerance={})",
            self.l1, self.l2, self.tip_radius, self.base_offset, self.singular_tolerance
        )
    }
}

impl PlanarFinger {
    /// A finger with link lengths `l1`, `l2`, tip radius `tip_radius` and base offset
    /// `base_offset` (all in metres, all finite and positive except the offset, which
    /// may be zero).
    pub fn new(l1: f64, l2: f64, tip_radius: f64, base_offset: f64, side: Side) -> Result<Self> {
        positive("l1", l1)?;
        positive("l2", l2)?;
        positive("tip_radius", tip_radius)?;
        non_negative("base_offset", base_offset)?;
        Ok(Self { l1, l2, tip_radius, base_offset, side, singular_tolerance: DEFAULT_SINGULAR_TOLERANCE })
    }

    /// The finger of "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and
    /// High-Speed Vision", section 4.1.
    pub fn paper(side: Side) -> Self {
        Self {
            l1: PAPER_L1,
            l2: PAPER_L2,
            tip_radius: PAPER_TIP_RADIUS,
            base_offset: PAPER_BASE_OFFSET,
            side,
            singular_tolerance: DEFAULT_SINGULAR_TOLERANCE,
        }
    }

    /// The same finger with another singularity tolerance on |det A| (m, finite, >= 0).
    pub fn with_singular_tolerance(mut self, tolerance: f64) -> Result<Self> {
        non_negative("singular_tolerance", tolerance)?;
        self.singular_tolerance = tolerance;
        Ok(self)
    }

    #[inline]
    pub fn l1(&self) -> f64 {
        self.l1
    }
    #[inline]
    pub fn l2(&self) -> f64 {
        self.l2
    }
    #[inline]
    pub fn tip_radius(&self) -> f64 {
        self.tip_radius
    }
    #[inline]
    pub fn base_offset(&self) -> f64 {
        self.base_offset
    }
    #[inline]
    pub fn side(&self) -> Side {
        self.side
    }
    #[inline]
    pub fn singular_tolerance(&self) -> f64 {
        self.singular_tolerance
    }

    /// Position of joint 1 (the finger base) in frame R.
    #[inline]
    pub fn base(&self) -> Vector2<f64> {
        Vector2::new(0.0, self.side.sign() * self.base_offset)
    }

    /// Position of joint 2 in frame R.
    #[inline]
    pub fn joint2(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let (s1, c1) = q[0].sin_cos();
        self.base() + self.l1 * Vector2::new(c1, -s1)
    }

    /// Centre of the hemispherical tip in frame R.
    #[inline]
    pub fn tip_center(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        self.joint2(q) + self.l2 * Vector2::new(c12, -s12)
    }

    /// World (counter-clockwise) angle of link 2: `-(theta1 + theta2)`.
    #[inline]
    pub fn link2_angle(&self, q: &Vector2<f64>) -> f64 {
        -(q[0] + q[1])
    }

    /// Jacobian of the tip centre with respect to (theta1, theta2).
    #[inline]
    pub fn tip_jacobian(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        Matrix2::new(-self.l1 * s1 - self.l2 * s12, -self.l2 * s12, -self.l1 * c1 - self.l2 * c12, -self.l2 * c12)
    }

    /// Joint angles that put the tip centre at `target` (frame R) on the given elbow branch.
    ///
    /// Errors: a non-finite target, or one outside the reachable annulus
    /// `[|l1 - l2|, l1 + l2]` around the base.
    pub fn tip_center_ik(&self, target: &Vector2<f64>, elbow: Elbow) -> Result<Vector2<f64>> {
        finite("target.x", target[0])?;
        finite("target.y", target[1])?;
        let rel = target - self.base();
        let dist2 = rel.norm_squared();
        let distance = dist2.sqrt();
        let (min_reach, max_reach) = ((self.l1 - self.l2).abs(), self.l1 + self.l2);
        if distance > max_reach || distance < min_reach {
            return Err(KinematicsError::Unreachable { x: target[0], y: target[1], distance, min_reach, max_reach });
        }
        let cos2 = ((dist2 - self.l1 * self.l1 - self.l2 * self.l2) / (2.0 * self.l1 * self.l2)).clamp(-1.0, 1.0);
        let theta2 = match elbow {
            Elbow::Positive => cos2.acos(),
            Elbow::Negative => -cos2.acos(),
        };
        // World angle of link 1 is phi1 = -theta1; link 2 turns by -theta2 relative to it.
        let (s2, c2) = theta2.sin_cos();
        let phi_target = rel[1].atan2(rel[0]);
        let phi1 = phi_target + (self.l2 * s2).atan2(self.l1 + self.l2 * c2);
        Ok(Vector2::new(-phi1, theta2))
    }
}
