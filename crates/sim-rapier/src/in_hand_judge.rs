//! The judge of an in-hand regrasp, the rules of the Python experiment's judge
//! (`regrasp.experiments.inhand.judge`), from ground truth only.
//!
//! Success: at the end of the trial both fingers press on the cube with at least
//! `min_force`, it has turned by 90 deg within `angle_tolerance_deg`, it stands on the
//! table (centre within 5 mm of half its side above it) within reach of both fingers, and
//! is at rest (spin under `settle_rate_deg_s`, speed under `settle_speed`), the caught
//! stretch lasting at least `settle_time`. Failures are classed as the paper's Fig. 2,
//! from ground truth too (never from the controller's phase): the cube is let go where
//! both fingers' forces first stay under `min_force` for `LET_GO_S`; `rotating` (never
//! let go, or let go off the table or out of reach), `releasing` (not turned on to the
//! catch angle after it was let go), `catching` (caught wrong, dropped or knocked away).

/// One control tick's ground truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthSample {
    /// Time from the start of rotating (s).
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    /// Cube yaw unwrapped from its initial angle tick by tick (rad).
    pub theta: f64,
    /// Spin about z (rad/s).
    pub omega: f64,
    /// Speed on the table (m/s).
    pub speed: f64,
    /// The controller's phase index (`Phase as u8`): recorded beside the verdict, never
    /// read by the judge.
    pub phase: u8,
    pub force_left: f64,
    pub force_right: f64,
    /// Joint angles (rad), left theta1, theta2, right theta1, theta2.
    pub q: [f64; 4],
    /// Where each tip (left, right) touches the cube (world x, y), if it does.
    pub tip_contacts: [Option<[f64; 2]>; 2],
}

/// What counts as a successful regrasp (the experiment's `JudgeSpec` defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JudgeRules {
    pub angle_tolerance_deg: f64,
    pub min_force: f64,
    pub settle_rate_deg_s: f64,
    pub settle_speed: f64,
    pub settle_time: f64,
    /// The catch angle of the failure classes (the controller's `catch_theta_obj`, deg).
    pub catch_theta_obj_deg: f64,
}

impl Default for JudgeRules {
    fn default() -> Self {
        Self {
            angle_tolerance_deg: 10.0,
            min_force: 0.2,
            settle_rate_deg_s: 30.0,
            settle_speed: 0.02,
            settle_time: 0.02,
            catch_theta_obj_deg: 70.0,
        }
    }
}

/// Which phase a failed regrasp failed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    Rotating,
    Releasing,
    Catching,
}

/// The verdict and its figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InHandVerdict {
    pub success: bool,
    pub failure: Option<Failure>,
    /// From the start of rotating to the start of the final caught stretch (s), NaN if none.
    pub completion_s: f64,
    pub final_angle_deg: f64,
    pub max_angle_deg: f64,
    pub drift_m: f64,
}

/// How long both fingers must stay off the cube for it to count as let go (s).
const LET_GO_S: f64 = 0.01;
/// Finger bases (x, y) and reach L1 + L2 + r of the paper's hand.
const BASES: [(f64, f64); 2] = [(0.0, 0.045), (0.0, -0.045)];
const REACH: f64 = 0.0635 + 0.0365 + 0.0085;

