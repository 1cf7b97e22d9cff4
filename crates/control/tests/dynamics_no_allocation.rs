//! RNEA, the mass matrix, the regressor, the Jacobians, IK and one computed-torque step
//! never touch the heap: counted by a per-thread global allocator wrapper.

use nalgebra::{Matrix3, Vector3};
use regrasp_control::computed_torque::*;
use regrasp_control::dynamics::*;
use regrasp_kinematics::serial_chain::*;
use regrasp_rtloop::alloc_counter::{CountingAllocator, allocations_on_this_thread};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn control_tick_calls_do_not_allocate() {
    let link = |t: [f64; 3], kind| Link {
        kind,
        rotation: nalgebra::Rotation3::from_euler_angles(0.3, 0.2, 0.1).into_inner(),
        translation: Vector3::from(t),
        inertia: LinkInertia::from_com(1.0, &Vector3::new(0.1, 0.0, 0.0), &(Matrix3::identity() * 0.01)),
        joint: JointParameters { armature: 0.01, damping: 0.1, friction: 0.1 },
        range: [-3.0, 3.0],
    };
    let links: Vec<Link> = (0..6)
        .map(|i| link([0.1, 0.0, 0.1 * i as f64], if i == 2 { JointKind::Prismatic } else { JointKind::Revolute }))
        .collect();
    let chain =
        SerialChain::new(&links, Matrix3::identity(), Vector3::new(0.1, 0.0, 0.0), Vector3::new(0.0, 0.0, -9.81))
            .unwrap();
    let config = ComputedTorqueConfig {
        kp: JointVector::repeat(100.0),
        kd: JointVector::repeat(20.0),
        torque_limit: JointVector::repeat(30.0),
        compensate_losses: true,
    };
    let law = ComputedTorque::new(chain, config).unwrap();
    let before = allocations_on_this_thread();
    let mut sink = 0.0;
    for i in 0..200 {
        let q = JointVector::repeat(0.01 * i as f64);
        let qd = JointVector::repeat(0.3);
        let tau = rnea(&chain, &q, &qd, &qd).unwrap();
        let h = mass_matrix(&chain, &q).unwrap();
        let y = regressor(&chain, &q, &qd, &qd).unwrap();
        let j = chain.jacobian(&q).unwrap();
        let jd = chain.jacobian_dot_qdot(&q, &qd).unwrap();
        let (p, r) = chain.forward_kinematics(&q).unwrap();
        let ik = chain.ik(&p, Some(&r), &(q * 0.99), &IkOptions::default());
        let err = rnea(&chain, &JointVector::repeat(f64::NAN), &qd, &qd).is_err();
        let cmd = law.update(&JointState { q, qd }, &JointReference { q, qd, qdd: qd }).unwrap();
        sink += tau[0]
            + h[(1, 1)]
            + y[(0, 0)]
            + j[(0, 0)]
            + jd[0]
            + cmd.torque[0]
            + err as u8 as f64
            + ik.map(|s| s.q[0]).unwrap_or(0.0);
    }
    let after = allocations_on_this_thread();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "{} allocations in the hot path", after - before);
}
