//! The object's free flight after release (Algorithm 1's desired object trajectory
//! `x_d^O(t)`): gravity only, a constant spin about a fixed axis.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{ControlError, positive};

/// Pose, velocities and accelerations of a rigid body at one instant, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    pub pose: Isometry3<f64>,
    pub linear_velocity: Vector3<f64>,
    pub angular_velocity: Vector3<f64>,
    pub linear_acceleration: Vector3<f64>,
    pub angular_acceleration: Vector3<f64>,
}

impl BodyState {
    /// The state of a frame fixed on this body at `offset` (its pose in the body frame):
    /// velocities and accelerations of its origin by the rigid-body transport rules.
    pub fn carried(&self, offset: &Isometry3<f64>) -> BodyState {
        let pose = self.pose * offset;
        let r = pose.translation.vector - self.pose.translation.vector;
        let (w, al) = (self.angular_velocity, self.angular_acceleration);
        BodyState {
            pose,
            linear_velocity: self.linear_velocity + w.cross(&r),
            angular_velocity: w,
            linear_acceleration: self.linear_acceleration + al.cross(&r) + w.cross(&w.cross(&r)),
            angular_acceleration: al,
        }
    }

    /// A body at rest at `pose`.
    pub fn at_rest(pose: Isometry3<f64>) -> BodyState {
        BodyState {
            pose,
            linear_velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            linear_acceleration: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        }
    }
}

/// Free flight from a release state: `p(t) = p_r + v t + g t^2 / 2`, and a rotation by
/// `spin t` about `axis` (world) from the release orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallisticFlight {
    release: Isometry3<f64>,
    velocity: Vector3<f64>,
    spin: f64,
    axis: Unit<Vector3<f64>>,
    gravity: Vector3<f64>,
}

impl BallisticFlight {
    /// Flight from `release` (pose at t = 0) with linear `velocity` (m/s) and `spin`
    /// (rad/s) about `axis`, under `gravity` (m/s^2).
    pub fn new(
        release: Isometry3<f64>,
        velocity: Vector3<f64>,
        spin: f64,
        axis: Unit<Vector3<f64>>,
        gravity: Vector3<f64>,
    ) -> Result<Self, ControlError> {
        for (name, v) in
            [("release position", release.translation.vector), ("release velocity", velocity), ("gravity", gravity)]
        {
            if let Some(value) = v.iter().copied().find(|x| !x.is_finite()) {
                return Err(ControlError::InvalidConfig { name, value, requirement: "finite" });
            }
        }
        if !spin.is_finite() {
            return Err(ControlError::InvalidConfig { name: "spin", value: spin, requirement: "finite" });
        }
        positive("gravity magnitude", gravity.norm())?;
        Ok(Self { release, velocity, spin, axis, gravity })
    }

    /// The throw-and-catch paper's desired trajectory: released at `release`, straight up (against
    /// gravity) at `vertical_speed` (m/s, > 0), no spin.
    pub fn desired(
        release: Isometry3<f64>,
        vertical_speed: f64,
        axis: Unit<Vector3<f64>>,
        gravity: Vector3<f64>,
    ) -> Result<Self, ControlError> {
        positive("vertical_speed", vertical_speed)?;
        let up = -gravity / positive("gravity magnitude", gravity.norm())?;
        Self::new(release, up * vertical_speed, 0.0, axis, gravity)
    }

    /// The flight from `release` that is at `target` (a position) and turned by `turn`
    /// (rad, about `axis`) after `time` (s, > 0).
    pub fn reaching(
        release: Isometry3<f64>,
        target: &Vector3<f64>,
        turn: f64,
        time: f64,
        axis: Unit<Vector3<f64>>,
        gravity: Vector3<f64>,
    ) -> Result<Self, ControlError> {
        let t = positive("flight time", time)?;
        let velocity = (target - release.translation.vector - gravity * (0.5 * t * t)) / t;
        Self::new(release, velocity, turn / t, axis, gravity)
    }

    pub fn release(&self) -> &Isometry3<f64> {
        &self.release
    }
    pub fn velocity(&self) -> &Vector3<f64> {
        &self.velocity
    }
    pub fn spin(&self) -> f64 {
        self.spin
    }
    pub fn axis(&self) -> &Unit<Vector3<f64>> {
        &self.axis
    }
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// When the velocity along the vertical vanishes (s after release): the apex.
    pub fn apex_time(&self) -> f64 {
        let g = self.gravity.norm();
        (-self.velocity.dot(&self.gravity) / g / g).max(0.0)
    }

    /// The body's state `t` seconds after release.
    pub fn state(&self, t: f64) -> BodyState {
        let p = self.release.translation.vector + self.velocity * t + self.gravity * (0.5 * t * t);
        let rotation = UnitQuaternion::from_axis_angle(&self.axis, self.spin * t) * self.release.rotation;
        BodyState {
            pose: Isometry3::from_parts(Translation3::from(p), rotation),
            linear_velocity: self.velocity + self.gravity * t,
            angular_velocity: self.axis.into_inner() * self.spin,
            linear_acceleration: self.gravity,
            angular_acceleration: Vector3::zeros(),
        }
    }
}
