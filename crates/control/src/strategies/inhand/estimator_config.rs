//! The noise figures and the friction model of the in-hand cube's state estimator
//! ([`super::estimator::AngleEstimator`]).

use crate::error::{Result, in_range, positive};

/// What the controller believes the cube's angle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum Belief {
    /// The newest camera frame (extrapolated over its age when `extrapolate_vision`).
    Camera,
    /// The state estimator: the fingers' rolling kinematics at the encoders' rate while in
    /// contact, a free spin with table friction after the release, each camera frame fused
    /// at its exposure instant (the latency undone by replaying the encoder history).
    Estimator,
}

/// The estimator's model. Angles in radians, times in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct EstimatorConfig {
    /// Standard deviation of a camera frame's angle (rad).
    pub camera_angle_std: f64,
    /// Standard deviation of the cube's rate given by the rolling kinematics of both
    /// fingers from the encoders' filtered rates (rad/s): the slip and the tips' give.
    pub rolling_rate_std: f64,
    /// Spectral density of the cube's angular acceleration while it rolls (rad^2/s^3).
    pub rolling_accel_psd: f64,
    /// Spectral density of the free cube's unmodelled angular acceleration (rad^2/s^3).
    pub free_accel_psd: f64,
    /// Coulomb friction of the free spin: the cube decelerates at
    /// `free_spin_friction * g / object_size` (rad/s^2) until it stops.
    pub free_spin_friction: f64,
    /// The share of its rate the cube keeps as the tips leave it (they drag on its faces
    /// for a few milliseconds of the release).
    pub release_rate_retained: f64,
    /// Standard deviation of that share.
    pub release_rate_spread: f64,
    /// Standard deviation of the angle at the start (rad): the cube is placed near 0.
    pub initial_angle_std: f64,
    /// While rotating, eq. 13 holds the fingers when the angle's standard deviation
    /// exceeds this (rad): the estimator's own form of a stale camera.
    pub max_angle_std: f64,
    /// The predicted catch counts the free spin's friction over the tips' travel (the cube
    /// arrives later, slower); false: it holds the estimated rate over the travel, as the
    /// camera rules' prediction does, so that the tips meet the cube early and push it on.
    pub catch_with_friction: bool,
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        Self {
            // Each value chosen on the in-hand campaign's seeds 20-39 (declared, with how, in
            // the experiment's calibration.py).
            camera_angle_std: 0.026_179_938_779_914_94, // 1.5 deg
            rolling_rate_std: 2.0,
            rolling_accel_psd: 1e4,
            free_accel_psd: 100.0,
            free_spin_friction: 0.3,
            release_rate_retained: 0.9,
            release_rate_spread: 0.05,
            initial_angle_std: 0.03,
            max_angle_std: 0.1,
            catch_with_friction: false,
        }
    }
}

impl EstimatorConfig {
    /// The config if every field is in range, else an error naming the first bad one.
    pub fn validated(self) -> Result<Self> {
        positive("estimator.camera_angle_std", self.camera_angle_std)?;
        positive("estimator.rolling_rate_std", self.rolling_rate_std)?;
        positive("estimator.rolling_accel_psd", self.rolling_accel_psd)?;
        positive("estimator.free_accel_psd", self.free_accel_psd)?;
        in_range("estimator.free_spin_friction", self.free_spin_friction, 0.0, 10.0, "within [0, 10]")?;
        in_range("estimator.release_rate_retained", self.release_rate_retained, 0.0, 2.0, "within [0, 2]")?;
        in_range("estimator.release_rate_spread", self.release_rate_spread, 0.0, 1.0, "within [0, 1]")?;
        positive("estimator.initial_angle_std", self.initial_angle_std)?;
        positive("estimator.max_angle_std", self.max_angle_std)?;
        Ok(self)
    }
}
