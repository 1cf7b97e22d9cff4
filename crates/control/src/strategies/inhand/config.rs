//! Validated configuration of the in-hand regrasp controller, defaults from "Dynamic
//! In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision".

use regrasp_kinematics::{PlanarFinger, Side};

use super::estimator_config::{Belief, EstimatorConfig};
use crate::error::{ControlError, Result, in_range, non_negative, positive};
use crate::joint_servo::ServoGains;

/// When the catch starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum CatchTrigger {
    /// The in-hand paper, section 3.3: as soon as the object angle exceeds `catch_theta_obj`.
    Angle,
    /// Once the object angle exceeds `catch_earliest_theta`, as soon as the angle
    /// predicted for the moment the tips arrive (the camera's angular rate times the catch
    /// move's travel time plus `catch_lead_time`) reaches `catch_arrival_theta`. Not in the
    /// paper's section 3.3: it times the catch from vision, as its introduction describes
    /// ("catching position and timing are controlled via visual feedback").
    Predicted,
}

/// Everything the in-hand controller needs to know before it starts. Angles in radians.
///
/// Deserialized, every field but `object_size` defaults to [`InHandConfig::paper`]'s;
/// `object_size` has no default (it is NaN until set, which [`validated`](Self::validated)
/// refuses).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct InHandConfig {
    pub left: PlanarFinger,
    pub right: PlanarFinger,
    /// Side length D of the cube (m): the one object parameter known in advance (4.1).
    pub object_size: f64,
    /// Commanded angular velocity omega of eq. 13 while rotating (rad/s, > 0: counter-clockwise).
    pub omega: f64,
    /// Extrapolate the camera's object angle over each frame's age (latency plus the time
    /// since exposure) at the angular rate of the last frames. The in-hand paper uses its frames as
    /// they come (its latency is about a millisecond).
    pub extrapolate_vision: bool,
    /// Cap (rad/s) on the joint rates of eq. 13 while rotating: where eq. 13 asks for
    /// more, all four rates are scaled down together, so the motion keeps its direction
    /// (the cube turns slower but still in place).
    pub rotate_speed: f64,
    /// Release when theta_F of either finger exceeds this (the paper: 65 deg).
    pub release_theta_f: f64,
    /// Release target (theta1, theta2) of the left finger (the paper: -85, -85 deg).
    pub release_left: [f64; 2],
    /// Release target theta1 of the right finger in eq. 5's convention; its theta2 keeps
    /// the value of the previous cycle (the paper: theta_prev2). See `InHandConfig::paper`.
    pub release_right_theta1: f64,
    /// [`CatchTrigger::Angle`]: start catching when the object angle exceeds this
    /// (the paper: 70 deg).
    pub catch_theta_obj: f64,
    pub catch_trigger: CatchTrigger,
    /// [`CatchTrigger::Predicted`]: the earliest object angle at which a catch may start.
    pub catch_earliest_theta: f64,
    /// The object angle the predicted trigger aims the tips' arrival at (90 deg).
    pub catch_arrival_theta: f64,
    /// Lag (s) of the tips behind their references, added to the predicted travel time.
    pub catch_lead_time: f64,
    /// Time constant (s) of the first-order lag the joint references follow toward the
    /// release targets: the tips leave the spinning cube at full speed, then slow down,
    /// so they are still near when the catch calls them back (the paper's "response
    /// characteristics of each joint are adjusted"; its Fig. 14 shows the left theta2
    /// never nearing its -85 deg target).
    pub release_time_constant: f64,
    /// Reference speed (rad/s) of the joints while catching.
    pub catch_speed: f64,
    /// How far (m) the catch targets lie inside the cube's faces. The in-hand paper puts the
    /// fingertips at (x_init, Oy +- D/2): on the faces, 0. Placed there before the cube
    /// turns through 90 deg, one tip pushes it on and the other stops it at 90 deg.
    pub catch_squeeze: f64,
    /// How far (m) the fingertip references press into the faces while grasping and,
    /// once the catch targets are reached, while holding: the grip force.
    pub squeeze: f64,
    /// Reference speed (rad/s) of the joints pressing into the hold.
    pub hold_speed: f64,
    /// Time (ns) from the start of `Grasping` to the start of `Rotating`.
    pub grasp_duration_ns: i64,
    /// Joint servo gains and limits (all four joints).
    pub servo: ServoGains,
    /// Cut-off (Hz) of the first-order filter on encoder-differenced velocity.
    pub velocity_filter_hz: f64,
    /// Known delay (ns) from sampling the joints to the command acting (encoder transfer
    /// plus command transfer): the servo and the finger kinematics use the joint angles
    /// predicted that far ahead (measured angle + filtered velocity x delay), so that the
    /// loop delay costs no phase at the servo's crossover. 0: the measured angles.
    pub delay_compensation_ns: i64,
    /// Nominal control period (ns); the first tick and clamped jitter use it.
    pub period_ns: i64,
    /// The oldest camera frame (ns since its exposure) eq. 13 may roll the cube by: past
    /// it (dropped frames, a stalled camera) the rotation holds until a fresh frame.
    pub max_camera_age_ns: i64,
    /// The fastest a joint can turn (rad/s): an encoder reading that differs from the
    /// previous one by more than this times the period is taken for a glitch (a spike, a
    /// count that was stuck and jumps) and replaced by the joint's prediction (previous
    /// angle + filtered velocity x period). A reading that stays on the jumped value the
    /// next tick is a real step and is taken up, the velocity estimate not seeing the jump.
    pub max_joint_rate: f64,
    /// What the release, the catch and eq. 13 take for the cube's angle: the newest camera
    /// frame (the paper's and the vision-timed rules) or the state estimator.
    pub belief: Belief,
    /// The state estimator's model (used with [`Belief::Estimator`]).
    pub estimator: EstimatorConfig,
}