/// Judges a trial's ground truth of a cube of side `size` (m).
pub fn judge(s: &[TruthSample], size: f64, rules: &JudgeRules) -> InHandVerdict {
    let (Some(first), Some(last)) = (s.first(), s.last()) else {
        return InHandVerdict {
            success: false,
            failure: Some(Failure::Rotating),
            completion_s: f64::NAN,
            final_angle_deg: f64::NAN,
            max_angle_deg: f64::NAN,
            drift_m: f64::NAN,
        };
    };
    let turned = |r: &TruthSample| (r.theta - first.theta).to_degrees();
    let at_rest =
        |r: &TruthSample| r.omega.to_degrees().abs() < rules.settle_rate_deg_s && r.speed < rules.settle_speed;
    let placed = |r: &TruthSample| {
        let on_table = (r.z - size / 2.0).abs() < 0.005;
        let in_reach = BASES.iter().all(|(bx, by)| (r.x - bx).hypot(r.y - by) < REACH + size / 2.0);
        on_table && in_reach
    };
    let caught = |r: &TruthSample| {
        let held = r.force_left >= rules.min_force && r.force_right >= rules.min_force;
        let aligned = (turned(r) - 90.0).abs() <= rules.angle_tolerance_deg;
        held && aligned && placed(r)
    };
    let stretch_start = |ok: &dyn Fn(&TruthSample) -> bool| -> f64 {
        if !ok(last) {
            return f64::NAN;
        }
        let start = s.iter().rposition(|r| !ok(r)).map_or(0, |i| i + 1);
        if last.t - s[start].t >= rules.settle_time { s[start].t } else { f64::NAN }
    };
    let completion = stretch_start(&caught);
    let success = completion.is_finite() && at_rest(last);
    let max_angle = s.iter().map(turned).fold(f64::NEG_INFINITY, f64::max);
    let failure = if success {
        None
    } else {
        match let_go(s, rules.min_force) {
            Some(k) if placed(&s[k]) => {
                let after = s[k..].iter().map(turned).fold(f64::NEG_INFINITY, f64::max);
                Some(if after < rules.catch_theta_obj_deg { Failure::Releasing } else { Failure::Catching })
            }
            _ => Some(Failure::Rotating),
        }
    };
    InHandVerdict {
        success,
        failure,
        completion_s: completion,
        final_angle_deg: turned(last),
        max_angle_deg: max_angle,
        drift_m: (last.x - first.x).hypot(last.y - first.y),
    }
}

/// The first sample (from the start of rotating) from which both fingers press the cube
/// with less than `min_force` for at least `LET_GO_S`, if any.
fn let_go(s: &[TruthSample], min_force: f64) -> Option<usize> {
    let mut start: Option<usize> = None;
    for (k, r) in s.iter().enumerate() {
        let off = r.t >= 0.0 && r.force_left < min_force && r.force_right < min_force;
        if !off {
            start = None;
            continue;
        }
        let first = *start.get_or_insert(k);
        if r.t - s[first].t >= LET_GO_S {
            return Some(first);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cube turned by `angle_deg` at every sample; both fingers press it before
    /// `release_t` and after `catch_t` (s), with the controller's phase given apart.
    fn series(release_t: f64, catch_t: f64, angle_deg: f64, phase: u8) -> Vec<TruthSample> {
        (0..400)
            .map(|k| {
                let t = k as f64 * 1e-3;
                let pressed = t < release_t || t >= catch_t;
                let force = if pressed { 2.0 } else { 0.0 };
                TruthSample {
                    t,
                    x: 0.1,
                    y: 0.0,
                    z: 0.025,
                    theta: (angle_deg * (t / 0.4)).to_radians(),
                    omega: 0.0,
                    speed: 0.0,
                    phase,
                    force_left: force,
                    force_right: force,
                    q: [0.0; 4],
                    tip_contacts: [None, None],
                }
            })
            .collect()
    }

    #[test]
    fn failure_classes_come_from_the_forces_not_the_phase() {
        let rules = JudgeRules::default();
        for phase in [0, 2, 4] {
            // Never let go: rotating, whatever phase the controller reports.
            assert_eq!(judge(&series(1.0, 1.0, 30.0, phase), 0.05, &rules).failure, Some(Failure::Rotating));
            // Let go at 0.02 s, turned to 30 deg only: releasing.
            assert_eq!(judge(&series(0.02, 1.0, 30.0, phase), 0.05, &rules).failure, Some(Failure::Releasing));
            // Let go, turned past 70 deg to 130 deg and held there: catching (caught wrong).
            assert_eq!(judge(&series(0.02, 0.1, 130.0, phase), 0.05, &rules).failure, Some(Failure::Catching));
        }
        // A flicker shorter than LET_GO_S is no let-go.
        let mut flicker = series(1.0, 1.0, 30.0, 0);
        for r in &mut flicker[10..15] {
            r.force_left = 0.0;
            r.force_right = 0.0;
        }
        assert_eq!(judge(&flicker, 0.05, &rules).failure, Some(Failure::Rotating));
    }
}
