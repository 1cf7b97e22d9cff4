//! The rapier in-hand plant against closed forms: placement against the fingers' forward
//! kinematics, the drive (torques, armature) against the work-energy balance, bad input.

use nalgebra::{Vector2, Vector4};
use regrasp_sim_rapier::{ContactParameters, Cube, HandParameters, InHandPlant, SimError};

const CUBE_A: Cube = Cube { size: 0.0502, mass: 0.06 };

#[test]
fn place_puts_the_tips_on_the_faces() {
    let mut plant = InHandPlant::new(HandParameters::default(), ContactParameters::default(), CUBE_A).unwrap();
    let theta = 0.3f64.to_radians();
    let q = plant.place(Vector2::new(0.086, 0.0005), theta, 0.086, 0).unwrap();
    let read = plant.joint_positions();
    assert!((read - q).amax() < 1e-12, "joints read {read} placed {q}");
    let pose = plant.cube_pose();
    assert!((pose.yaw - theta).abs() < 1e-12 && (pose.x - 0.086).abs() < 1e-12);
    // The tip centres by forward kinematics lie r + D/2 from the cube's centre line.
    let normal = Vector2::new(-theta.sin(), theta.cos());
    for (i, finger) in plant.fingers().iter().enumerate() {
        let tip = finger.tip_center(&Vector2::new(q[2 * i], q[2 * i + 1]));
        let offset = (tip - Vector2::new(pose.x, pose.y)).dot(&normal) * finger.side().sign();
        assert!((offset - (0.0085 + 0.0251)).abs() < 1e-9, "finger {i}: {offset}");
    }
    // A short step without torques: the cube rests on the table where it was put.
    plant.advance(1_000_000).unwrap();
    assert_eq!(plant.t_ns(), 1_000_000);
    let after = plant.cube_pose();
    assert!((after.x - pose.x).hypot(after.y - pose.y) < 1e-4, "{after:?}");
    assert!((after.z - 0.0251).abs() < 1e-4, "{after:?}");
}

/// With no contact and no damping, the torques' work equals the fingers' kinetic energy
/// (links plus rotors): a wrong sign, a missing reaction torque on link 1 or a missing
/// armature breaks the balance.
#[test]
fn torque_work_becomes_kinetic_energy() {
    let hand = HandParameters { damping: 0.0, ..HandParameters::default() };
    let mut plant = InHandPlant::new(hand, ContactParameters::default(), CUBE_A).unwrap();
    // Straight fingers (q = 0) clear the cube at (0.1, 0): |y| of the tips 0.0365 > D/2.
    let torque = Vector4::new(0.02, -0.01, -0.015, 0.01);
    plant.set_torque(&torque).unwrap();
    let (mut work, mut q_prev) = (0.0, plant.joint_positions());
    for k in 1..=100 {
        plant.advance(k * 100_000).unwrap();
        let q = plant.joint_positions();
        work += torque.dot(&(q - q_prev));
        q_prev = q;
    }
    assert!(plant.finger_forces().iter().all(|f| *f == 0.0));
    let energy = plant.finger_kinetic_energy();
    assert!(work > 1e-4, "work {work}");
    assert!((energy - work).abs() < 0.02 * work, "kinetic energy {energy} J, work {work} J");
    // Without the rotors' energy the balance is off by far more than the tolerance.
    let rotors = 0.5 * hand.armature * plant.joint_velocities().norm_squared();
    assert!(rotors > 0.1 * work, "rotor energy {rotors} J of {work} J");
    // Positive torques turn positive (clockwise, eq. 5): the joint moved with its torque.
    let q = plant.joint_positions();
    assert!(q[0] > 0.0 && q[2] < 0.0, "{q}");
}

#[test]
fn bad_input_names_the_quantity() {
    let bad = InHandPlant::new(
        HandParameters { armature: -1.0, ..HandParameters::default() },
        ContactParameters::default(),
        CUBE_A,
    );
    assert!(matches!(bad, Err(SimError::InvalidParameter { name: "hand.armature", .. })));
    let bad =
        InHandPlant::new(HandParameters::default(), ContactParameters::default(), Cube { size: f64::NAN, mass: 0.1 });
    assert!(matches!(bad, Err(SimError::InvalidParameter { name: "cube.size", .. })));
    let mut plant = InHandPlant::new(HandParameters::default(), ContactParameters::default(), CUBE_A).unwrap();
    let e = plant.set_torque(&Vector4::new(0.0, f64::NAN, 0.0, 0.0)).unwrap_err();
    assert_eq!(e.to_string(), "torque.left2 = NaN is not finite");
    plant.advance(500_000).unwrap();
    let e = plant.advance(100_000).unwrap_err();
    assert!(matches!(e, SimError::TimeBackwards { t_ns: 100_000, now_ns: 500_000 }), "{e}");
    // A wild time is an error at once, not a loop of 10^14 substeps (found by the fuzz suite).
    let e = plant.advance(i64::MAX).unwrap_err();
    assert!(matches!(e, SimError::SpanTooLong { t_ns: i64::MAX, now_ns: 500_000, .. }), "{e}");
    assert_eq!(plant.t_ns(), 500_000);
    // A torque beyond the limit saturates at it.
    plant.set_torque(&Vector4::new(5.0, -5.0, 0.5, 0.0)).unwrap();
    assert_eq!(*plant.torque(), Vector4::new(2.0, -2.0, 0.5, 0.0));
    // A grasp point off the fingers' reach is a kinematics error, not a panic.
    let far = plant.place(Vector2::new(0.5, 0.0), 0.0, 0.5, 0);
    assert!(matches!(far, Err(SimError::Kinematics(_))), "{far:?}");
    // A wild but finite position is refused by name, not by a derived target that
    // overflowed (found by the fuzz suite).
    let wild = plant.place(Vector2::new(f64::MAX, 0.0), 0.0, 0.0, 0);
    assert!(matches!(wild, Err(SimError::InvalidParameter { name: "cube_xy.x", .. })), "{wild:?}");
}

/// A cube spinning alone on the table slows down at the rate of Coulomb friction at its
/// four corners, each bearing a quarter of its weight (the contact points of a box on a
/// plane): alpha = mu m g (D / sqrt 2) / (m D^2 / 6). The cube is where the plant starts
/// it, at (0.1, 0), clear of the straight fingers.
#[test]
fn a_spinning_cube_slows_down_by_corner_friction() {
    let mut fresh = InHandPlant::new(HandParameters::default(), ContactParameters::default(), CUBE_A).unwrap();
    fresh.advance(20_000_000).unwrap(); // settle on the table
    let omega0 = 15.0;
    fresh.set_cube_velocity(&nalgebra::SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 0.0, omega0)).unwrap();
    fresh.advance(20_000_000 + 1_000_000).unwrap();
    let w1 = fresh.cube_velocity()[5];
    fresh.advance(20_000_000 + 41_000_000).unwrap();
    let w2 = fresh.cube_velocity()[5];
    let alpha = (w1 - w2) / 0.040;
    let d = CUBE_A.size;
    let expected = 0.07 * 9.81 * (d / 2f64.sqrt()) * 6.0 / (d * d);
    println!("spin-down {alpha:.1} rad/s^2, four corners {expected:.1} rad/s^2");
    assert!((alpha / expected - 1.0).abs() < 0.1, "deceleration {alpha} rad/s^2, corners {expected}");
}
