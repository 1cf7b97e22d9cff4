//! Collision detection from proprioception alone, as a direct-drive joint allows
//! (its "transparency", "High-Speed Scooping through Dynamic Manipulation: Model and Practice"
//! (Cha, Lee, Seo) section IV-B): a joint whose encoder leaves its
//! baseline by more than a threshold, or whose motor effort leaves its baseline by
//! more than a threshold, for `debounce` consecutive samples, has collided.
//!
//! The baseline is what the joints read when the detector is armed (at rest under
//! gravity and the low approach gains), so static sag does not count as contact.

use nalgebra::SVector;

use super::error::{Element, ImpedanceError, Result, each, finite, positive_or_inf};

/// Thresholds and debouncing. A threshold of `+inf` switches that signal off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionConfig<const N: usize> {
    deviation_threshold: SVector<f64, N>,
    effort_threshold: SVector<f64, N>,
    debounce: u32,
}

impl<const N: usize> CollisionConfig<N> {
    /// `deviation_threshold` (rad) and `effort_threshold` (N m) per joint, `> 0` or
    /// `+inf`; `debounce` >= 1 consecutive samples over threshold.
    pub fn new(deviation_threshold: SVector<f64, N>, effort_threshold: SVector<f64, N>, debounce: u32) -> Result<Self> {
        each("deviation_threshold", &deviation_threshold, positive_or_inf)?;
        each("effort_threshold", &effort_threshold, positive_or_inf)?;
        if debounce == 0 {
            return Err(ImpedanceError::OutOfRange {
                name: "debounce",
                element: Element(None),
                value: 0.0,
                requirement: ">= 1 sample",
            });
        }
        Ok(Self { deviation_threshold, effort_threshold, debounce })
    }

    #[inline]
    pub fn deviation_threshold(&self) -> &SVector<f64, N> {
        &self.deviation_threshold
    }
    #[inline]
    pub fn effort_threshold(&self) -> &SVector<f64, N> {
        &self.effort_threshold
    }
    #[inline]
    pub fn debounce(&self) -> u32 {
        self.debounce
    }
}

/// Which proprioceptive signal crossed its threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CollisionSignal {
    /// The encoder left its baseline.
    EncoderDeviation,
    /// The motor effort (commanded torque, i.e. current) left its baseline.
    MotorEffort,
}

impl CollisionSignal {
    /// A lowercase name for logs and bindings.
    pub fn name(self) -> &'static str {
        match self {
            CollisionSignal::EncoderDeviation => "encoder_deviation",
            CollisionSignal::MotorEffort => "motor_effort",
        }
    }
}

/// A detected collision: when, on which joint, by which signal, by how much.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    /// Time of the sample that completed the debounce (s).
    pub t: f64,
    pub joint: usize,
    pub signal: CollisionSignal,
    /// |signal - baseline| at detection (rad or N m).
    pub value: f64,
    pub threshold: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionDetector<const N: usize> {
    config: CollisionConfig<N>,
    baseline: Option<(SVector<f64, N>, SVector<f64, N>)>,
    arm_pending: bool,
    over: u32,
    detected: Option<Collision>,
}

impl<const N: usize> CollisionDetector<N> {
    pub fn new(config: CollisionConfig<N>) -> Self {
        Self { config, baseline: None, arm_pending: false, over: 0, detected: None }
    }

    /// Arm on the next sample: that sample becomes the baseline.
    pub fn arm(&mut self) {
        self.arm_pending = true;
        self.baseline = None;
        self.over = 0;
        self.detected = None;
    }

    /// Stop watching (and forget any detection).
    pub fn disarm(&mut self) {
        self.arm_pending = false;
        self.baseline = None;
        self.over = 0;
        self.detected = None;
    }

    /// Watching for a collision (armed and none detected yet).
    pub fn is_armed(&self) -> bool {
        (self.arm_pending || self.baseline.is_some()) && self.detected.is_none()
    }

    /// The first collision since arming, if any.
    #[inline]
    pub fn detected(&self) -> Option<&Collision> {
        self.detected.as_ref()
    }

    /// Feed one sample: encoder positions `q` (rad) and motor efforts `effort` (N m) at
    /// time `t`. Returns the collision on the sample that detects it (once; later calls
    /// return `None` while [`detected`](Self::detected) keeps it).
    pub fn update(&mut self, t: f64, q: &SVector<f64, N>, effort: &SVector<f64, N>) -> Result<Option<Collision>> {
        finite("t", Element(None), t)?;
        each("encoder position", q, finite)?;
        each("motor effort", effort, finite)?;
        if self.detected.is_some() {
            return Ok(None);
        }
        if self.arm_pending {
            self.baseline = Some((*q, *effort));
            self.arm_pending = false;
            return Ok(None);
        }
        let Some((q0, e0)) = self.baseline else { return Ok(None) };
        // The joint and signal most over its threshold (ratio), if any is over.
        let mut worst: Option<(f64, usize, CollisionSignal, f64, f64)> = None;
        for i in 0..N {
            for (signal, value, threshold) in [
                (CollisionSignal::EncoderDeviation, (q[i] - q0[i]).abs(), self.config.deviation_threshold[i]),
                (CollisionSignal::MotorEffort, (effort[i] - e0[i]).abs(), self.config.effort_threshold[i]),
            ] {
                let ratio = value / threshold; // threshold > 0; inf gives 0
                if ratio > 1.0 && worst.is_none_or(|w| ratio > w.0) {
                    worst = Some((ratio, i, signal, value, threshold));
                }
            }
        }
        match worst {
            None => {
                self.over = 0;
                Ok(None)
            }
            Some((_, joint, signal, value, threshold)) => {
                self.over += 1;
                if self.over >= self.config.debounce {
                    let c = Collision { t, joint, signal, value, threshold };
                    self.detected = Some(c);
                    Ok(Some(c))
                } else {
                    Ok(None)
                }
            }
        }
    }

    #[inline]
    pub fn config(&self) -> &CollisionConfig<N> {
        &self.config
    }
}
