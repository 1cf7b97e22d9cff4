//! The learned spin as a phase machine ("Nonprehensile Manipulation for Rapid Object
//! Spinning via Multisensory Learning from Demonstration", sections 4.3 and 5.2).
//!
//! From its reset the controller plays the learned profile through eq. 9,
//! `tau = J(theta)^T F_d + K_P (theta_d - theta) + K_D (theta_d' - theta')`: the grasp,
//! the wind-up, the fling and the release, with the tangential force of the profile and
//! a constant normal grip while the tips hold the disk. Then the fingers wait open while
//! the camera's frames give the disk's rotation and rate, and eq. 10 fires the catch:
//! the fingers close on the disk and hold it. It reads encoders and camera frames only.

use nalgebra::Vector4;
use regrasp_rtloop::Period;

use super::config::SpinConfig;
use super::disk_tracker::DiskTracker;
use super::error::{Result, SpinError};
use super::hand::SpinHand;
use super::measurements::SpinMeasurements;
use super::pd::JointPd;
use super::phase::SpinPhase;
use super::profile::ProfileTable;
use crate::controller::Controller;
use crate::error::{ControlError, in_range, non_negative, positive};

/// One tick's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinCommand {
    /// Joint torques (N m), left theta1, theta2, right theta1, theta2.
    pub torque: Vector4<f64>,
    pub saturated: [bool; 4],
    /// The joint reference of this tick (rad).
    pub reference: Vector4<f64>,
    pub phase: SpinPhase,
}

