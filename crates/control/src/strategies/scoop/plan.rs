//! A validated scoop: the configurations the gripper assumes before and after the
//! collision, computed from the task (alpha, d, the card) and the digits' kinematics.
//!
//! At touchdown the thumb's motor 0 sits at `thumb_proximal_angle` and its fingertip
//! at `alpha` (the fingertip direction is motor 1's angle), so its tip touches the
//! ground `strike_gap` short of the card's near edge. The finger's tip is placed over
//! the card at `d` from the far edge, `finger_clearance` above the card. The goal
//! (Fig. 4c) sends the thumb tip under the finger, `thumb_goal_overshoot` beyond it and
//! `thumb_goal_lift` above the ground, and the finger `finger_goal_press` into the card:
//! the two goals overlap, so the digits pinch whatever lies between them.

use core::f64::consts::FRAC_PI_2;

use nalgebra::{SVector, Vector2};
use regrasp_kinematics::Elbow;

use super::config::{CascadeGains, DigitGeometry, ScoopConfig};
use super::error::{Result, ScoopError, finite, non_negative, positive};
use super::five_bar::FiveBarDigit;
use crate::impedance::{CollisionConfig, GainRateLimit, ImpedanceConfig, JointGains, ReflexConfig, Setpoint};

/// Joint order of the gripper's four motors.
pub const JOINT_NAMES: [&str; 4] = ["thumb_m0", "thumb_m1", "finger_m0", "finger_m1"];

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoopPlan {
    config: ScoopConfig,
    thumb: FiveBarDigit,
    finger: FiveBarDigit,
    approach: SVector<f64, 4>,
    goal: SVector<f64, 4>,
    thumb_touchdown: Vector2<f64>,
    finger_touchdown: Vector2<f64>,
}

fn digit(name: &'static str, g: &DigitGeometry, c: &ScoopConfig) -> Result<FiveBarDigit> {
    FiveBarDigit::new(
        name,
        Vector2::new(g.base_x, g.base_z),
        g.link,
        g.tip_length,
        c.spread_min,
        c.spread_max,
        c.joint_min,
        c.joint_max,
    )
}

fn check_gains(prefix_finger: &'static str, prefix_thumb: &'static str, g: &CascadeGains) -> Result<()> {
    non_negative(prefix_finger, g.finger)?;
    non_negative(prefix_thumb, g.thumb)?;
    Ok(())
}

fn positive_or_inf(name: &'static str, value: f64) -> Result<f64> {
    if value == f64::INFINITY { Ok(value) } else { positive(name, value) }
}

/// Every scalar parameter in range (the kinematic feasibility is checked apart).
fn check_parameters(c: &ScoopConfig) -> Result<()> {
    positive("card_width", c.card_width)?;
    positive("card_thickness", c.card_thickness)?;
    finite("alpha", c.alpha)?;
    if !(c.alpha > 0.0 && c.alpha < FRAC_PI_2) {
        return Err(ScoopError::InvalidParameter { name: "alpha", value: c.alpha, requirement: "in (0, pi/2) rad" });
    }
    finite("d", c.d)?;
    if !(c.d >= 0.0 && c.d < c.card_width) {
        return Err(ScoopError::InvalidParameter { name: "d", value: c.d, requirement: "in [0, card_width) m" });
    }
    non_negative("strike_gap", c.strike_gap)?;
    finite("thumb_proximal_angle", c.thumb_proximal_angle)?;
    non_negative("finger_clearance", c.finger_clearance)?;
    finite("thumb_goal_overshoot", c.thumb_goal_overshoot)?;
    finite("thumb_goal_lift", c.thumb_goal_lift)?;
    finite("finger_goal_press", c.finger_goal_press)?;
    finite("finger_park[0]", c.finger_park[0])?;
    finite("finger_park[1]", c.finger_park[1])?;
    non_negative("velocity_gain", c.velocity_gain)?;
    check_gains("approach_gains.finger", "approach_gains.thumb", &c.approach_gains)?;
    check_gains("strike_gains.finger", "strike_gains.thumb", &c.strike_gains)?;
    positive_or_inf("torque_limit", c.torque_limit)?;
    positive_or_inf("max_stiffness_rate", c.max_stiffness_rate)?;
    positive_or_inf("max_damping_rate", c.max_damping_rate)?;
    non_negative("velocity_time_constant", c.velocity_time_constant)?;
    positive_or_inf("deviation_threshold", c.deviation_threshold)?;
    positive_or_inf("effort_threshold", c.effort_threshold)?;
    if c.debounce == 0 {
        return Err(ScoopError::InvalidParameter { name: "debounce", value: 0.0, requirement: ">= 1 sample" });
    }
    positive("approach_speed", c.approach_speed)?;
    positive("stop_deceleration", c.stop_deceleration)?;
    non_negative("close_time", c.close_time)?;
    positive("lift_speed", c.lift_speed)?;
    positive("lift_acceleration", c.lift_acceleration)?;
    non_negative("lift_height", c.lift_height)?;
    non_negative("hold_time", c.hold_time)?;
    positive("approach_timeout", c.approach_timeout)?;
    Ok(())
}

