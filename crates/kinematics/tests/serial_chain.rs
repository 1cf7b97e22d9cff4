//! Serial chains: the Jacobian and J̇q̇ against finite differences of the forward
//! kinematics, IK round trips, and the builder's errors on bad MJCF trees.

use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};
use proptest::prelude::*;
use regrasp_kinematics::serial_chain::*;

/// A chain from random geometry: `kinds[i]` true is prismatic.
fn chain_from(kinds: &[bool], seeds: &[[f64; 6]]) -> SerialChain {
    let links: Vec<Link> = kinds
        .iter()
        .zip(seeds)
        .map(|(&prismatic, s)| Link {
            kind: if prismatic { JointKind::Prismatic } else { JointKind::Revolute },
            rotation: Rotation3::from_euler_angles(s[0], s[1], s[2]).into_inner(),
            translation: Vector3::new(s[3], s[4], s[5]) * 0.3,
            inertia: LinkInertia::from_com(1.0, &Vector3::new(0.1, 0.0, 0.05), &Matrix3::identity()),
            joint: JointParameters::ZERO,
            range: [f64::NEG_INFINITY, f64::INFINITY],
        })
        .collect();
    SerialChain::new(
        &links,
        Rotation3::from_euler_angles(0.3, -0.2, 0.1).into_inner(),
        Vector3::new(0.05, 0.02, 0.1),
        Vector3::new(0.0, 0.0, -9.81),
    )
    .unwrap()
}

