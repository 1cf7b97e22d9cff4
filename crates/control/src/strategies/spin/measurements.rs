//! What the spin and gaiting controllers see each tick: the four joint encoders (1 kHz)
//! and the newest camera frame of the disk's angle (12.5 Hz, after its latency).

use nalgebra::Vector4;

/// The disk's orientation seen in one camera frame: the tag's angle, clockwise, known
/// modulo a turn (in (-pi, pi]); the controller unwraps successive frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskFrame {
    /// When the frame was exposed (ns, the loop's clock).
    pub t_ns: i64,
    pub angle: f64,
}

/// One tick's measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinMeasurements {
    /// Encoder readings (rad): left theta1, theta2, right theta1, theta2.
    pub joints: Vector4<f64>,
    /// The newest camera frame visible now, if one arrived yet.
    pub camera: Option<DiskFrame>,
}
