//! The throw and catch on the wire.
//!
//! Sample payload (21 of 24): `[q (6), qd (6), has_camera, camera_t_ns, camera position
//! (3), camera quaternion w x y z (4)]` (the arm's encoder positions and velocities; the
//! newest visible pose estimate, its exposure time in the plant's loop time).
//! Command payload (14 of 24): `[torque (6), gripper target, phase index, q reference (6)]`.
//! Joints past the arm's `dof` (at most 6 on the wire) are zero.

use nalgebra::{Vector3, Vector4};
use regrasp_control::dynamics::with_parameter_vector;
use regrasp_control::strategies::throwcatch::{
    PoseEstimate, ThrowCatchCommand, ThrowCatchConfig, ThrowCatchController, ThrowCatchMeasurements,
};
use regrasp_kinematics::serial_chain::{JointVector, MjcfTree};
use serde_json::{Value, json};

use crate::codec::{Codec, Payload};

/// Joints on the wire (the ViperX 300's six).
pub const WIRE_DOF: usize = 6;

pub struct ThrowCatchCodec;

fn joints(p: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..WIRE_DOF].copy_from_slice(&p[..WIRE_DOF]);
    v
}

impl Codec for ThrowCatchCodec {
    type Measurements = ThrowCatchMeasurements;
    type Command = ThrowCatchCommand;

    fn measurements(&self, p: &Payload, to_loop_ns: impl Fn(i64) -> i64) -> ThrowCatchMeasurements {
        // A non-finite estimate is kept as it came (`PoseEstimate::new`): the controller
        // refuses it and faults, as in the lockstep loop.
        let camera = (p[12] > 0.5)
            .then(|| {
                let position = Vector3::new(p[14], p[15], p[16]);
                let quaternion = Vector4::new(p[17], p[18], p[19], p[20]);
                PoseEstimate::new(to_loop_ns(p[13] as i64), &position, &quaternion).ok()
            })
            .flatten();
        ThrowCatchMeasurements { q: joints(&p[0..]), qd: joints(&p[WIRE_DOF..]), camera }
    }

    fn command(&self, c: &ThrowCatchCommand, p: &mut Payload) {
        p[..WIRE_DOF].copy_from_slice(&c.torque.as_slice()[..WIRE_DOF]);
        p[WIRE_DOF] = c.gripper;
        p[WIRE_DOF + 1] = c.phase as u8 as f64;
        p[WIRE_DOF + 2..2 * WIRE_DOF + 2].copy_from_slice(&c.reference.q.as_slice()[..WIRE_DOF]);
    }
}

/// The controller's model of the arm: the chain of an MJCF body tree (as
/// `regrasp.models.mjcf_tree` gathers it) with the given dynamic parameters (an
/// identified model) or the tree's own.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ChainConfig {
    tree: MjcfTree,
    base_body: String,
    tip_site: String,
    parameters: Option<Vec<f64>>,
}

/// The host's config of a throw: `{"chain": ChainConfig, "controller": ThrowCatchConfig}`.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct HostConfig {
    chain: ChainConfig,
    #[serde(default)]
    controller: ThrowCatchConfig,
}

/// The controller of a config (module docs); its arm must have [`WIRE_DOF`] joints.
pub fn controller(config: &str) -> Result<ThrowCatchController, Box<dyn std::error::Error>> {
    let config: HostConfig = serde_json::from_str(config)?;
    let c = config.chain;
    let mut chain = c.tree.serial_chain(&c.base_body, &c.tip_site)?.chain;
    if let Some(p) = &c.parameters {
        chain = with_parameter_vector(&chain, p)?;
    }
    if chain.dof() != WIRE_DOF {
        return Err(format!("chain: the arm must have {WIRE_DOF} joints on the wire, got {}", chain.dof()).into());
    }
    Ok(ThrowCatchController::new(chain, config.controller)?)
}

/// The controller's instants and counters (`ThrowCatchController.diagnostics()`), its
/// throw error once the apex frame came, and the plan's largest torque ratio.
pub fn diagnostics(c: &ThrowCatchController) -> Value {
    let mut d = serde_json::to_value(c.diagnostics()).unwrap_or(Value::Null);
    let error = c.throw_error().map(|e| json!({"x": e.translation.x, "z": e.translation.z, "pitch": e.pitch}));
    let ratio = c.active_plan().map(|(_, plan)| plan.stats().max_torque_ratio);
    if let Value::Object(m) = &mut d {
        m.insert("throw_error".to_owned(), error.unwrap_or(Value::Null));
        m.insert("plan_max_torque_ratio".to_owned(), ratio.map_or(Value::Null, Value::from));
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::MAX_PAYLOAD_LEN;
    use regrasp_control::strategies::throwcatch::{Phase, PlanSample};

    #[test]
    fn measurements_come_off_the_payload_bit_for_bit() {
        let mut p = [0.0; MAX_PAYLOAD_LEN];
        for (i, v) in p.iter_mut().take(12).enumerate() {
            *v = 0.1 * i as f64 + 1e-17;
        }
        p[12] = 1.0;
        p[13] = 3_000_000.0;
        p[14..17].copy_from_slice(&[0.3, -0.1, 0.7]);
        p[17..21].copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
        let m = ThrowCatchCodec.measurements(&p, |t| t - 1000);
        assert_eq!(&m.q.as_slice()[..6], &p[..6]);
        assert_eq!(&m.qd.as_slice()[..6], &p[6..12]);
        let camera = m.camera.unwrap();
        assert_eq!(camera.t_ns, 2_999_000);
        assert_eq!(camera.pose.translation.vector.as_slice(), &[0.3, -0.1, 0.7]);
        p[12] = 0.0;
        assert!(ThrowCatchCodec.measurements(&p, |t| t).camera.is_none());
    }

    #[test]
    fn command_payload_holds_torque_gripper_phase_and_reference() {
        let mut q = JointVector::zeros();
        q.as_mut_slice()[..6].copy_from_slice(&[6.0, 5.0, 4.0, 3.0, 2.0, 1.0]);
        let c = ThrowCatchCommand {
            torque: q * 0.5,
            gripper: 0.021,
            reference: PlanSample::at_rest(q),
            saturated: 0,
            phase: Phase::Catching,
        };
        let mut p = [0.0; MAX_PAYLOAD_LEN];
        ThrowCatchCodec.command(&c, &mut p);
        assert_eq!(&p[..8], &[3.0, 2.5, 2.0, 1.5, 1.0, 0.5, 0.021, Phase::Catching as u8 as f64]);
        assert_eq!(&p[8..14], &[6.0, 5.0, 4.0, 3.0, 2.0, 1.0]);
    }

    #[test]
    fn a_config_without_its_chain_is_refused_by_name() {
        let e = controller("{}").err().unwrap().to_string();
        assert!(e.contains("chain"), "{e}");
    }
}