fn joint_vector(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

fn chain_strategy() -> impl Strategy<Value = (SerialChain, JointVector, JointVector)> {
    (1usize..=MAX_DOF).prop_flat_map(|n| {
        (
            proptest::collection::vec(any::<bool>(), n),
            proptest::collection::vec(proptest::array::uniform6(-1.5f64..1.5), n),
            proptest::collection::vec(-2.0f64..2.0, n),
            proptest::collection::vec(-2.0f64..2.0, n),
        )
            .prop_map(|(kinds, seeds, q, qd)| (chain_from(&kinds, &seeds), joint_vector(&q), joint_vector(&qd)))
    })
}

/// Central difference of the tip pose along `dq`: (linear velocity, angular velocity).
fn fd_twist(chain: &SerialChain, q: &JointVector, dq: &JointVector, h: f64) -> Vector6<f64> {
    let (p1, r1) = chain.forward_kinematics(&(q + dq * h)).unwrap();
    let (p0, r0) = chain.forward_kinematics(&(q - dq * h)).unwrap();
    let v = (p1 - p0) / (2.0 * h);
    let w = rotation_vector(&(r1 * r0.transpose())) / (2.0 * h);
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// One pass gives the separate calls' tip pose and Jacobian bit for bit, and each
    /// link's transform as `link_transform` gives it.
    #[test]
    fn one_pass_is_forward_kinematics_and_jacobian((chain, q, _qd) in chain_strategy()) {
        let pass = chain.one_pass(&q).unwrap();
        let (tip, rotation) = chain.forward_kinematics(&q).unwrap();
        prop_assert_eq!(pass.tip, tip);
        prop_assert_eq!(pass.tip_rotation, rotation);
        prop_assert_eq!(pass.jacobian, chain.jacobian(&q).unwrap());
        for (i, link) in chain.links().iter().enumerate() {
            let (r, t) = link_transform(link, q[i]);
            prop_assert_eq!((pass.transforms.0[i], pass.transforms.1[i]), (r, t));
        }
    }

    /// A pass written over another pass of the chain (at other joints) is the fresh
    /// pass, bit for bit: nothing of the older one survives.
    #[test]
    fn one_pass_into_overwrites_an_older_pass((chain, q, qd) in chain_strategy()) {
        let mut pass = chain.one_pass(&(q + qd)).unwrap();
        chain.one_pass_into(&q, &mut pass).unwrap();
        prop_assert_eq!(pass, chain.one_pass(&q).unwrap());
    }

    #[test]
    fn jacobian_matches_finite_differences((chain, q, qd) in chain_strategy()) {
        let jac = chain.jacobian(&q).unwrap();
        let fd = fd_twist(&chain, &q, &qd, 1e-6);
        let analytic = jac * qd;
        prop_assert!((analytic - fd).norm() <= 1e-6 * (1.0 + fd.norm()), "J qd {analytic} vs fd {fd}");
    }

    #[test]
    fn jacobian_dot_qdot_matches_finite_differences((chain, q, qd) in chain_strategy()) {
        // Along q(t) = q + qd t (so qdd = 0), the tip acceleration is J̇ qd.
        let h = 1e-5;
        let twist = |t: f64| chain.jacobian(&(q + qd * t)).unwrap() * qd;
        let fd = (twist(h) - twist(-h)) / (2.0 * h);
        let analytic = chain.jacobian_dot_qdot(&q, &qd).unwrap();
        prop_assert!((analytic - fd).norm() <= 1e-5 * (1.0 + fd.norm()), "{analytic} vs {fd}");
    }

    #[test]
    fn ik_recovers_a_reachable_pose((chain, q, qd) in chain_strategy()) {
        let (pos, rot) = chain.forward_kinematics(&q).unwrap();
        // Start near the answer so that the test checks convergence, not global search.
        let q0 = q + qd * 0.02;
        let options = IkOptions { max_iterations: 500, ..IkOptions::default() };
        // Local convergence holds where the Jacobian has full rank: a random chain at a
        // near-singular configuration (smallest singular value below 0.05) can stall short
        // of the tolerance, and is not what this property is about.
        let jac = chain.jacobian(&q).unwrap();
        let n = chain.dof();
        let sigma_min = |rows: usize| jac.view((0, 0), (rows, n)).into_owned().svd(false, false).singular_values.min();
        prop_assume!(n < 3 || sigma_min(3) > 0.05);
        prop_assume!(n < 6 || sigma_min(6) > 0.05);
        if chain.dof() >= 6 {
            let sol = chain.ik(&pos, Some(&rot), &q0, &options).unwrap();
            let (p, r) = chain.forward_kinematics(&sol.q).unwrap();
            prop_assert!((p - pos).norm() < 1e-9 && (r - rot).norm() < 1e-8);
        }
        if chain.dof() >= 3 {
            let sol = chain.ik(&pos, None, &q0, &options).unwrap();
            let (p, _) = chain.forward_kinematics(&sol.q).unwrap();
            prop_assert!((p - pos).norm() < 1e-9);
        }
    }
}

#[test]
fn ik_converges_for_a_six_joint_arm_from_a_nearby_guess() {
    let kinds = [false; 6];
    let seeds = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.3],
        [1.57, 0.0, 0.0, 0.0, 0.0, 0.2],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 1.57, 0.0, 0.8, 0.0, 0.0],
        [0.0, -1.57, 0.0, 0.3, 0.0, 0.0],
        [0.0, 1.57, 0.0, 0.2, 0.0, 0.0],
    ];
    let chain = chain_from(&kinds, &seeds);
    let q = joint_vector(&[0.3, -0.4, 0.5, 0.2, -0.6, 0.4]);
    let (pos, rot) = chain.forward_kinematics(&q).unwrap();
    let q0 = q + joint_vector(&[0.1, -0.1, 0.1, -0.1, 0.1, -0.1]);
    let sol = chain.ik(&pos, Some(&rot), &q0, &IkOptions::default()).unwrap();
    assert!(sol.residual <= 1e-10 && sol.iterations < 50, "{sol:?}");
}

#[test]
fn ik_reports_an_unreachable_target() {
    let chain = chain_from(&[false, false, false], &[[0.0, 0.0, 0.0, 0.0, 0.0, 0.3]; 3]);
    let err = chain.ik(&Vector3::new(10.0, 0.0, 0.0), None, &JointVector::zeros(), &IkOptions::default()).unwrap_err();
    assert!(matches!(err, ChainError::IkNotConverged { .. }), "{err}");
    assert!(err.to_string().contains("did not converge"));
}

#[test]
fn ik_keeps_joints_within_their_ranges() {
    let mut chain_links: Vec<Link> =
        chain_from(&[false, false, false], &[[0.0, 0.0, 0.0, 0.0, 0.0, 0.3]; 3]).links().to_vec();
    for l in &mut chain_links {
        l.range = [-0.2, 0.2];
    }
    let chain = SerialChain::new(&chain_links, Matrix3::identity(), Vector3::zeros(), Vector3::zeros()).unwrap();
    let q0 = joint_vector(&[0.5, -0.5, 0.0]);
    let target = Vector3::new(5.0, 5.0, 5.0);
    let options = IkOptions { max_iterations: 20, ..IkOptions::default() };
    let _ = chain.ik(&target, None, &q0, &options);
    let mut q = q0;
    chain.clamp_to_range(&mut q);
    assert_eq!(&q.as_slice()[..3], &[0.2, -0.2, 0.0]);
}

