//! Rigid-body dynamics against oracles that share no code with it: Lagrange's equations
//! by finite differences of the kinetic and potential energy computed from the forward
//! kinematics of each link's centre of mass, and the regressor against RNEA.
//! (The comparison with MuJoCo's mj_rne / mj_fullM is in the Python tests.)

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use regrasp_control::dynamics::*;
use regrasp_kinematics::serial_chain::*;

fn random_chain(kinds: &[bool], seeds: &[[f64; 12]]) -> SerialChain {
    let links: Vec<Link> = kinds
        .iter()
        .zip(seeds)
        .map(|(&prismatic, s)| {
            let principal = Vector3::new(0.02 + s[6].abs(), 0.02 + s[7].abs(), 0.02 + s[8].abs()) * 0.1;
            let axes = Rotation3::from_euler_angles(s[9], s[10], s[11]).into_inner();
            let inertia_com = axes * Matrix3::from_diagonal(&principal) * axes.transpose();
            Link {
                kind: if prismatic { JointKind::Prismatic } else { JointKind::Revolute },
                rotation: Rotation3::from_euler_angles(s[0], s[1], s[2]).into_inner(),
                translation: Vector3::new(s[3], s[4], s[5]) * 0.3,
                inertia: LinkInertia::from_com(
                    0.5 + s[6].abs(),
                    &(Vector3::new(s[9], s[10], s[11]) * 0.1),
                    &inertia_com,
                ),
                joint: JointParameters {
                    armature: 0.01 + 0.1 * s[7].abs(),
                    damping: 0.5 * s[8].abs(),
                    friction: 0.2 * s[6].abs(),
                },
                range: [f64::NEG_INFINITY, f64::INFINITY],
            }
        })
        .collect();
    SerialChain::new(&links, Matrix3::identity(), Vector3::new(0.0, 0.0, 0.1), Vector3::new(0.3, -0.2, -9.81)).unwrap()
}

