//! The physics checks the MuJoCo plant passes (`tests/strategies/inhand/test_inhand_physics.py`), on the
//! rapier plant with the same controller and thresholds: eq. 13 turns the cube in place,
//! and the fingertips roll on its faces without slipping.

use nalgebra::Vector2;
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_sim_rapier::{Cube, InHandTrialSetup, TruthSample, run_trial};

const ROTATING: u8 = 1;
const OBJECTS: [(&str, Cube); 3] = [
    ("A", Cube { size: 0.0502, mass: 0.06 }),
    ("B", Cube { size: 0.0555, mass: 0.08 }),
    ("C", Cube { size: 0.0662, mass: 0.15 }),
];
const SETTINGS: [(&str, f64, f64); 4] =
    [("E1", 0.104, -0.018), ("E2", 0.095, -0.009), ("E3", 0.086, 0.0), ("E4", 0.076, 0.010)];

fn rotating(object: Cube, cog_x: f64, grasp_offset: f64, seed: u64, duration_s: f64) -> Vec<TruthSample> {
    let mut setup = InHandTrialSetup::experiment(object, cog_x, grasp_offset, seed);
    setup.duration_s = duration_s;
    run_trial(&setup).unwrap().series
}

/// While rotating the cube turns at about the commanded omega and its CoG stays within
/// 2.5 mm (eq. 13 holds in the physics): the MuJoCo test's thresholds, its seed 3. Only
/// the grasp and the rotation are simulated (the release comes ~15 ms in).
#[test]
fn eq13_turns_the_cube_in_place() {
    let mut failures = Vec::new();
    for (name, cube) in OBJECTS {
        for (setting, cog_x, offset) in SETTINGS {
            let s = rotating(cube, cog_x, offset, 3, 0.03);
            let rot: Vec<&TruthSample> = s.iter().filter(|r| r.phase == ROTATING).collect();
            assert!(rot.len() >= 10, "{name} {setting}: {} rotating ticks", rot.len());
            let drift = rot.iter().map(|r| (r.x - rot[0].x).hypot(r.y - rot[0].y)).fold(0.0, f64::max);
            let omega_end = rot[rot.len() - 1].omega;
            println!("{name} {setting}: drift {:.2} mm, omega at release {omega_end:.2} rad/s", drift * 1e3);
            if drift >= 2.5e-3 || !(0.75 * 15.0 < omega_end && omega_end < 1.15 * 15.0) {
                failures.push(format!("{name} {setting}: drift {drift:.4} m, omega {omega_end:.2}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// Rolling without slip: the contact point moves along the face by -r times the change
/// of theta_F (equal arcs on tip and face) within 20 %, from rapier's own contact points
/// (objects A and B, settings E1 and E4, seed 5, as the MuJoCo test).
#[test]
fn fingertips_roll_on_the_cube() {
    let fingers = [PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right)];
    let r = fingers[0].tip_radius();
    for (name, cube) in &OBJECTS[..2] {
        for (setting, cog_x, offset) in [SETTINGS[0], SETTINGS[3]] {
            let s = rotating(*cube, cog_x, offset, 5, 0.015);
            for (side, finger) in fingers.iter().enumerate() {
                let sign = finger.side().sign();
                // (theta_F, position along the touched face) while rotating.
                let rows: Vec<(f64, f64)> = s
                    .iter()
                    .filter(|row| row.t >= 0.0)
                    .filter_map(|row| {
                        let p = row.tip_contacts[side]?;
                        let yaw = row.theta;
                        let normal = Vector2::new(-yaw.sin(), yaw.cos()) * sign;
                        let tangent = Vector2::new(-normal[1], normal[0]);
                        let along = (Vector2::new(p[0], p[1]) - Vector2::new(row.x, row.y)).dot(&tangent);
                        let qf = Vector2::new(row.q[2 * side], row.q[2 * side + 1]);
                        Some((finger.theta_f(&qf, yaw), along))
                    })
                    .collect();
                assert!(rows.len() >= 12, "{name} {setting} finger {side} lost the cube while rotating");
                let d_theta_f = rows[rows.len() - 1].0 - rows[0].0;
                let d_along = rows[rows.len() - 1].1 - rows[0].1;
                println!(
                    "{name} {setting} finger {side}: d theta_F {:.1} deg, d along {:.3} mm, -r d theta_F {:.3} mm",
                    d_theta_f.to_degrees(),
                    d_along * 1e3,
                    -r * d_theta_f * 1e3
                );
                assert!(d_theta_f.abs() > 10f64.to_radians(), "{name} {setting} finger {side}: {d_theta_f}");
                let expected = -r * d_theta_f;
                assert!(
                    (d_along - expected).abs() <= 0.2 * expected.abs(),
                    "{name} {setting} finger {side}: {d_along} vs {expected}"
                );
            }
        }
    }
}

/// The same setup and seed give bit-identical ground truth.
#[test]
fn a_trial_is_bit_identical_on_rerun() {
    let (_, cube) = OBJECTS[1];
    let a = rotating(cube, 0.095, -0.009, 11, 0.02);
    let b = rotating(cube, 0.095, -0.009, 11, 0.02);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(format!("{x:?}"), format!("{y:?}"));
        assert_eq!(x.theta.to_bits(), y.theta.to_bits());
    }
    let c = rotating(cube, 0.095, -0.009, 12, 0.02);
    assert_ne!(a.last().map(|r| r.x.to_bits()), c.last().map(|r| r.x.to_bits()), "another seed, another trial");
}
