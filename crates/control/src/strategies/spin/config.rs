//! The parameters of the learned spin and of the finger-gaiting baseline ("Nonprehensile
//! Manipulation for Rapid Object Spinning via Multisensory Learning from Demonstration",
//! sections 4.3 and 5), as plain data. SI units, radians; validated when a controller is
//! built. The paper gives the control law (eq. 9), the catch timing (eq. 10), the camera
//! period (80 ms) and the motors; the gains, forces and clearances are this project's
//! (the paper's K_P = 20, K_D = 1500 V at 0.1233 N m/V look swapped and fit another
//! drive: see the experiment's calibration).

use super::hand::HandGeometry;
use super::profile::ProfileData;

/// Eq. 9's diagonal joint PD gains and the torque limit of the geared motors.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
pub struct PdGains {
    /// N m/rad, per joint.
    pub kp: [f64; 4],
    /// N m s/rad, per joint.
    pub kd: [f64; 4],
    /// |tau| at most this (N m): the 84:1 motor's rated 11.6 mN m at the joint.
    pub torque_limit: f64,
    /// Cut-off of the first-order filter on the encoders' finite-difference rate (Hz).
    pub velocity_cutoff_hz: f64,
}

impl Default for PdGains {
    fn default() -> Self {
        Self { kp: [6.0; 4], kd: [0.12; 4], torque_limit: 0.97, velocity_cutoff_hz: 80.0 }
    }
}

/// When eq. 10 fires the catch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum CatchTiming {
    /// As eq. 10 is written: at the first frame with `phi >= phi_d - omega (T_v + T_a)`
    /// (the next frame would come too late); the stop lands up to `omega T_v` short.
    Frame,
    /// Eq. 10 with the newest frame extrapolated at `omega` to every 1 kHz tick: fire when
    /// `phi + omega (t - t_frame) >= phi_d - omega T_a`.
    Extrapolated,
}

/// The learned spin.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct SpinConfig {
    pub hand: HandGeometry,
    pub gains: PdGains,
    /// The learned profile (GMR means on a uniform grid).
    pub profile: ProfileData,
    /// Normal squeeze of each tip (N) while the profile holds the disk (the paper learns
    /// only the tangential force; the grip that transmits it is this constant).
    pub grip_force: f64,
    /// How far inside the disk's surface the catch aims the tip centres (m), and the
    /// squeeze added then (N). The fingers wait where the profile ends and close radially.
    pub catch_squeeze: f64,
    pub catch_grip_force: f64,
    /// The rotation to reach, clockwise from the angle seen at the start (rad), in (0, 2 pi).
    pub target: f64,
    /// T_a of eq. 10: from the catch command until the disk stops turning (s).
    pub closing_time: f64,
    /// T_v of eq. 10: the camera's frame period (s).
    pub camera_period: f64,
    pub timing: CatchTiming,
    /// A disk seen turning in free rotation that slows below this rate (rad/s) has
    /// stalled short of the target: catch it now.
    pub stall_rate: f64,
    /// Catch anyway after this long in free rotation (s).
    pub max_free_rotation: f64,
}

impl Default for SpinConfig {
    fn default() -> Self {
        Self {
            hand: HandGeometry::SCALED,
            gains: PdGains::default(),
            profile: ProfileData {
                dt: 0.005,
                theta: vec![[0.0; 4]; 2],
                force: vec![[0.0; 2]; 2],
                t_contact: 0.0,
                t_spin: 0.0,
                t_release: 0.0,
            },
            grip_force: 3.0,
            catch_squeeze: 0.006,
            catch_grip_force: 3.0,
            target: core::f64::consts::PI,
            closing_time: 0.08,
            camera_period: 0.08,
            timing: CatchTiming::Extrapolated,
            stall_rate: 0.05,
            max_free_rotation: 5.0,
        }
    }
}

/// The finger-gaiting baseline: turns of at most `max_step`, camera-measured between them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct GaitingConfig {
    pub hand: HandGeometry,
    pub gains: PdGains,
    /// The rotation to reach (rad), in (0, 2 pi).
    pub target: f64,
    /// Largest single force-closure turn of the disk (rad): about 25 deg on the paper's hand.
    pub max_step: f64,
    /// Disk rotation per radian of the tips' arc about its centre: rolling tips turn the
    /// disk further than their arc ((R + r) / R from the centres' motion, plus the tips'
    /// own rotation).
    pub turn_ratio: f64,
    /// Stop once the measured remainder is below this (rad).
    pub tolerance: f64,
    pub grip_force: f64,
    pub open_clearance: f64,
    /// How far inside the surface the closed tips aim (m).
    pub squeeze: f64,
    /// Durations (s): repositioning the open fingers, closing, one turn, opening, and the
    /// wait at rest while the camera measures.
    pub reposition_time: f64,
    pub close_time: f64,
    pub turn_time: f64,
    pub open_time: f64,
    pub measure_time: f64,
    /// At most this many turns (the last ones are corrections).
    pub max_steps: u32,
}

impl Default for GaitingConfig {
    fn default() -> Self {
        Self {
            hand: HandGeometry::SCALED,
            gains: PdGains::default(),
            target: core::f64::consts::FRAC_PI_2,
            max_step: 25f64.to_radians(),
            turn_ratio: 1.5,
            tolerance: 0.3f64.to_radians(),
            grip_force: 3.0,
            open_clearance: 0.012,
            squeeze: 0.004,
            reposition_time: 1.0,
            close_time: 0.4,
            turn_time: 1.5,
            open_time: 0.4,
            measure_time: 0.5,
            max_steps: 16,
        }
    }
}
