//! The cube's state estimator: a Kalman filter on (angle, rate), predicted at every
//! control tick from the fingers' rolling kinematics (while they hold the cube) or from the
//! free spin's friction model (after the release), and corrected by each camera frame at
//! its exposure instant. A frame arrives a latency late: the filter goes back to the tick
//! of its exposure in a fixed-size history, fuses it there, and replays the ticks since
//! (a fixed-lag replay), so the latency costs no accuracy as long as the encoders' ticks
//! since then are held.

use core::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix2, Vector2};

use super::estimator_config::EstimatorConfig;
use super::free_spin::FreeSpin;
use super::tick_history::TickHistory;

/// Ticks of history held (ms at 1 kHz): a frame exposed longer ago than this is dropped.
pub const HISTORY_TICKS: usize = 128;

/// What moved the cube during a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Rolling between the fingertips, with the rate the rolling kinematics give from the
    /// encoders (None where both fingers are singular).
    Rolling { rate: Option<f64> },
    /// Spinning free on the table.
    Free,
    /// The first tick of the free spin: the tips, leaving, took a share of the rate.
    Release,
}

/// What became of a camera frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameOutcome {
    Fused,
    /// Exposed before the oldest tick held: dropped.
    OutOfHistory,
}

#[derive(Debug, Clone, Copy)]
struct Tick {
    t_ns: i64,
    dt: f64,
    motion: Motion,
    /// The posterior after this tick.
    x: Vector2<f64>,
    p: Matrix2<f64>,
}

/// The filter. `reset`, then `tick` once per control tick and `fuse_frame` for each new frame.
#[derive(Debug, Clone)]
pub struct AngleEstimator {
    config: EstimatorConfig,
    spin: FreeSpin,
    /// (angle rad unwrapped, rate rad/s) now, and its covariance.
    x: Vector2<f64>,
    p: Matrix2<f64>,
    history: TickHistory<Tick, HISTORY_TICKS>,
}

impl AngleEstimator {
    /// `config` validated by the caller; `object_size` (m) sets the friction's deceleration.
    pub fn new(config: EstimatorConfig, object_size: f64) -> Self {
        let blank = Tick { t_ns: 0, dt: 0.0, motion: Motion::Free, x: Vector2::zeros(), p: Matrix2::zeros() };
        Self {
            config,
            spin: FreeSpin::new(config.free_spin_friction, object_size),
            x: Vector2::zeros(),
            p: Matrix2::zeros(),
            history: TickHistory::new(blank),
        }
    }

    /// Starts at `t_ns` with the cube at rest near angle 0 (placed so, the camera refines it).
    pub fn reset(&mut self, t_ns: i64) {
        self.x = Vector2::zeros();
        let s = self.config.initial_angle_std;
        self.p = Matrix2::new(s * s, 0.0, 0.0, 1e-4);
        self.history.clear();
        self.history.push(Tick { t_ns, dt: 0.0, motion: Motion::Free, x: self.x, p: self.p });
    }

    pub fn angle(&self) -> f64 {
        self.x[0]
    }

    pub fn rate(&self) -> f64 {
        self.x[1]
    }

    /// Standard deviation of the angle (rad).
    pub fn angle_std(&self) -> f64 {
        self.p[(0, 0)].max(0.0).sqrt()
    }

    pub fn free_spin(&self) -> &FreeSpin {
        &self.spin
    }

    /// One control tick ending at `t_ns`, `dt` seconds after the previous one.
    pub fn tick(&mut self, t_ns: i64, dt: f64, motion: Motion) {
        self.step(dt, motion);
        self.history.push(Tick { t_ns, dt, motion, x: self.x, p: self.p });
    }

    /// Fuses a frame exposed at `t_ns` showing the angle `theta` modulo 90 deg, at its
    /// exposure instant, then replays the ticks since.
    pub fn fuse_frame(&mut self, t_ns: i64, theta: f64) -> FrameOutcome {
        let Some(k) = self.tick_before(t_ns) else { return FrameOutcome::OutOfHistory };
        let Some(&at) = self.history.get(k) else { return FrameOutcome::OutOfHistory };
        (self.x, self.p) = (at.x, at.p);
        let next = self.history.get(k + 1).copied();
        // Forward from the tick before the exposure to the exposure, with the next tick's motion.
        let lead = next.map_or(0.0, |n| ((t_ns - at.t_ns) as f64 * 1e-9).min(n.dt));
        if let Some(n) = next {
            self.propagate(lead, n.motion);
        }
        self.correct_angle(theta);
        if let Some(n) = next {
            self.propagate(n.dt - lead, n.motion);
            self.after_prediction(n.motion);
            self.store(k + 1);
        }
        for j in k + 2..self.history.len() {
            let Some((dt, motion)) = self.history.get(j).map(|t| (t.dt, t.motion)) else { break };
            self.step(dt, motion);
            self.store(j);
        }
        FrameOutcome::Fused
    }

