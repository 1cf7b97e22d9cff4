//! Validated configuration of the throw-and-catch controller.
//!
//! The throw-and-catch paper gives no numbers for its throw; the defaults are chosen here for the ViperX
//! 300 of `regrasp.plants.vx300s` (its torque limits and a throw its motors can make):
//! release 0.44 m in front of the base at 0.20 m, 1.6 m/s straight up (a 13 cm toss,
//! 0.163 s to the apex), a 0.25 s throw from rest 10 cm lower.

use nalgebra::Vector3;
use regrasp_kinematics::serial_chain::{IkOptions, JointVector};

use super::grasp::GraspChange;
use super::planner::PlanOptions;
use super::refinement::{RefinementOptions, ThrowResidual};
use crate::error::{ControlError, in_range, non_negative, positive};

/// Everything the controller needs before it starts. SI units, radians.
///
/// Deserialized, every missing field takes [`ThrowCatchConfig::default`]'s value; the
/// per-joint vectors (`kp`, `kd`, `torque_limit`) are lists of one entry per joint of the
/// chain (see [`validated`](Self::validated)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct ThrowCatchConfig {
    /// `x_d^O(0)`: where the object's centre is at release (world, m).
    pub release_position: Vector3<f64>,
    /// `v_{O,d}(0)`: the object's speed straight up at release (m/s).
    pub vertical_speed: f64,
    /// From rest to release (s).
    pub throw_duration: f64,
    /// `Δx_EE^O`: the desired grasp change.
    pub grasp_change: GraspChange,
    /// The refinement's residual this throw aims with (zero on the first iteration).
    pub residual: ThrowResidual,
    /// Bounds the residual must respect (its update's gain is not used here).
    pub refinement: RefinementOptions,
    /// Computed-torque gains (diagonal Kp, 1/s^2, and Kd, 1/s) and motor limits (N m).
    #[cfg_attr(feature = "serde", serde(with = "crate::joint_values"))]
    pub kp: JointVector,
    #[cfg_attr(feature = "serde", serde(with = "crate::joint_values"))]
    pub kd: JointVector,
    #[cfg_attr(feature = "serde", serde(with = "crate::joint_values"))]
    pub torque_limit: JointVector,
    /// Fraction of each motor's limit the plan may need by the model (the rest is for
    /// the feedback).
    pub torque_margin: f64,
    /// Largest joint rate the plan may ask for (rad/s).
    pub max_joint_speed: f64,
    /// Smallest singular value of the Jacobian the plan may pass through.
    pub singular_threshold: f64,
    /// The jaws are commanded open this long before the planned release (s): the
    /// gripper servo's response time, so that the pads leave the object at the release.
    pub open_lead: f64,
    /// The jaws are commanded closed this long before the apex (s).
    pub close_lead: f64,
    /// Jaw position targets (m) for holding and for open jaws.
    pub grip_closed: f64,
    pub grip_open: f64,
    /// Time after `reset` before camera frames count for the start pose (s): the grasp
    /// settles meanwhile.
    pub observe_time: f64,
    /// Camera frames averaged into the start pose `X^O(0)` (the object is at rest).
    pub start_frames: usize,
    /// Samples of Algorithm 1 computed per tick while planning.
    pub samples_per_tick: usize,
    /// Nominal control period (ns): the plan's sample spacing.
    pub period_ns: i64,
}

impl Default for ThrowCatchConfig {
    fn default() -> Self {
        let mut torque_limit = JointVector::zeros();
        torque_limit.as_mut_slice()[..6].copy_from_slice(&[35.0, 57.0, 25.0, 10.0, 35.0, 35.0]);
        Self {
            release_position: Vector3::new(0.44, 0.0, 0.20),
            vertical_speed: 1.6,
            throw_duration: 0.25,
            grasp_change: GraspChange { dx: 0.0, dz: -0.008, pitch: -20f64.to_radians() },
            residual: ThrowResidual::ZERO,
            refinement: RefinementOptions::default(),
            kp: JointVector::repeat(1600.0),
            kd: JointVector::repeat(80.0),
            torque_limit,
            torque_margin: 0.9,
            max_joint_speed: 12.0,
            singular_threshold: 0.02,
            open_lead: 0.0,
            close_lead: 0.035,
            grip_closed: 0.021,
            grip_open: 0.057,
            observe_time: 0.1,
            start_frames: 3,
            samples_per_tick: 50,
            period_ns: 1_000_000,
        }
    }
}

