//! A 13-joint hand over a vertical pipe for the four-finger tests, built directly as
//! serial chains (the same layout as the Python plant: thumb at 180 deg, fingers at
//! +35, 0, -35 deg, the middle finger's contact and mount 20 mm above the others', each
//! with ab/adduction about its radial axis and two flexion joints; the thumb with an
//! opposition joint about the vertical first), and the joint angles that put every tip
//! centre on the pipe.

#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};
use regrasp_control::strategies::fourfinger::{FourFingerConfig, FourFingerHand, JOINTS};
use regrasp_kinematics::serial_chain::{
    IkOptions, JointKind, JointParameters, JointVector, Link, LinkInertia, SerialChain,
};

pub const AZIMUTH_DEG: [f64; 4] = [180.0, 35.0, 0.0, -35.0];
pub const PIPE_RADIUS: f64 = 0.035;
pub const TIP_RADIUS: f64 = 0.012;
pub const CONTACT_Z: [f64; 4] = [0.02, 0.02, 0.04, 0.02];

fn link(rotation: Matrix3<f64>, translation: Vector3<f64>, mass: f64, com: Vector3<f64>) -> Link {
    Link {
        kind: JointKind::Revolute,
        rotation,
        translation,
        inertia: LinkInertia::from_com(mass, &com, &(Matrix3::identity() * 1e-5)),
        joint: JointParameters { armature: 2e-3, damping: 0.01, friction: 0.005 },
        range: [-3.0, 3.0],
    }
}

/// The chain of finger `f` (0 thumb).
pub fn chain(f: usize) -> SerialChain {
    let phi = AZIMUTH_DEG[f].to_radians();
    let (c, s) = (phi.cos(), phi.sin());
    let z_j2 = CONTACT_Z[f] + 0.0798;
    let base = Vector3::new(0.08 * c, 0.08 * s, z_j2 + 0.0164);
    // Frame of j1: z along the radial direction, x down, y tangential.
    let r0 = Matrix3::from_columns(&[Vector3::new(0.0, 0.0, -1.0), Vector3::new(-s, c, 0.0), Vector3::new(c, s, 0.0)]);
    // Frame of j2 in j1's: z along j1's y (tangential), x along j1's x (down).
    let r1 = Matrix3::from_columns(&[Vector3::x(), Vector3::new(0.0, 0.0, -1.0), Vector3::y()]);
    let mut links = Vec::new();
    let mut first_translation = base;
    if f == 0 {
        links.push(link(Matrix3::identity(), base + Vector3::new(0.0, 0.0, 0.01), 0.07, Vector3::zeros()));
        first_translation = Vector3::new(0.0, 0.0, -0.01);
    }
    links.push(link(r0, first_translation, 0.07, Vector3::new(0.0164, 0.0, 0.0)));
    links.push(link(r1, Vector3::new(0.0164, 0.0, 0.0), 0.09, Vector3::new(0.8 * 0.054, 0.0, 0.0)));
    links.push(link(Matrix3::identity(), Vector3::new(0.054, 0.0, 0.0), 0.03, Vector3::new(0.03, 0.0, 0.0)));
    SerialChain::new(&links, Matrix3::identity(), Vector3::new(0.0674, 0.0, 0.0), Vector3::new(0.0, 0.0, -9.81))
        .unwrap()
}

pub fn hand() -> FourFingerHand {
    FourFingerHand::new([chain(0), chain(1), chain(2), chain(3)]).unwrap()
}

/// The tip centre of finger `f` touching the pipe.
pub fn tip_target(f: usize) -> Vector3<f64> {
    let phi = AZIMUTH_DEG[f].to_radians();
    let r = PIPE_RADIUS + TIP_RADIUS;
    Vector3::new(r * phi.cos(), r * phi.sin(), CONTACT_Z[f])
}

/// The hand's joints with every tip on the pipe (the thumb's opposition at 0).
pub fn grasp_joints() -> [f64; JOINTS] {
    let mut q = [0.0; JOINTS];
    let mut k = 0;
    for f in 0..4 {
        let ch = chain(f);
        let mut q0 = JointVector::zeros();
        q0[ch.dof() - 2] = -0.5;
        q0[ch.dof() - 1] = 1.5;
        let sol = ch.ik(&tip_target(f), None, &q0, &IkOptions::default()).unwrap();
        assert!(sol.residual < 1e-8, "finger {f}: residual {}", sol.residual);
        for j in 0..ch.dof() {
            q[k] = sol.q[j];
            k += 1;
        }
    }
    q
}

pub fn config() -> FourFingerConfig {
    FourFingerConfig { tip_radius: TIP_RADIUS, object_radius: PIPE_RADIUS, ..FourFingerConfig::default() }
}