/// The validated checks of a [`SpinConfig`] that are not the hand's, the gains' or the profile's.
pub(crate) fn target_in_turn(name: &'static str, target: f64) -> crate::Result<f64> {
    if target.is_finite() && target > 0.0 && target < core::f64::consts::TAU {
        Ok(target)
    } else {
        Err(ControlError::InvalidConfig { name, value: target, requirement: "in (0, 2 pi) rad, i.e. (0, 360) deg" })
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct SpinController {
    config: SpinConfig,
    hand: SpinHand,
    pd: JointPd,
    table: ProfileTable,
    tracker: DiskTracker,
    phase: SpinPhase,
    t0: Option<f64>,
    t_last: Option<i64>,
    t_catch: f64,
    seen_turning: bool,
    open_pose: Vector4<f64>,
    catch_pose: Vector4<f64>,
    reference: Vector4<f64>,
}

impl SpinController {
    pub fn new(config: SpinConfig) -> Result<Self> {
        let hand = SpinHand::new(config.hand)?;
        let pd = JointPd::new(config.gains)?;
        let table = ProfileTable::new(&config.profile)?;
        target_in_turn("target", config.target)?;
        in_range("grip_force", config.grip_force, 0.0, 100.0, "in [0, 100] N")?;
        in_range("catch_grip_force", config.catch_grip_force, 0.0, 100.0, "in [0, 100] N")?;
        in_range("catch_squeeze", config.catch_squeeze, 0.0, config.hand.tip_radius, "in [0, tip_radius] m")?;
        non_negative("closing_time", config.closing_time)?;
        positive("camera_period", config.camera_period)?;
        non_negative("stall_rate", config.stall_rate)?;
        positive("max_free_rotation", config.max_free_rotation)?;
        // The fingers wait where the profile leaves them, and the catch closes them
        // radially from there: the same stroke, so the same closing time, on every spin.
        let open_pose = table.at(table.duration()).theta;
        let tips = hand.tip_centers(&open_pose)?;
        let c = hand.center();
        let beta_left = (tips[0][1] - c[1]).atan2(tips[0][0] - c[0]) - core::f64::consts::FRAC_PI_2;
        let beta_right = (tips[1][1] - c[1]).atan2(tips[1][0] - c[0]) + core::f64::consts::FRAC_PI_2;
        let catch_pose = hand.pose(hand.contact_radius() - config.catch_squeeze, 0.5 * (beta_left + beta_right))?;
        Ok(Self {
            config,
            hand,
            pd,
            table,
            tracker: DiskTracker::default(),
            phase: SpinPhase::Grasp,
            t0: None,
            t_last: None,
            t_catch: 0.0,
            seen_turning: false,
            open_pose,
            catch_pose,
            reference: open_pose,
        })
    }

    #[inline]
    pub fn hand(&self) -> &SpinHand {
        &self.hand
    }
    #[inline]
    pub fn table(&self) -> &ProfileTable {
        &self.table
    }
    #[inline]
    pub fn tracker(&self) -> &DiskTracker {
        &self.tracker
    }
    /// The joint angles of the open fingers (free rotation) and of the catch (rad).
    pub fn poses(&self) -> (Vector4<f64>, Vector4<f64>) {
        (self.open_pose, self.catch_pose)
    }
    /// When the catch was commanded (s of the loop's clock), once it was.
    pub fn catch_time(&self) -> Option<f64> {
        matches!(self.phase, SpinPhase::Catch | SpinPhase::Hold).then_some(self.t_catch)
    }

    fn fault(&mut self, e: SpinError) -> SpinError {
        self.phase = SpinPhase::Fault;
        e
    }

    fn step(&mut self, t_ns: i64, m: &SpinMeasurements) -> Result<SpinCommand> {
        if let Some(previous_ns) = self.t_last.filter(|p| t_ns <= *p) {
            return Err(ControlError::NonMonotonicTime { t_ns, previous_ns }.into());
        }
        check_joints(m)?;
        let t0 = match self.t0 {
            Some(t0) => t0,
            None => {
                self.reset(t_ns, m)?;
                t_ns as f64 * 1e-9
            }
        };
        self.t_last = Some(t_ns);
        let t = t_ns as f64 * 1e-9;
        let q = m.joints;
        self.pd.observe(t, &q);
        let new_frame = self.tracker.observe(m.camera.as_ref())?;
        let s = t - t0;
        let c = &self.config;
        let (t_contact, t_spin, t_release) = self.table.phase_times();
        let end = self.table.duration();
        self.phase = match self.phase {
            SpinPhase::Grasp | SpinPhase::WindUp | SpinPhase::Spin | SpinPhase::Release => {
                if s < t_contact {
                    SpinPhase::Grasp
                } else if s < t_spin {
                    SpinPhase::WindUp
                } else if s < t_release {
                    SpinPhase::Spin
                } else if s < end {
                    SpinPhase::Release
                } else {
                    SpinPhase::FreeRotation
                }
            }
            SpinPhase::FreeRotation => {
                let fire = self.tracker.should_catch(t, c.target, c.closing_time, c.camera_period, c.timing, new_frame);
                // A disk seen turning that slows below the stall rate will not reach the
                // target: catch it where it is; so too once free rotation lasted too long.
                let rate = self.tracker.rate();
                self.seen_turning |= rate.is_some_and(|w| w >= c.stall_rate);
                let stalled = self.seen_turning && rate.is_some_and(|w| w < c.stall_rate);
                if fire || stalled || s - end > c.max_free_rotation {
                    self.t_catch = t;
                    SpinPhase::Catch
                } else {
                    SpinPhase::FreeRotation
                }
            }
            SpinPhase::Catch if t - self.t_catch >= c.closing_time => SpinPhase::Hold,
            other => other,
        };
        let zero = Vector4::zeros();
        let (theta_d, rate_d, feedforward) = match self.phase {
            SpinPhase::Grasp | SpinPhase::WindUp | SpinPhase::Spin | SpinPhase::Release => {
                let p = self.table.at(s);
                let grip = if matches!(self.phase, SpinPhase::WindUp | SpinPhase::Spin) { c.grip_force } else { 0.0 };
                (p.theta, p.theta_rate, self.hand.feedforward(&q, &p.force, grip)?)
            }
            SpinPhase::FreeRotation => (self.open_pose, zero, zero),
            SpinPhase::Catch | SpinPhase::Hold => {
                (self.catch_pose, zero, self.hand.feedforward(&q, &[0.0, 0.0], c.catch_grip_force)?)
            }
            SpinPhase::Fault => (self.reference, zero, zero),
        };
        self.reference = theta_d;
        let (torque, saturated) = self.pd.torque(&q, &theta_d, &rate_d, &feedforward)?;
        Ok(SpinCommand { torque, saturated, reference: theta_d, phase: self.phase })
    }
}

/// Every joint reading finite, or the error naming the first that is not.
pub(crate) fn check_joints(m: &SpinMeasurements) -> crate::Result<()> {
    for (i, name) in ["joints[0]", "joints[1]", "joints[2]", "joints[3]"].into_iter().enumerate() {
        if !m.joints[i].is_finite() {
            return Err(ControlError::NonFiniteMeasurement { name, value: m.joints[i] });
        }
    }
    Ok(())
}

/// What a spin and a gait both do at a reset: check the joints, restart the PD law's
/// rate estimate there and forget the disk's track; the reset's time (s).
pub(crate) fn restart(
    pd: &mut JointPd,
    tracker: &mut DiskTracker,
    t_ns: i64,
    m: &SpinMeasurements,
) -> crate::Result<f64> {
    check_joints(m)?;
    let t = t_ns as f64 * 1e-9;
    pd.reset(t, &m.joints);
    tracker.clear();
    Ok(t)
}

impl Controller for SpinController {
    type Config = SpinConfig;
    type Measurements = SpinMeasurements;
    type Command = SpinCommand;
    type Phase = SpinPhase;
    type Error = SpinError;

    fn config(&self) -> &SpinConfig {
        &self.config
    }
    /// Starts the profile at `t_ns` from the joints `m.joints`.
    fn reset(&mut self, t_ns: i64, m: &SpinMeasurements) -> Result<()> {
        let t = restart(&mut self.pd, &mut self.tracker, t_ns, m)?;
        self.phase = SpinPhase::Grasp;
        self.t0 = Some(t);
        self.t_last = None;
        self.seen_turning = false;
        self.reference = m.joints;
        Ok(())
    }
    /// One tick at `t_ns` (strictly increasing). The first tick of a controller never
    /// reset starts the profile. An unusable measurement is an error and leaves the
    /// controller in [`SpinPhase::Fault`], holding its last reference.
    fn update(&mut self, t_ns: i64, _period: Period, m: &SpinMeasurements) -> Result<SpinCommand> {
        self.step(t_ns, m).map_err(|e| self.fault(e))
    }
    fn phase(&self) -> SpinPhase {
        self.phase
    }
}