    /// The index of the newest tick at or before `t_ns`, if the history reaches back so far.
    fn tick_before(&self, t_ns: i64) -> Option<usize> {
        // The history is in time order: a binary search for the first tick after `t_ns`.
        let (mut lo, mut hi) = (0, self.history.len());
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.history.get(mid).is_some_and(|t| t.t_ns <= t_ns) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo.checked_sub(1)
    }

    fn store(&mut self, i: usize) {
        if let Some(t) = self.history.get_mut(i) {
            t.x = self.x;
            t.p = self.p;
        }
    }

    fn step(&mut self, dt: f64, motion: Motion) {
        self.propagate(dt, motion);
        self.after_prediction(motion);
    }

    /// What a tick adds to its prediction: the kinematics' rate while rolling, the tips'
    /// share of the rate at the release.
    fn after_prediction(&mut self, motion: Motion) {
        self.correct_rate(motion);
        if motion == Motion::Release {
            self.released();
        }
    }

    /// The rate scaled by the share the cube keeps as the tips leave it, with that
    /// share's uncertainty.
    fn released(&mut self) {
        let (kept, spread) = (self.config.release_rate_retained, self.config.release_rate_spread);
        let lost = spread * self.x[1];
        self.x[1] *= kept;
        let (a, b, d) = (self.p[(0, 0)], self.p[(0, 1)], self.p[(1, 1)]);
        self.p = symmetric(a, kept * b, kept * kept * d + lost * lost);
    }

    /// The prediction over `dt`: constant rate while rolling, friction's slowing when free;
    /// in either an unknown angular acceleration, constant over the step, of variance
    /// `psd / dt` (the discrete white-noise acceleration model, so that the filter's steady
    /// state is the alpha-beta filter's closed form).
    fn propagate(&mut self, dt: f64, motion: Motion) {
        let psd = match motion {
            Motion::Rolling { .. } => {
                self.x[0] += dt * self.x[1];
                self.config.rolling_accel_psd
            }
            Motion::Free | Motion::Release => {
                self.x =
                    Vector2::new(self.x[0] + self.spin.angle_after(self.x[1], dt), self.spin.rate_after(self.x[1], dt));
                self.config.free_accel_psd
            }
        };
        // F P F^T + Q with F = [1 dt; 0 1], written out on P's three entries.
        let (a, b, d) = (self.p[(0, 0)], self.p[(0, 1)], self.p[(1, 1)]);
        let (q_rate, dt2) = (psd * dt, dt * dt);
        let b_ahead = b + dt * d;
        self.p = symmetric(a + dt * (b + b_ahead) + 0.25 * psd * dt2 * dt, b_ahead + 0.5 * psd * dt2, d + q_rate);
    }

    fn correct_rate(&mut self, motion: Motion) {
        if let Motion::Rolling { rate: Some(rate) } = motion {
            let r = self.config.rolling_rate_std;
            self.correct(1, rate, r * r);
        }
    }

    /// The camera's angle, unwrapped (it is known modulo 90 deg) to the branch nearest the
    /// predicted angle.
    fn correct_angle(&mut self, theta: f64) {
        let turns = ((self.x[0] - theta) / FRAC_PI_2).round();
        let s = self.config.camera_angle_std;
        self.correct(0, theta + turns * FRAC_PI_2, s * s);
    }

    /// The scalar update of state component `i` measured as `z` with variance `r`:
    /// P - P e_i e_i^T P / s on P's three entries (the measured row scaled by r / s, which
    /// keeps its variance positive; the other variance less its squared covariance / s).
    fn correct(&mut self, i: usize, z: f64, r: f64) {
        let (a, b, d) = (self.p[(0, 0)], self.p[(0, 1)], self.p[(1, 1)]);
        let inverse = 1.0 / (self.p[(i, i)] + r);
        let gain = Vector2::new(self.p[(0, i)], self.p[(1, i)]) * inverse;
        self.x += gain * (z - self.x[i]);
        let kept = r * inverse;
        self.p = if i == 0 {
            symmetric(a * kept, b * kept, d - b * gain[1])
        } else {
            symmetric(a - b * gain[0], b * kept, d * kept)
        };
    }
}

/// The symmetric 2x2 matrix [a b; b d].
fn symmetric(a: f64, b: f64, d: f64) -> Matrix2<f64> {
    Matrix2::new(a, b, b, d)
}