fn jv(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

fn case() -> impl Strategy<Value = (SerialChain, JointVector, JointVector, JointVector)> {
    (1usize..=MAX_DOF).prop_flat_map(|n| {
        (
            proptest::collection::vec(any::<bool>(), n),
            proptest::collection::vec(proptest::array::uniform12(-1.5f64..1.5), n),
            proptest::collection::vec(-2.0f64..2.0, n),
            proptest::collection::vec(-2.0f64..2.0, n),
            proptest::collection::vec(-5.0f64..5.0, n),
        )
            .prop_map(|(k, s, q, qd, qdd)| (random_chain(&k, &s), jv(&q), jv(&qd), jv(&qdd)))
    })
}

/// Kinetic energy of the rigid links, from each link's world-frame twist, which comes
/// from the forward kinematics by finite differences (no dynamics code involved).
fn kinetic_energy(chain: &SerialChain, q: &JointVector, qd: &JointVector) -> f64 {
    let h = 1e-6;
    let (r1, p1) = chain.frame_poses(&(q + qd * h)).unwrap();
    let (r0, p0) = chain.frame_poses(&(q - qd * h)).unwrap();
    let (r, p) = chain.frame_poses(q).unwrap();
    let mut t = 0.0;
    for (i, link) in chain.links().iter().enumerate() {
        let w = rotation_vector(&(r1[i] * r0[i].transpose())) / (2.0 * h);
        let v_origin = (p1[i] - p0[i]) / (2.0 * h);
        let inertia = link.inertia.transformed(&r[i], &Vector3::zeros()); // world-aligned, at the origin
        // T = 1/2 m v.v + v.(w x h) + 1/2 w.I w, about the frame origin.
        t += 0.5 * inertia.mass * v_origin.dot(&v_origin)
            + v_origin.dot(&w.cross(&inertia.first_moment))
            + 0.5 * w.dot(&(inertia.rotational * w));
        let _ = p;
    }
    t
}

fn potential_energy(chain: &SerialChain, q: &JointVector) -> f64 {
    let (r, p) = chain.frame_poses(q).unwrap();
    chain
        .links()
        .iter()
        .enumerate()
        .map(|(i, l)| -chain.gravity().dot(&(p[i] * l.inertia.mass + r[i] * l.inertia.first_moment)))
        .sum()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// 1/2 qd' H qd (H without armature) is the kinetic energy of the links.
    #[test]
    fn mass_matrix_gives_the_kinetic_energy((chain, q, qd, _qdd) in case()) {
        let h = mass_matrix(&chain, &q).unwrap();
        let armature = jv(&chain.links().iter().map(|l| l.joint.armature).collect::<Vec<_>>());
        let t_h = 0.5 * qd.dot(&(h * qd)) - 0.5 * qd.dot(&armature.component_mul(&qd));
        let t = kinetic_energy(&chain, &q, &qd);
        prop_assert!((t_h - t).abs() <= 1e-6 * (1.0 + t.abs()), "{t_h} vs {t}");
        prop_assert!((h - h.transpose()).abs().max() == 0.0);
    }

    /// g(q) = dV/dq.
    #[test]
    fn gravity_is_the_gradient_of_the_potential((chain, q, _qd, _qdd) in case()) {
        let g = gravity_forces(&chain, &q).unwrap();
        let eps = 1e-6;
        for i in 0..chain.dof() {
            let mut e = JointVector::zeros();
            e[i] = eps;
            let fd = (potential_energy(&chain, &(q + e)) - potential_energy(&chain, &(q - e))) / (2.0 * eps);
            prop_assert!((g[i] - fd).abs() <= 1e-6 * (1.0 + fd.abs()), "joint {i}: {} vs {fd}", g[i]);
        }
    }

    /// The tick's one pass from the links' transforms: g(q) bit for bit as the RNEA gives
    /// it, and H(q) qdd as the CRBA mass matrix (armature included) times qdd.
    #[test]
    fn torques_from_rest_are_gravity_and_mass_matrix_times_qdd((chain, q, _qd, qdd) in case()) {
        let (g, h_qdd) = torques_from_rest(&chain, &chain.one_pass(&q).unwrap().transforms, &qdd).unwrap();
        prop_assert_eq!(g, gravity_forces(&chain, &q).unwrap());
        let expected = mass_matrix(&chain, &q).unwrap() * qdd;
        for i in 0..chain.dof() {
            prop_assert!((h_qdd[i] - expected[i]).abs() <= 1e-10 * (1.0 + expected[i].abs()),
                "joint {i}: {} vs {}", h_qdd[i], expected[i]);
        }
    }

    /// RNEA = H qdd + C qd + g, with C qd = Hdot qd - 1/2 d(qd' H qd)/dq (Lagrange).
    #[test]
    fn rnea_satisfies_lagranges_equations((chain, q, qd, qdd) in case()) {
        let n = chain.dof();
        let arm = jv(&chain.links().iter().map(|l| l.joint.armature).collect::<Vec<_>>());
        let h_rb = |q: &JointVector| {
            let mut h = mass_matrix(&chain, q).unwrap();
            for i in 0..n { h[(i, i)] -= arm[i]; }
            h
        };
        let eps = 1e-6;
        let h_dot = (h_rb(&(q + qd * eps)) - h_rb(&(q - qd * eps))) / (2.0 * eps);
        let mut grad = JointVector::zeros();
        for k in 0..n {
            let mut e = JointVector::zeros();
            e[k] = eps;
            grad[k] = 0.5 * (qd.dot(&(h_rb(&(q + e)) * qd)) - qd.dot(&(h_rb(&(q - e)) * qd))) / (2.0 * eps);
        }
        let expected = h_rb(&q) * qdd + h_dot * qd - grad + gravity_forces(&chain, &q).unwrap();
        let tau = rnea(&chain, &q, &qd, &qdd).unwrap();
        prop_assert!((tau - expected).norm() <= 1e-6 * (1.0 + expected.norm()), "{tau} vs {expected}");
        // Bias forces are RNEA at zero acceleration.
        let bias = bias_forces(&chain, &q, &qd).unwrap();
        prop_assert!((bias - rnea(&chain, &q, &qd, &JointVector::zeros()).unwrap()).norm() == 0.0);
    }

    /// Y(q, qd, qdd) p = inverse dynamics, and a parameter vector round-trips.
    #[test]
    fn regressor_times_parameters_is_the_inverse_dynamics((chain, q, qd, qdd) in case()) {
        let y = regressor(&chain, &q, &qd, &qdd).unwrap();
        let p = parameter_vector(&chain);
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd).unwrap();
        prop_assert!((y * p - tau).norm() <= 1e-10 * (1.0 + tau.norm()), "{} vs {tau}", y * p);
        let n = chain.dof();
        let back = with_parameter_vector(&chain, &p.as_slice()[..PARAMS_PER_LINK * n]).unwrap();
        prop_assert_eq!(back, chain);
        // Inverse dynamics = H qdd + bias + losses.
        let id = mass_matrix(&chain, &q).unwrap() * qdd + bias_forces(&chain, &q, &qd).unwrap()
            + joint_losses(&chain, &qd).unwrap();
        prop_assert!((id - tau).norm() <= 1e-10 * (1.0 + tau.norm()));
    }
}

#[test]
fn nan_state_gives_an_error_not_a_torque() {
    let chain = random_chain(&[false, true, false], &[[0.3; 12], [-0.2; 12], [0.5; 12]]);
    let bad = jv(&[0.0, f64::NAN, 0.0]);
    let ok = JointVector::zeros();
    assert_eq!(rnea(&chain, &bad, &ok, &ok).unwrap_err().to_string(), "q[1] must be finite, got NaN");
    assert_eq!(rnea(&chain, &ok, &bad, &ok).unwrap_err().to_string(), "qd[1] must be finite, got NaN");
    assert_eq!(rnea(&chain, &ok, &ok, &bad).unwrap_err().to_string(), "qdd[1] must be finite, got NaN");
    assert!(mass_matrix(&chain, &bad).is_err());
    assert!(regressor(&chain, &ok, &bad, &ok).is_err());
    let e = with_parameter_vector(&chain, &[0.0; 5]).unwrap_err();
    assert_eq!(e.to_string(), "parameters must have 39 entries, got 5");
}
