//! What the four-finger controller reads each tick.

use super::hand::{FINGERS, JOINTS};

/// The joint encoders (rad, thumb's four first, then index, middle, ring) and each
/// fingertip sensor's force reading (N, in the sensor's frame: the tip frame of the
/// finger's chain): the force the finger exerts on its tip body through the sensor,
/// which at rest is the tip's push on the object less the tip's weight
/// (`FourFingerConfig::tip_mass` adds the weight back; with `tip_mass = 0` the reading
/// is the push itself). The plant's sensor model states the signs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourFingerMeasurements {
    pub joints: [f64; JOINTS],
    pub tip_forces: [[f64; 3]; FINGERS],
}