/// Why a configuration is infeasible, for the error message.
#[derive(Clone, Copy)]
enum Blame {
    Thumb,
    Finger,
    ThumbGoal,
    FingerGoal,
}

impl ScoopPlan {
    /// Validate `config` and compute the approach and goal configurations. A task the
    /// gripper cannot assume is [`ScoopError::Unreachable`], naming `alpha` or `d` and the
    /// range of it the gripper can reach with the other parameters fixed.
    pub fn new(config: &ScoopConfig) -> Result<Self> {
        check_parameters(config)?;
        let thumb = digit("thumb", &config.thumb, config)?;
        let finger = digit("finger", &config.finger, config)?;
        match Self::solve(config, &thumb, &finger) {
            Ok(plan) => Ok(plan),
            Err(blame) => Err(Self::explain(config, &thumb, &finger, blame)),
        }
    }

    fn solve(c: &ScoopConfig, thumb: &FiveBarDigit, finger: &FiveBarDigit) -> core::result::Result<Self, Blame> {
        let q_thumb = Vector2::new(c.thumb_proximal_angle, c.alpha);
        thumb.check_regular(&q_thumb).map_err(|_| Blame::Thumb)?;
        let thumb_touchdown = thumb.tip(&q_thumb);
        let finger_touchdown =
            thumb_touchdown + Vector2::new(c.strike_gap + c.card_width - c.d, c.card_thickness + c.finger_clearance);
        let thumb_goal = thumb
            .tip_ik(
                &Vector2::new(finger_touchdown.x + c.thumb_goal_overshoot, thumb_touchdown.y + c.thumb_goal_lift),
                Elbow::Negative,
            )
            .map_err(|_| Blame::ThumbGoal)?;
        let (q_finger, finger_goal) = if c.single_digit {
            let park = Vector2::new(c.finger_park[0], c.finger_park[1]);
            finger.check_regular(&park).map_err(|_| Blame::FingerGoal)?;
            (park, park)
        } else {
            let q = finger.tip_ik(&finger_touchdown, Elbow::Positive).map_err(|_| Blame::Finger)?;
            let goal = finger
                .tip_ik(&(finger_touchdown - Vector2::new(0.0, c.finger_goal_press)), Elbow::Positive)
                .map_err(|_| Blame::FingerGoal)?;
            (q, goal)
        };
        Ok(Self {
            config: *c,
            thumb: *thumb,
            finger: *finger,
            approach: SVector::<f64, 4>::new(q_thumb.x, q_thumb.y, q_finger.x, q_finger.y),
            goal: SVector::<f64, 4>::new(thumb_goal.x, thumb_goal.y, finger_goal.x, finger_goal.y),
            thumb_touchdown,
            finger_touchdown: if c.single_digit { finger.tip(&q_finger) } else { finger_touchdown },
        })
    }

    /// Name the parameter to blame and the range of it that works: `alpha` when the thumb
    /// itself cannot take it or when no finger distance works with it, else `d`.
    fn explain(c: &ScoopConfig, thumb: &FiveBarDigit, finger: &FiveBarDigit, blame: Blame) -> ScoopError {
        let why = match blame {
            Blame::Thumb => "the thumb's linkage cannot take that attack angle",
            Blame::ThumbGoal => "the thumb cannot reach under the finger",
            Blame::Finger => "the finger cannot reach the card there",
            Blame::FingerGoal => "the finger cannot press the card there",
        };
        let feasible_d = |d: f64| Self::solve(&ScoopConfig { d, ..*c }, thumb, finger).is_ok();
        let (dmin, dmax) = match blame {
            Blame::Thumb => (f64::NAN, f64::NAN),
            _ => feasible_interval(feasible_d, 0.0, c.card_width, c.d),
        };
        if dmin.is_finite() {
            return ScoopError::Unreachable { name: "d", value: c.d, min: dmin, max: dmax, why };
        }
        let feasible_alpha = |alpha: f64| Self::solve(&ScoopConfig { alpha, ..*c }, thumb, finger).is_ok();
        let (amin, amax) = feasible_interval(feasible_alpha, 0.0, FRAC_PI_2, c.alpha);
        ScoopError::Unreachable { name: "alpha", value: c.alpha, min: amin, max: amax, why }
    }

