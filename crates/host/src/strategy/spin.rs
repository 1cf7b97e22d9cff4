//! The disk spin (the learned spin and the finger-gaiting baseline) on the wire.
//!
//! Sample payload (7 of 24): `[joint encoders (4), has_camera, camera_t_ns, camera angle]`
//! (the newest visible frame of the disk's tag, its exposure time in the plant's loop time).
//! Command payload (9 of 24): `[torque (4), phase index, reference (4)]`.
//! The host's config names the method: `{"method": "spin" | "gaiting", "controller": {...}}`
//! (the serde form of `SpinConfig` or `GaitingConfig`).

use nalgebra::Vector4;
use regrasp_control::strategies::spin::{
    DiskFrame, GaitingCommand, GaitingConfig, GaitingController, SpinCommand, SpinConfig, SpinController,
    SpinMeasurements,
};
use serde_json::{Value, json};

use crate::codec::{Codec, Payload};

fn measurements(p: &Payload, to_loop_ns: impl Fn(i64) -> i64) -> SpinMeasurements {
    let camera = (p[4] > 0.5).then(|| DiskFrame { t_ns: to_loop_ns(p[5] as i64), angle: p[6] });
    SpinMeasurements { joints: Vector4::new(p[0], p[1], p[2], p[3]), camera }
}

fn command(torque: &Vector4<f64>, phase: u8, reference: &Vector4<f64>, p: &mut Payload) {
    p[..4].copy_from_slice(torque.as_slice());
    p[4] = phase as f64;
    p[5..9].copy_from_slice(reference.as_slice());
}

pub struct SpinCodec;

impl Codec for SpinCodec {
    type Measurements = SpinMeasurements;
    type Command = SpinCommand;

    fn measurements(&self, p: &Payload, to_loop_ns: impl Fn(i64) -> i64) -> SpinMeasurements {
        measurements(p, to_loop_ns)
    }

    fn command(&self, c: &SpinCommand, p: &mut Payload) {
        command(&c.torque, c.phase as u8, &c.reference, p);
    }
}

pub struct GaitingCodec;

impl Codec for GaitingCodec {
    type Measurements = SpinMeasurements;
    type Command = GaitingCommand;

    fn measurements(&self, p: &Payload, to_loop_ns: impl Fn(i64) -> i64) -> SpinMeasurements {
        measurements(p, to_loop_ns)
    }

    fn command(&self, c: &GaitingCommand, p: &mut Payload) {
        command(&c.torque, c.phase as u8, &c.reference, p);
    }
}

/// The controller a config asks for.
pub enum Method {
    Spin(Box<SpinController>),
    Gaiting(Box<GaitingController>),
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct HostConfig {
    method: String,
    #[serde(default)]
    controller: Value,
}

/// The controller of a config (module docs).
pub fn controller(config: &str) -> Result<Method, Box<dyn std::error::Error>> {
    let config: HostConfig = serde_json::from_str(config)?;
    let given = if config.controller.is_null() { json!({}) } else { config.controller };
    match config.method.as_str() {
        "spin" => Ok(Method::Spin(Box::new(SpinController::new(serde_json::from_value::<SpinConfig>(given)?)?))),
        "gaiting" => {
            Ok(Method::Gaiting(Box::new(GaitingController::new(serde_json::from_value::<GaitingConfig>(given)?)?)))
        }
        other => Err(format!("method must be \"spin\" or \"gaiting\", got {other:?}").into()),
    }
}

/// What the lockstep trial reads off its controller: the catch instant (the spin's)
/// and the turns commanded (the gaiting's).
pub fn spin_diagnostics(c: &SpinController) -> Value {
    json!({ "catch_time": c.catch_time(), "steps": 0 })
}

pub fn gaiting_diagnostics(c: &GaitingController) -> Value {
    json!({ "catch_time": Value::Null, "steps": c.steps() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::MAX_PAYLOAD_LEN;
    use regrasp_control::strategies::spin::SpinPhase;

    #[test]
    fn measurements_and_command_round_trip_the_payload() {
        let mut p = [0.0; MAX_PAYLOAD_LEN];
        p[..7].copy_from_slice(&[0.1, 0.2, 0.3, 0.4, 1.0, 80_000_000.0, -3.0]);
        let m = SpinCodec.measurements(&p, |t| t + 7);
        assert_eq!(m.joints.as_slice(), &p[..4]);
        assert_eq!(m.camera, Some(DiskFrame { t_ns: 80_000_007, angle: -3.0 }));
        p[4] = 0.0;
        assert!(GaitingCodec.measurements(&p, |t| t).camera.is_none());
        let c = SpinCommand {
            torque: Vector4::new(1.0, 2.0, 3.0, 4.0),
            saturated: [false; 4],
            reference: Vector4::new(5.0, 6.0, 7.0, 8.0),
            phase: SpinPhase::Catch,
        };
        SpinCodec.command(&c, &mut p);
        assert_eq!(&p[..9], &[1.0, 2.0, 3.0, 4.0, SpinPhase::Catch as u8 as f64, 5.0, 6.0, 7.0, 8.0]);
    }

    #[test]
    fn the_method_is_chosen_by_name() {
        assert!(matches!(controller(r#"{"method": "gaiting"}"#), Ok(Method::Gaiting(_))));
        let e = controller(r#"{"method": "twirl"}"#).err().unwrap().to_string();
        assert!(e.contains("twirl"), "{e}");
    }
}
