//! What the in-hand controller sees each tick: encoders and the newest camera estimate.

use nalgebra::SVector;

/// Joint order of the two-finger hand: left theta1, left theta2, right theta1, right theta2.
pub type HandJoints = SVector<f64, 4>;

/// The camera's estimate of the cube from one frame: centroid and orientation from the
/// binarised image. The orientation of a square is known only modulo 90 deg, so `theta`
/// lies in (-pi/4, pi/4]; the controller unwraps it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectEstimate {
    /// When the frame was exposed (ns, the loop's clock).
    pub t_ns: i64,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

/// One tick's measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InHandMeasurements {
    /// Encoder readings (rad), sampled this tick.
    pub joints: HandJoints,
    /// The newest camera estimate visible now (after its latency), if any arrived yet.
    pub camera: Option<ObjectEstimate>,
}