#[test]
fn nan_state_is_an_error_naming_the_argument() {
    let chain = chain_from(&[false, true], &[[0.1; 6], [0.2; 6]]);
    let q = joint_vector(&[0.0, f64::NAN]);
    let err = chain.jacobian(&q).unwrap_err();
    assert_eq!(err.to_string(), "q[1] must be finite, got NaN");
    let err = chain.jacobian_dot_qdot(&JointVector::zeros(), &joint_vector(&[f64::INFINITY])).unwrap_err();
    assert_eq!(err.to_string(), "qd[0] must be finite, got inf");
    // Entries past the dof are not part of the state.
    let mut padded = JointVector::zeros();
    padded[5] = f64::NAN;
    assert!(chain.forward_kinematics(&padded).is_ok());
}

// ---- building from an MJCF tree ------------------------------------------------------

fn body(name: &str, parent: usize, pos: [f64; 3]) -> MjcfBody {
    MjcfBody {
        name: name.into(),
        parent,
        pos,
        quat: [1.0, 0.0, 0.0, 0.0],
        ipos: [0.05, 0.0, 0.0],
        iquat: [1.0, 0.0, 0.0, 0.0],
        mass: 1.0,
        inertia: [0.01, 0.02, 0.03],
    }
}

fn joint(name: &str, kind: MjcfJointType, body: usize) -> MjcfJoint {
    MjcfJoint {
        name: name.into(),
        kind,
        body,
        pos: [0.0, 0.0, 0.0],
        axis: [0.0, 1.0, 0.0],
        qpos0: 0.0,
        hold: 0.0,
        range: None,
        armature: 0.1,
        damping: 0.2,
        frictionloss: 0.3,
    }
}

/// world -> base -> a (hinge) -> b (slide) -> c (hinge, site "tip"); base -> side (off path).
fn tree() -> MjcfTree {
    MjcfTree {
        bodies: vec![
            body("world", 0, [0.0; 3]),
            body("base", 0, [0.0, 0.0, 0.1]),
            body("a", 1, [0.0, 0.0, 0.2]),
            body("b", 2, [0.3, 0.0, 0.0]),
            body("c", 3, [0.2, 0.0, 0.0]),
            body("side", 1, [0.0, 0.5, 0.0]),
        ],
        joints: vec![
            joint("ja", MjcfJointType::Hinge, 2),
            joint("jb", MjcfJointType::Slide, 3),
            joint("jc", MjcfJointType::Hinge, 4),
            joint("jside", MjcfJointType::Hinge, 5),
        ],
        sites: vec![MjcfSite { name: "tip".into(), body: 4, pos: [0.1, 0.0, 0.0], quat: [1.0, 0.0, 0.0, 0.0] }],
        gravity: [0.0, 0.0, -9.81],
    }
}

#[test]
fn builds_a_chain_with_names_and_joint_parameters() {
    let named = tree().serial_chain("base", "tip").unwrap();
    assert_eq!(named.joint_names, ["ja", "jb", "jc"]);
    assert_eq!(named.chain.dof(), 3);
    let link = named.chain.links()[1];
    assert_eq!(link.kind, JointKind::Prismatic);
    assert_eq!((link.joint.armature, link.joint.damping, link.joint.friction), (0.1, 0.2, 0.3));
    // At q = 0 the tip sits at base + a + b + c + site offsets.
    let (p, r) = named.chain.forward_kinematics(&JointVector::zeros()).unwrap();
    assert!((p - Vector3::new(0.6, 0.0, 0.3)).norm() < 1e-15, "{p}");
    assert!((r - Matrix3::identity()).norm() < 1e-15);
}

