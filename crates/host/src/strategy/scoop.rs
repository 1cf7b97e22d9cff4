//! The scoop on the wire.
//!
//! Sample payload: the four motor encoder readings (thumb 0, 1, finger 0, 1).
//! Command payload: `[torque (4), arm position, arm velocity, phase index]`.

use regrasp_control::strategies::scoop::{Encoders, ScoopCommand, ScoopConfig, ScoopController, ScoopPlan};
use serde_json::{Value, json};

use crate::codec::{Codec, Payload};

pub struct ScoopCodec;

impl Codec for ScoopCodec {
    type Measurements = Encoders;
    type Command = ScoopCommand;

    fn measurements(&self, p: &Payload, _to_loop_ns: impl Fn(i64) -> i64) -> Encoders {
        Encoders::new(p[0], p[1], p[2], p[3])
    }

    fn command(&self, c: &ScoopCommand, p: &mut Payload) {
        p[..4].copy_from_slice(c.torque.as_slice());
        p[4] = c.arm.position;
        p[5] = c.arm.velocity;
        p[6] = c.phase as u8 as f64;
    }
}

/// The controller of a config (the serde form of `ScoopConfig`, as
/// `regrasp._native.ScoopPlan` takes it).
pub fn controller(config: &str) -> Result<ScoopController, Box<dyn std::error::Error>> {
    let config: ScoopConfig = serde_json::from_str(config)?;
    Ok(ScoopController::new(ScoopPlan::new(&config)?)?)
}

/// The collision the controller detected, as the binding's `collision` gives it.
pub fn diagnostics(c: &ScoopController) -> Value {
    let collision = c.collision().map(|k| json!([k.t, k.joint, k.signal.name(), k.value, k.threshold]));
    json!({ "collision": collision })
}

#[cfg(test)]
mod tests {
    use super::*;
    use regrasp_control::strategies::scoop::{ArmCommand, ScoopPhase};

    #[test]
    fn command_payload_holds_torque_arm_and_phase() {
        let c = ScoopCommand {
            torque: Encoders::new(1.0, 2.0, 3.0, 4.0),
            saturated: [false; 4],
            arm: ArmCommand { position: 0.5, velocity: -0.1 },
            phase: ScoopPhase::Lift,
            fired: None,
        };
        let mut p = [0.0; crate::wire::MAX_PAYLOAD_LEN];
        ScoopCodec.command(&c, &mut p);
        assert_eq!(&p[..7], &[1.0, 2.0, 3.0, 4.0, 0.5, -0.1, ScoopPhase::Lift as u8 as f64]);
        p[..4].copy_from_slice(&[0.1, 0.2, 0.3, 0.4]);
        assert_eq!(ScoopCodec.measurements(&p, |t| t)[2], 0.3);
    }

    #[test]
    fn the_default_config_builds_a_controller() {
        assert!(controller("{}").is_ok());
        assert!(controller("{\"nope\": 1}").is_err());
    }
}
