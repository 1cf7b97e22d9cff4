//! The in-hand regrasp on the wire.
//!
//! Sample payload: `[q_left1, q_left2, q_right1, q_right2, has_camera, camera_t_ns,
//! camera_x, camera_y, camera_theta]` (camera time in the plant's loop time).
//! Command payload: `[tau_left1, tau_left2, tau_right1, tau_right2, phase index,
//! reference (4)]`.

use regrasp_control::strategies::inhand::{
    HandJoints, InHandCommand, InHandConfig, InHandController, InHandMeasurements, ObjectEstimate,
};

use crate::codec::{Codec, Payload};

pub struct InHandCodec;

impl Codec for InHandCodec {
    type Measurements = InHandMeasurements;
    type Command = InHandCommand;

    fn measurements(&self, p: &Payload, to_loop_ns: impl Fn(i64) -> i64) -> InHandMeasurements {
        let camera =
            (p[4] > 0.5).then(|| ObjectEstimate { t_ns: to_loop_ns(p[5] as i64), x: p[6], y: p[7], theta: p[8] });
        InHandMeasurements { joints: HandJoints::new(p[0], p[1], p[2], p[3]), camera }
    }

    fn command(&self, c: &InHandCommand, p: &mut Payload) {
        p[..4].copy_from_slice(c.torque.as_slice());
        p[4] = c.phase as u8 as f64;
        p[5..9].copy_from_slice(c.reference.as_slice());
    }
}

/// The controller of a config (the serde form of `InHandConfig`, as
/// `regrasp._native.InHandController` takes it).
pub fn controller(config: &str) -> Result<InHandController, Box<dyn std::error::Error>> {
    let config: InHandConfig = serde_json::from_str(config)?;
    Ok(InHandController::new(config)?)
}

pub fn diagnostics(c: &InHandController) -> serde_json::Value {
    serde_json::to_value(c.diagnostics()).unwrap_or(serde_json::Value::Null)
}

#[cfg(test)]
mod tests {
    use super::*;
    use regrasp_control::strategies::inhand::Phase;

    #[test]
    fn camera_time_is_mapped_to_the_host_clock() {
        let mut p = [0.0; crate::wire::MAX_PAYLOAD_LEN];
        p[..4].copy_from_slice(&[0.1, 0.2, 0.3, 0.4]);
        p[4] = 1.0;
        p[5] = 2_000_000.0;
        p[8] = 0.25;
        let m = InHandCodec.measurements(&p, |t| t + 500);
        assert_eq!(m.camera.unwrap().t_ns, 2_000_500);
        assert_eq!(m.joints[3], 0.4);
        p[4] = 0.0;
        assert!(InHandCodec.measurements(&p, |t| t).camera.is_none());
    }

    #[test]
    fn command_payload_holds_torque_and_phase() {
        let c = InHandCommand {
            torque: HandJoints::new(1.0, 2.0, 3.0, 4.0),
            reference: HandJoints::zeros(),
            phase: Phase::Catching,
        };
        let mut p = [0.0; crate::wire::MAX_PAYLOAD_LEN];
        InHandCodec.command(&c, &mut p);
        assert_eq!(&p[..5], &[1.0, 2.0, 3.0, 4.0, Phase::Catching as u8 as f64]);
    }
}