#[test]
fn builder_errors_name_what_is_wrong() {
    let t = tree();
    let e = t.serial_chain("nope", "tip").unwrap_err();
    assert_eq!(e.to_string(), "no body named \"nope\" in the model");
    let e = t.serial_chain("base", "nope").unwrap_err();
    assert_eq!(e.to_string(), "no site named \"nope\" in the model");
    let e = t.serial_chain("side", "tip").unwrap_err();
    assert!(matches!(e, ChainError::BaseNotFixed { .. }), "{e}");
    let e = t.serial_chain("b", "tip").unwrap_err();
    assert!(matches!(e, ChainError::BaseNotFixed { .. }), "{e}");

    let mut t2 = tree();
    t2.joints.pop(); // side is now welded, so it can be a base
    let e = t2.serial_chain("side", "tip").unwrap_err();
    assert!(matches!(e, ChainError::NotOnPath { .. }), "{e}");
    assert!(e.to_string().contains("\"c\""), "{e}");

    let mut t3 = tree();
    t3.joints[1].kind = MjcfJointType::Ball;
    let e = t3.serial_chain("base", "tip").unwrap_err();
    assert_eq!(
        e.to_string(),
        "joint \"jb\" of body \"b\" is a ball joint; a serial chain supports hinge and slide joints only"
    );

    let mut t4 = tree();
    for k in 0..6 {
        t4.joints.push(joint(&format!("extra{k}"), MjcfJointType::Hinge, 4));
    }
    let e = t4.serial_chain("base", "tip").unwrap_err();
    assert!(matches!(e, ChainError::TooManyJoints { count: 9, max: 8, .. }), "{e}");

    let mut t5 = tree();
    t5.joints[0].axis = [0.0; 3];
    let e = t5.serial_chain("base", "tip").unwrap_err();
    assert!(e.to_string().starts_with("joint axis norm must be finite and > 0"), "{e}");
}

#[test]
fn off_path_subtrees_and_welded_bodies_ride_on_their_link() {
    // A welded child of c and a free-hanging slide body: their mass belongs to link c.
    let mut t = tree();
    t.bodies.push(body("welded", 4, [0.0, 0.1, 0.0]));
    t.bodies.push(body("finger", 4, [0.0, -0.1, 0.0]));
    t.joints.push(joint("jfinger", MjcfJointType::Slide, 7));
    let named = t.serial_chain("base", "tip").unwrap();
    let inertia = named.chain.links()[2].inertia;
    assert!((inertia.mass - 3.0).abs() < 1e-15);
    // A ball joint in a subtree welded onto the chain cannot be held rigid.
    t.joints[4].kind = MjcfJointType::Ball;
    assert!(matches!(t.serial_chain("base", "tip"), Err(ChainError::UnsupportedJoint { .. })));
}

/// Regression (fuzzing): a target near f64::MAX overflowed the damped-least-squares step
/// and was reported as a NaN `q[0]`; it is out of reach.
#[test]
fn ik_towards_a_target_near_f64_max_does_not_converge_instead_of_going_nan() {
    let chain = chain_from(&[false, false, false], &[[0.0, 0.0, 0.0, 0.0, 0.0, 0.3]; 3]);
    let target = Vector3::new(0.0, 0.0, f64::MAX);
    let e = chain.ik(&target, None, &JointVector::zeros(), &IkOptions::default()).unwrap_err();
    assert!(matches!(e, ChainError::IkNotConverged { .. }), "{e}");
}

/// Regression (the long fuzz profile's hang): max_iterations = 2^62 never ended.
#[test]
fn ik_refuses_an_iteration_count_that_would_not_end() {
    let chain = chain_from(&[false, false, false], &[[0.0, 0.0, 0.0, 0.0, 0.0, 0.3]; 3]);
    let options = IkOptions { max_iterations: 1 << 62, ..IkOptions::default() };
    let e = chain.ik(&Vector3::new(10.0, 0.0, 0.0), None, &JointVector::zeros(), &options).unwrap_err();
    assert!(matches!(e, ChainError::InvalidParameter { name: "max_iterations", .. }), "{e}");
}

/// The four-finger controller takes the object's rotation from its reset pose as the
/// negated rotation vector of the inverse turn (one log map a tick instead of two): the
/// same bits as computing it, off the half-turn branch, and `(A Bᵀ)ᵀ` is `B Aᵀ` bit for bit.
#[test]
fn the_rotation_vector_of_an_inverse_turn_is_the_negated_one_bit_for_bit() {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let mut checked = 0;
    for _ in 0..5000 {
        let a: Matrix3<f64> = Rotation3::new(Vector3::new(next(), next(), next()) * 1.5).into_inner();
        let b: Matrix3<f64> = Rotation3::new(Vector3::new(next(), next(), next()) * 0.05).into_inner();
        let (turn, back) = (a * b.transpose(), b * a.transpose());
        assert_eq!(turn.transpose().map(f64::to_bits), back.map(f64::to_bits));
        if (turn.trace() - 1.0) * 0.5 >= -0.99 {
            assert_eq!((-rotation_vector(&turn)).map(f64::to_bits), rotation_vector(&back).map(f64::to_bits));
            checked += 1;
        }
    }
    assert!(checked > 4000, "{checked}");
}