    #[inline]
    pub fn config(&self) -> &ScoopConfig {
        &self.config
    }
    #[inline]
    pub fn thumb(&self) -> &FiveBarDigit {
        &self.thumb
    }
    #[inline]
    pub fn finger(&self) -> &FiveBarDigit {
        &self.finger
    }
    /// Motor angles held during the approach, in [`JOINT_NAMES`] order (rad).
    #[inline]
    pub fn approach(&self) -> &SVector<f64, 4> {
        &self.approach
    }
    /// Motor angles commanded on collision (rad).
    #[inline]
    pub fn goal(&self) -> &SVector<f64, 4> {
        &self.goal
    }
    /// The thumb tip at touchdown in the gripper frame (m): its z is how far below the
    /// motor axes the ground is when the thumb touches it.
    #[inline]
    pub fn thumb_touchdown(&self) -> Vector2<f64> {
        self.thumb_touchdown
    }
    /// The finger tip at touchdown in the gripper frame (m).
    #[inline]
    pub fn finger_touchdown(&self) -> Vector2<f64> {
        self.finger_touchdown
    }

    /// The reflex controller's configuration for this plan.
    pub fn reflex_config(&self) -> Result<ReflexConfig<4>> {
        let c = &self.config;
        let kv = SVector::<f64, 4>::repeat(c.velocity_gain);
        let per_joint = |g: &CascadeGains| SVector::<f64, 4>::new(g.thumb, g.thumb, g.finger, g.finger);
        let threshold = |x: f64| SVector::<f64, 4>::repeat(x);
        Ok(ReflexConfig {
            impedance: ImpedanceConfig::new(
                SVector::repeat(c.torque_limit),
                GainRateLimit::uniform(c.max_stiffness_rate, c.max_damping_rate)?,
            )?,
            collision: CollisionConfig::new(
                threshold(c.deviation_threshold),
                threshold(c.effort_threshold),
                c.debounce,
            )?,
            velocity_time_constant: c.velocity_time_constant,
            approach: Setpoint::hold(self.approach)?,
            approach_gains: JointGains::from_cascade(per_joint(&c.approach_gains), kv)?,
            goal: Setpoint::hold(self.goal)?,
            reflex_gains: JointGains::from_cascade(per_joint(&c.strike_gains), kv)?,
        })
    }

    /// The range of `alpha` (rad) this configuration can reach with its other
    /// parameters fixed; `(NaN, NaN)` when none.
    pub fn alpha_range(config: &ScoopConfig) -> Result<(f64, f64)> {
        check_parameters(config)?;
        let thumb = digit("thumb", &config.thumb, config)?;
        let finger = digit("finger", &config.finger, config)?;
        let ok = |alpha: f64| Self::solve(&ScoopConfig { alpha, ..*config }, &thumb, &finger).is_ok();
        Ok(feasible_interval(ok, 0.0, FRAC_PI_2, config.alpha))
    }

    /// The range of `d` (m) this configuration can reach with its other parameters fixed.
    pub fn d_range(config: &ScoopConfig) -> Result<(f64, f64)> {
        check_parameters(config)?;
        let thumb = digit("thumb", &config.thumb, config)?;
        let finger = digit("finger", &config.finger, config)?;
        let ok = |d: f64| Self::solve(&ScoopConfig { d, ..*config }, &thumb, &finger).is_ok();
        Ok(feasible_interval(ok, 0.0, config.card_width, config.d))
    }
}

/// The feasible interval of a parameter on the open interval (lo, hi): scanned on a
/// grid, then each end refined by bisection. When several intervals are feasible, the
/// one nearest `near` is returned. `(NaN, NaN)` when no grid point is feasible.
fn feasible_interval(ok: impl Fn(f64) -> bool, lo: f64, hi: f64, near: f64) -> (f64, f64) {
    const N: usize = 360;
    let x = |i: usize| lo + (hi - lo) * (i as f64 + 0.5) / N as f64;
    let mut best: Option<(usize, usize)> = None;
    let mut i = 0;
    while i < N {
        if !ok(x(i)) {
            i += 1;
            continue;
        }
        let start = i;
        while i + 1 < N && ok(x(i + 1)) {
            i += 1;
        }
        let distance = |(a, b): (usize, usize)| {
            if near < x(a) {
                x(a) - near
            } else if near > x(b) {
                near - x(b)
            } else {
                0.0
            }
        };
        if best.is_none_or(|b| distance((start, i)) < distance(b)) {
            best = Some((start, i));
        }
        i += 1;
    }
    let Some((a, b)) = best else { return (f64::NAN, f64::NAN) };
    let refine = |mut inside: f64, mut outside: f64| {
        for _ in 0..40 {
            let mid = 0.5 * (inside + outside);
            if ok(mid) { inside = mid } else { outside = mid }
        }
        inside
    };
    let min = if a == 0 { refine(x(0), lo) } else { refine(x(a), x(a - 1)) };
    let max = if b == N - 1 { refine(x(N - 1), hi) } else { refine(x(b), x(b + 1)) };
    (min, max)
}