impl Default for InHandConfig {
    /// The paper's strategy with `object_size` unset (NaN).
    fn default() -> Self {
        Self::paper(f64::NAN)
    }
}

impl InHandConfig {
    /// The paper's strategy on its fingers, for a cube of side `object_size`.
    ///
    /// The right finger's release theta1 is +85 deg here. The paper gives -85 deg for both
    /// fingers, but with the joint convention of its eq. 5 (both fingers turn clockwise
    /// for a positive rate) -85 deg would swing the right fingertip through the cube; the
    /// real hand's right finger is mirrored, so its -85 deg is our +85 deg (away from the
    /// cube, like the left finger's).
    pub fn paper(object_size: f64) -> Self {
        Self {
            left: PlanarFinger::paper(Side::Left),
            right: PlanarFinger::paper(Side::Right),
            object_size,
            omega: 15.0,
            extrapolate_vision: false,
            rotate_speed: 40.0,
            release_theta_f: 65f64.to_radians(),
            release_left: [-85f64.to_radians(), -85f64.to_radians()],
            release_right_theta1: 85f64.to_radians(),
            catch_theta_obj: 70f64.to_radians(),
            catch_trigger: CatchTrigger::Angle,
            catch_earliest_theta: 55f64.to_radians(),
            catch_arrival_theta: 90f64.to_radians(),
            catch_lead_time: 0.01,
            release_time_constant: 0.08,
            catch_speed: 40.0,
            catch_squeeze: 0.0,
            squeeze: 0.004,
            hold_speed: 2.0,
            grasp_duration_ns: 20_000_000,
            servo: ServoGains::default(),
            velocity_filter_hz: 300.0,
            delay_compensation_ns: 0,
            period_ns: 1_000_000,
            // 25 ms: ten times the nominal age (latency 1 ms + a 700 fps frame + a tick).
            max_camera_age_ns: 25_000_000,
            // Twice the fastest joint rate the simulated hand reaches in a regrasp (about
            // 54 rad/s, torque-limited at the release); a one-tick spike of 0.1 rad is 100.
            max_joint_rate: 100.0,
            belief: Belief::Camera,
            estimator: EstimatorConfig::default(),
        }
    }

