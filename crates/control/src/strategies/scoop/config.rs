//! The parameters of one high-speed scoop ("High-Speed Scooping through Dynamic
//! Manipulation: Model and Practice", Cha, Lee, Seo, sections III-V), as plain data.
//!
//! [`ScoopConfig::default`] holds the paper's values where the paper gives them
//! (gains (20, 20) before and (50, 100) after collision, 0.38 m/s, alpha = 55 deg,
//! d = 15 mm, a 57 mm card 0.76 mm thick) and this project's choices elsewhere (the
//! digit geometry, the torque limit, the detection thresholds, the arm's motion after
//! the strike). Everything is validated when a [`ScoopPlan`](super::ScoopPlan) is
//! built from it. SI units, radians.

/// One digit's geometry in the gripper frame (see [`FiveBarDigit`](super::FiveBarDigit)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
pub struct DigitGeometry {
    /// Motor axis position in the gripper frame (m).
    pub base_x: f64,
    pub base_z: f64,
    /// Length of each of the four links (m).
    pub link: f64,
    /// Fingertip extension beyond the distal joint (m).
    pub tip_length: f64,
}

/// Gains as the paper states them: position ("p") gains of a position-velocity
/// cascade, in 1/s, per digit, with one velocity gain (N m s/rad) for all motors.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
pub struct CascadeGains {
    pub finger: f64,
    pub thumb: f64,
}

/// Deserialized, every missing field takes [`ScoopConfig::default`]'s value; a digit's
/// geometry or a pair of gains is given whole.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct ScoopConfig {
    // --- gripper -------------------------------------------------------------
    pub thumb: DigitGeometry,
    pub finger: DigitGeometry,
    /// Smallest and largest angle between a digit's proximal links away from the
    /// linkage's singular (aligned or folded) configurations (rad).
    pub spread_min: f64,
    pub spread_max: f64,
    /// Mechanical stops of every motor (rad): the links stay below the palm.
    pub joint_min: f64,
    pub joint_max: f64,
    // --- task ------------------------------------------------------------------
    /// Card width along the strike (m) and thickness (m).
    pub card_width: f64,
    pub card_thickness: f64,
    /// Thumb's angle of attack at touchdown (rad): the acute angle between fingertip and
    /// ground (Fig. 2).
    pub alpha: f64,
    /// Distance of the finger's contact from the card's far edge G (m) (Fig. 2d).
    pub d: f64,
    /// Gap between the thumb tip and the card's near edge at touchdown (m): where the
    /// gripper is placed over the card.
    pub strike_gap: f64,
    /// Thumb motor-0 angle at touchdown (rad); with `alpha` it fixes the thumb.
    pub thumb_proximal_angle: f64,
    /// Height of the finger tip above the card's top at the thumb's touchdown (m).
    pub finger_clearance: f64,
    /// Goal of the thumb tip: this far beyond the finger tip along x (m) and this high
    /// above its touchdown height (m), so that it slides under the card and pinches it.
    pub thumb_goal_overshoot: f64,
    pub thumb_goal_lift: f64,
    /// Goal of the finger tip: this far below its touchdown position (m), pressing.
    pub finger_goal_press: f64,
    /// Single-digit experiments (Table I): only the thumb strikes; the finger holds
    /// `finger_park` (motor angles, rad) out of the way.
    pub single_digit: bool,
    pub finger_park: [f64; 2],
    // --- impedance ---------------------------------------------------------------
    pub velocity_gain: f64,
    pub approach_gains: CascadeGains,
    pub strike_gains: CascadeGains,
    /// Motor torque limit (N m).
    pub torque_limit: f64,
    /// Bound on how fast stiffness (N m/rad per s) and damping (N m s/rad per s) change.
    pub max_stiffness_rate: f64,
    pub max_damping_rate: f64,
    /// Low-pass time constant of the velocity estimate (s).
    pub velocity_time_constant: f64,
    // --- collision detection --------------------------------------------------
    /// Encoder deviation (rad) and motor effort change (N m) that mean contact; `+inf`
    /// switches one off. `debounce` consecutive samples.
    pub deviation_threshold: f64,
    pub effort_threshold: f64,
    pub debounce: u32,
    // --- arm -------------------------------------------------------------------
    /// The arm descends at `approach_speed` (m/s); on collision it decelerates at
    /// `stop_deceleration` (m/s^2) to rest, waits `close_time` (s) from the collision,
    /// lifts `lift_height` (m) at up to `lift_speed` (m/s), accelerating and braking at
    /// `lift_acceleration` (m/s^2), and holds `hold_time` (s).
    pub approach_speed: f64,
    pub stop_deceleration: f64,
    pub close_time: f64,
    pub lift_speed: f64,
    pub lift_acceleration: f64,
    pub lift_height: f64,
    pub hold_time: f64,
    /// Give up when no collision is seen this long after the start (s).
    pub approach_timeout: f64,
}

impl Default for ScoopConfig {
    fn default() -> Self {
        let digit = |x: f64| DigitGeometry { base_x: x, base_z: 0.0, link: 0.075, tip_length: 0.015 };
        Self {
            thumb: digit(-0.015),
            finger: digit(0.015),
            spread_min: 20f64.to_radians(),
            spread_max: 160f64.to_radians(),
            joint_min: 25f64.to_radians(),
            joint_max: 155f64.to_radians(),
            card_width: 0.057,
            card_thickness: 0.00076,
            alpha: 55f64.to_radians(),
            d: 0.015,
            strike_gap: 0.005,
            thumb_proximal_angle: 115f64.to_radians(),
            finger_clearance: 0.0003,
            thumb_goal_overshoot: 0.004,
            thumb_goal_lift: 0.006,
            finger_goal_press: 0.010,
            single_digit: false,
            finger_park: [40f64.to_radians(), 150f64.to_radians()],
            velocity_gain: 0.15 / (2.0 * core::f64::consts::PI),
            approach_gains: CascadeGains { finger: 20.0, thumb: 20.0 },
            strike_gains: CascadeGains { finger: 50.0, thumb: 100.0 },
            torque_limit: 1.5,
            max_stiffness_rate: 2000.0,
            max_damping_rate: 20.0,
            velocity_time_constant: 0.0005,
            deviation_threshold: 0.015,
            effort_threshold: f64::INFINITY,
            debounce: 2,
            approach_speed: 0.38,
            stop_deceleration: 100.0,
            close_time: 0.15,
            lift_speed: 0.4,
            lift_acceleration: 8.0,
            lift_height: 0.08,
            hold_time: 0.05,
            approach_timeout: 0.2,
        }
    }
}