impl ThrowCatchConfig {
    /// The config if every field is in range for a chain of `dof` joints, else an error
    /// naming the first bad one. The per-joint vectors need `dof` entries (an unset one,
    /// NaN, is [`ControlError::WrongLength`]); entries past `dof` are set to zero.
    pub fn validated(mut self, dof: usize) -> Result<Self, ControlError> {
        for (name, v) in [("kp", &mut self.kp), ("kd", &mut self.kd), ("torque_limit", &mut self.torque_limit)] {
            let given = v.iter().take_while(|x| !x.is_nan()).count();
            if given < dof {
                return Err(ControlError::WrongLength { name, expected: dof, got: given });
            }
            v.as_mut_slice()[dof..].fill(0.0);
        }
        for (i, value) in self.release_position.iter().enumerate() {
            in_range(
                ["release_position.x", "release_position.y", "release_position.z"][i],
                *value,
                -5.0,
                5.0,
                "within [-5, 5] m",
            )?;
        }
        in_range("vertical_speed", self.vertical_speed, 0.05, 10.0, "within [0.05, 10] m/s")?;
        in_range("throw_duration", self.throw_duration, 0.05, 2.0, "within [0.05, 2] s")?;
        self.grasp_change.validated()?;
        let refinement = self.refinement.validated()?;
        self.residual.validated(&refinement)?;
        for i in 0..dof {
            in_range("kp", self.kp[i], 0.0, 1e7, "finite and >= 0")?;
            in_range("kd", self.kd[i], 0.0, 1e5, "finite and >= 0")?;
            positive("torque_limit", self.torque_limit[i])?;
        }
        in_range("torque_margin", self.torque_margin, 1e-3, 1.0, "within (0, 1]")?;
        positive("max_joint_speed", self.max_joint_speed)?;
        positive("singular_threshold", self.singular_threshold)?;
        in_range("open_lead", self.open_lead, 0.0, self.throw_duration, "within [0, throw_duration] s")?;
        in_range("close_lead", self.close_lead, 0.0, 0.5, "within [0, 0.5] s")?;
        for (name, value) in [("grip_closed", self.grip_closed), ("grip_open", self.grip_open)] {
            if !value.is_finite() {
                return Err(ControlError::InvalidConfig { name, value, requirement: "finite" });
            }
        }
        if self.grip_open <= self.grip_closed {
            return Err(ControlError::InvalidConfig {
                name: "grip_open",
                value: self.grip_open,
                requirement: "greater than grip_closed",
            });
        }
        non_negative("observe_time", self.observe_time)?;
        in_range("start_frames", self.start_frames as f64, 1.0, 1000.0, "within [1, 1000]")?;
        in_range("samples_per_tick", self.samples_per_tick as f64, 1.0, 1e6, ">= 1")?;
        in_range("period_ns", self.period_ns as f64, 1e4, 1e8, "within [1e4, 1e8] ns")?;
        Ok(self)
    }

    /// The control period (s).
    pub fn period(&self) -> f64 {
        self.period_ns as f64 * 1e-9
    }

    /// The planner's options from this config.
    pub fn plan_options(&self) -> PlanOptions {
        PlanOptions {
            period: self.period(),
            ik: IkOptions { max_iterations: 100, tolerance: 1e-9, damping: 1e-4, max_step: 0.2 },
            singular_threshold: self.singular_threshold,
            torque_limit: self.torque_limit,
            torque_margin: self.torque_margin,
            max_joint_speed: self.max_joint_speed,
        }
    }

    /// Samples a plan of this config needs: the throw and the flight to the apex
    /// (`vertical_speed / gravity`), at the period, with slack.
    pub fn plan_capacity(&self, gravity: f64) -> usize {
        let flight = self.vertical_speed / gravity.max(1e-3);
        ((self.throw_duration + flight) / self.period()).ceil() as usize + 16
    }
}
