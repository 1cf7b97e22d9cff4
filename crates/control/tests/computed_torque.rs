//! The computed-torque law ("Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System", eq. 2): with the true model and no clipping, the
//! closed loop's acceleration is exactly qdd_d + Kd ed + Kp e (the forward dynamics
//! solved with the mass matrix, an independent path); limits clip; bad input is refused.

use nalgebra::{Matrix3, Vector3};
use regrasp_control::computed_torque::*;
use regrasp_control::dynamics::*;
use regrasp_kinematics::serial_chain::*;

fn arm() -> SerialChain {
    let r = |x: f64| nalgebra::Rotation3::from_euler_angles(x, 0.0, 0.0).into_inner();
    let mk = |rot: Matrix3<f64>, t: [f64; 3], m: f64| Link {
        kind: JointKind::Revolute,
        rotation: rot,
        translation: Vector3::from(t),
        inertia: LinkInertia::from_com(m, &Vector3::new(0.1, 0.01, 0.02), &(Matrix3::identity() * 0.01)),
        joint: JointParameters { armature: 0.05, damping: 1.0, friction: 0.3 },
        range: [-3.0, 3.0],
    };
    let links = [
        mk(Matrix3::identity(), [0.0, 0.0, 0.1], 1.0),
        mk(r(std::f64::consts::FRAC_PI_2), [0.0, 0.0, 0.05], 0.8),
        mk(Matrix3::identity(), [0.3, 0.0, 0.0], 0.5),
        mk(r(-std::f64::consts::FRAC_PI_2), [0.2, 0.0, 0.0], 0.3),
    ];
    SerialChain::new(&links, Matrix3::identity(), Vector3::new(0.1, 0.0, 0.0), Vector3::new(0.0, 0.0, -9.81)).unwrap()
}

fn jv(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

fn config(limit: f64) -> ComputedTorqueConfig {
    ComputedTorqueConfig {
        kp: jv(&[100.0, 120.0, 140.0, 160.0]),
        kd: jv(&[20.0, 22.0, 24.0, 26.0]),
        torque_limit: jv(&[limit; 4]),
        compensate_losses: true,
    }
}

#[test]
fn with_the_true_model_the_loop_is_linear() {
    let chain = arm();
    let law = ComputedTorque::new(chain, config(1e6)).unwrap();
    let state = JointState { q: jv(&[0.1, -0.3, 0.4, 0.2]), qd: jv(&[0.5, -1.0, 0.7, 2.0]) };
    let reference = JointReference {
        q: jv(&[0.2, -0.2, 0.3, 0.1]),
        qd: jv(&[0.4, -0.8, 0.9, 1.5]),
        qdd: jv(&[1.0, -2.0, 3.0, -4.0]),
    };
    let cmd = law.update(&state, &reference).unwrap();
    assert_eq!(cmd.saturated, 0);
    // Forward dynamics of the plant: H qdd = u - bias - losses.
    let h = mass_matrix(&chain, &state.q).unwrap().fixed_view::<4, 4>(0, 0).into_owned();
    let rhs =
        (cmd.torque - bias_forces(&chain, &state.q, &state.qd).unwrap() - joint_losses(&chain, &state.qd).unwrap())
            .fixed_rows::<4>(0)
            .into_owned();
    let qdd = h.cholesky().unwrap().solve(&rhs);
    let c = config(1e6);
    let expected =
        reference.qdd + c.kd.component_mul(&(reference.qd - state.qd)) + c.kp.component_mul(&(reference.q - state.q));
    for i in 0..4 {
        assert!((qdd[i] - expected[i]).abs() < 1e-9, "joint {i}: {} vs {}", qdd[i], expected[i]);
    }
}

#[test]
fn torques_are_clipped_to_the_limits_and_flagged() {
    let law = ComputedTorque::new(arm(), config(0.5)).unwrap();
    let state = JointState { q: jv(&[0.0; 4]), qd: jv(&[0.0; 4]) };
    let reference = JointReference { q: jv(&[1.0, 1.0, 0.0, 0.0]), qd: jv(&[0.0; 4]), qdd: jv(&[0.0; 4]) };
    let cmd = law.update(&state, &reference).unwrap();
    for i in 0..4 {
        assert!(cmd.torque[i].abs() <= 0.5);
        assert_eq!(cmd.saturated & (1 << i) != 0, cmd.unclipped[i].abs() > 0.5);
    }
    assert!(cmd.saturated & 0b11 == 0b11, "{cmd:?}");
}

#[test]
fn bad_gains_and_nan_states_are_errors() {
    let mut c = config(10.0);
    c.kd[2] = -1.0;
    let e = ComputedTorque::new(arm(), c).unwrap_err();
    assert_eq!(e.to_string(), "kd must be >= 0, got -1");
    let mut c = config(10.0);
    c.torque_limit[0] = 0.0;
    assert_eq!(ComputedTorque::new(arm(), c).unwrap_err().to_string(), "torque_limit must be > 0, got 0");
    let law = ComputedTorque::new(arm(), config(10.0)).unwrap();
    let state = JointState { q: jv(&[0.0, 0.0, f64::NAN, 0.0]), qd: jv(&[0.0; 4]) };
    let reference = JointReference { q: jv(&[0.0; 4]), qd: jv(&[0.0; 4]), qdd: jv(&[0.0; 4]) };
    assert_eq!(law.update(&state, &reference).unwrap_err().to_string(), "q[2] must be finite, got NaN");
}
