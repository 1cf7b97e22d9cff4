//! The four-finger hand on the wire: the one strategy whose payload is longer than the
//! default 24 f64 (26: a 256-byte message), as its 13 encoders and four 3-axis F/T
//! sensors (25 values), and its 13 torques with the phase and the 12 grasping
//! parameters the record keeps (26), do not fit.
//!
//! Sample payload (25 of 26): `[joint encoders (13, thumb first), tip forces (4 x 3,
//! each sensor's x y z)]`.
//! Command payload (26): `[torque (13), phase index, reference grasping parameters
//! (2 x 3), measured ones (2 x 3)]`.

use regrasp_control::strategies::fourfinger::{
    FINGERS, FourFingerCommand, FourFingerConfig, FourFingerController, FourFingerHand, FourFingerMeasurements, JOINTS,
};
use regrasp_kinematics::serial_chain::MjcfTree;
use serde_json::Value;

use crate::codec::{Codec, Payload};
use crate::wire::MAX_PAYLOAD_LEN;

pub struct FourFingerCodec;

// The wire's buffers hold the longest payload: checked when the crate compiles.
const _: () = assert!(FourFingerCodec::PAYLOAD_LEN <= MAX_PAYLOAD_LEN);

impl Codec for FourFingerCodec {
    type Measurements = FourFingerMeasurements;
    type Command = FourFingerCommand;
    const PAYLOAD_LEN: usize = 26;

    fn measurements(&self, p: &Payload, _to_loop_ns: impl Fn(i64) -> i64) -> FourFingerMeasurements {
        let mut m = FourFingerMeasurements { joints: [0.0; JOINTS], tip_forces: [[0.0; 3]; FINGERS] };
        m.joints.copy_from_slice(&p[..JOINTS]);
        for (i, row) in m.tip_forces.iter_mut().enumerate() {
            row.copy_from_slice(&p[JOINTS + 3 * i..JOINTS + 3 * i + 3]);
        }
        m
    }

    fn command(&self, c: &FourFingerCommand, p: &mut Payload) {
        p[..JOINTS].copy_from_slice(c.torque.as_slice());
        p[JOINTS] = c.phase as u8 as f64;
        for (i, row) in c.reference.iter().chain(c.measured.iter()).enumerate() {
            let at = JOINTS + 1 + 3 * i;
            p[at..at + 3].copy_from_slice(row.as_slice());
        }
    }
}

/// The host's config of a trial: the hand's MJCF body tree (as
/// `regrasp.models.mjcf_tree` gathers it), the four fingertip sensor sites its chains
/// end at (thumb first; from the body `base_body`), and the controller's config.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct HostConfig {
    tree: MjcfTree,
    base_body: String,
    tips: [String; FINGERS],
    #[serde(default)]
    controller: FourFingerConfig,
}

/// The controller of a config (module docs).
pub fn controller(config: &str) -> Result<FourFingerController, Box<dyn std::error::Error>> {
    let config: HostConfig = serde_json::from_str(config)?;
    let mut chains = Vec::with_capacity(FINGERS);
    for tip in &config.tips {
        chains.push(config.tree.serial_chain(&config.base_body, tip)?.chain);
    }
    let chains: [_; FINGERS] = chains.try_into().map_err(|_| "tips: four chains")?;
    Ok(FourFingerController::new(config.controller, FourFingerHand::new(chains)?)?)
}

/// None: the lockstep trial reads nothing off the controller but its commands.
pub fn diagnostics(_c: &FourFingerController) -> Value {
    Value::Null
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use regrasp_control::strategies::fourfinger::{FourFingerPhase, JointTorques};

    #[test]
    fn measurements_and_command_round_trip_the_payload() {
        let mut p = [0.0; MAX_PAYLOAD_LEN];
        for (i, v) in p.iter_mut().take(25).enumerate() {
            *v = i as f64 * 0.01 + 1e-15;
        }
        let m = FourFingerCodec.measurements(&p, |t| t);
        assert_eq!(&m.joints[..], &p[..13]);
        assert_eq!(m.tip_forces[3], [p[22], p[23], p[24]]);
        let c = FourFingerCommand {
            torque: JointTorques::from_fn(|i, _| i as f64),
            phase: FourFingerPhase::Shifting,
            object_position: Vector3::zeros(),
            object_rotation: Vector3::zeros(),
            reference: [Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0)],
            measured: [Vector3::new(7.0, 8.0, 9.0), Vector3::new(10.0, 11.0, 12.0)],
            tip_force: [Vector3::zeros(); FINGERS],
            measured_push: [Vector3::zeros(); FINGERS],
        };
        FourFingerCodec.command(&c, &mut p);
        assert_eq!(&p[..13], c.torque.as_slice());
        assert_eq!(p[13], FourFingerPhase::Shifting as u8 as f64);
        assert_eq!(&p[14..26], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0]);
    }
}
