//! What the four-finger controller reads each tick.

use super::hand::{FINGERS, JOINTS};

/// The joint encoders (rad, thumb's four first, then index, middle, ring) and each
/// fingertip sensor's force: the force the fingertip applies to the object (N), in the
/// sensor's frame (the tip frame of the finger's chain). A real F/T sensor reads the
/// opposite (the object's force on it) after taring; the plant's sensor model states it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourFingerMeasurements {
    pub joints: [f64; JOINTS],
    pub tip_forces: [[f64; 3]; FINGERS],
}