    /// The strategy as regrasp runs it on a realistic loop (encoders one period late,
    /// commands one period later): the paper's with the refits of the in-hand experiment
    /// (each declared in its calibration, with the seeds it was chosen on): the servo at
    /// kp 3 / kd 0.05 (8 / 0.08 oscillate with the 2 ms delay), a 1 kHz velocity filter
    /// (less phase lag than 300 Hz), an 8 mm grip preload (the weaker servo lets the heavy
    /// cube slip at 4 mm), and the vision-timed catch: camera angles extrapolated over
    /// their age, the catch fired when the angle predicted for the tips' arrival reaches
    /// 90 deg, 5 ms early. The Python experiment's defaults are these (one source).
    pub fn realistic_loop(object_size: f64) -> Self {
        Self {
            extrapolate_vision: true,
            catch_trigger: CatchTrigger::Predicted,
            catch_lead_time: 0.005,
            squeeze: 0.008,
            servo: ServoGains { kp: 3.0, kd: 0.05, ..ServoGains::default() },
            velocity_filter_hz: 1000.0,
            ..Self::paper(object_size)
        }
    }

    /// The config if every field is in range, else an error naming the first bad one.
    pub fn validated(self) -> Result<Self> {
        if self.left.side() != Side::Left || self.right.side() != Side::Right {
            return Err(ControlError::InvalidConfig {
                name: "fingers",
                value: f64::NAN,
                requirement: "a left and a right finger",
            });
        }
        positive("object_size", self.object_size)?;
        in_range("omega", self.omega, -200.0, 200.0, "finite, within [-200, 200] rad/s")?;
        positive("rotate_speed", self.rotate_speed)?;
        in_range("release_theta_f", self.release_theta_f, -1.6, 1.6, "within [-pi/2, pi/2] rad")?;
        in_range("release_left.theta1", self.release_left[0], -3.2, 3.2, "within [-pi, pi] rad")?;
        in_range("release_left.theta2", self.release_left[1], -3.2, 3.2, "within [-pi, pi] rad")?;
        in_range("release_right_theta1", self.release_right_theta1, -3.2, 3.2, "within [-pi, pi] rad")?;
        in_range("catch_theta_obj", self.catch_theta_obj, 0.0, 1.6, "within [0, pi/2] rad")?;
        in_range("catch_earliest_theta", self.catch_earliest_theta, 0.0, 1.6, "within [0, pi/2] rad")?;
        in_range("catch_arrival_theta", self.catch_arrival_theta, 0.0, 3.2, "within [0, pi] rad")?;
        in_range("catch_lead_time", self.catch_lead_time, 0.0, 0.1, "within [0, 0.1] s")?;
        in_range("release_time_constant", self.release_time_constant, 1e-4, 10.0, "within [1e-4, 10] s")?;
        positive("catch_speed", self.catch_speed)?;
        in_range("catch_squeeze", self.catch_squeeze, -0.01, 0.01, "within [-0.01, 0.01] m")?;
        in_range("squeeze", self.squeeze, 0.0, 0.01, "within [0, 0.01] m")?;
        positive("hold_speed", self.hold_speed)?;
        non_negative("grasp_duration_ns", self.grasp_duration_ns as f64)?;
        self.servo.validated()?;
        positive("velocity_filter_hz", self.velocity_filter_hz)?;
        in_range("delay_compensation_ns", self.delay_compensation_ns as f64, 0.0, 1e8, "within [0, 1e8] ns (0.1 s)")?;
        positive("period_ns", self.period_ns as f64)?;
        positive("max_camera_age_ns", self.max_camera_age_ns as f64)?;
        positive("max_joint_rate", self.max_joint_rate)?;
        self.estimator.validated()?;
        Ok(self)
    }
}
