//! Section III-C of "Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist
//! Robotic System": `e_throw` is the identity for a throw that went as planned
//! (also when the whole throw is displaced rigidly: only the displacement counts), reads
//! a short, drifting or turning throw in the throw frame with the right signs, and the
//! residual update removes a constant bias at the rate its gain sets.

#[path = "common/throw.rs"]
mod common;

use common::*;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use regrasp_control::strategies::throwcatch::*;

fn frame() -> ThrowFrame {
    ThrowFrame::new(&Vector3::y(), &Vector3::new(0.0, 0.0, -9.81)).unwrap()
}

fn start() -> Isometry3<f64> {
    iso(Vector3::new(0.44, 0.01, 0.1), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.05))
}

fn apex() -> Isometry3<f64> {
    iso(Vector3::new(0.44, 0.0, 0.33), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.05))
}

#[test]
fn a_throw_as_planned_has_no_error() {
    let e = ThrowError::new(&start(), &apex(), &start(), &apex(), &frame());
    assert!(e.translation.norm() < 1e-15 && e.pitch.abs() < 1e-15 && e.off_axis_rotation < 1e-15);
    assert!(e.transform.rotation.angle() < 1e-15);
}

proptest! {
    /// A throw displaced rigidly (started elsewhere, landed correspondingly elsewhere)
    /// displaced the object as desired: e_throw compares displacements only.
    #[test]
    fn only_the_displacement_counts(dx in -0.05..0.05f64, dz in -0.05..0.05f64, turn in -0.5..0.5f64, ax in -1.0..1.0f64) {
        let axis = nalgebra::Unit::new_normalize(Vector3::new(ax, 1.0, 0.3));
        let c = iso(Vector3::new(dx, 0.01, dz), UnitQuaternion::from_axis_angle(&axis, turn));
        let e = ThrowError::new(&(c * start()), &(c * apex()), &start(), &apex(), &frame());
        prop_assert!(e.translation.norm() < 1e-12 && e.pitch.abs() < 1e-12 && e.off_axis_rotation < 1e-12);
    }
}

#[test]
fn short_drifting_and_turning_throws_read_in_the_throw_frame() {
    let f = frame();
    let short = iso(apex().translation.vector - Vector3::new(0.0, 0.0, 0.005), apex().rotation);
    let e = ThrowError::new(&start(), &short, &start(), &apex(), &f);
    assert!((e.translation - Vector3::new(0.0, 0.0, 0.005)).norm() < 1e-12, "{}", e.translation);
    let drift = iso(apex().translation.vector + Vector3::new(0.003, 0.0, 0.0), apex().rotation);
    let e = ThrowError::new(&start(), &drift, &start(), &apex(), &f);
    assert!((e.translation - Vector3::new(-0.003, 0.0, 0.0)).norm() < 1e-12);
    let turned =
        iso(apex().translation.vector, UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.035) * apex().rotation);
    let e = ThrowError::new(&start(), &turned, &start(), &apex(), &f);
    assert!((e.pitch + 0.035).abs() < 1e-12 && e.translation.norm() < 1e-12 && e.off_axis_rotation < 1e-12);
    let rolled =
        iso(apex().translation.vector, UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.02) * apex().rotation);
    let e = ThrowError::new(&start(), &rolled, &start(), &apex(), &f);
    assert!((e.off_axis_rotation - 0.02).abs() < 1e-12 && e.pitch.abs() < 1e-12);
    let c = e.correctable();
    assert_eq!((c.x, c.z, c.pitch), (e.translation.x, e.translation.z, e.pitch));
}

/// A stand-in throw: the apex lands at the aim plus a fixed bias (the arm's systematic
/// error), read by a camera with no noise.
fn throw_with_bias(aim: &ThrowResidual, bias: &ThrowResidual) -> ThrowError {
    let f = frame();
    let landed = iso(
        apex().translation.vector + f.to_world(aim.x + bias.x, 0.0, aim.z + bias.z),
        f.rotation_about_y(aim.pitch + bias.pitch) * apex().rotation,
    );
    ThrowError::new(&start(), &landed, &start(), &apex(), &f)
}

#[test]
fn the_residual_update_removes_a_bias_at_the_gains_rate() {
    let bias = ThrowResidual { x: 0.006, z: -0.004, pitch: 0.05 };
    for gain in [0.5, 1.0, 1.5] {
        let options = RefinementOptions { gain, ..RefinementOptions::default() };
        let mut r = ThrowResidual::ZERO;
        let first = throw_with_bias(&r, &bias).correctable();
        for k in 1..=6 {
            let e = throw_with_bias(&r, &bias).correctable();
            r = r.updated(&e, &options).unwrap();
            let after = throw_with_bias(&r, &bias).correctable();
            let expected = (1.0 - gain).powi(k);
            for (a, b) in [(after.x, first.x), (after.z, first.z), (after.pitch, first.pitch)] {
                assert!((a - expected * b).abs() < 1e-12, "gain {gain}, iteration {k}: {a} vs {}", expected * b);
            }
        }
    }
}

#[test]
fn the_residual_is_bounded_and_refuses_bad_input() {
    let options = RefinementOptions { gain: 1.0, max_translation: 0.01, max_pitch: 0.1 };
    let r = ThrowResidual::ZERO.updated(&ThrowResidual { x: 0.5, z: -0.5, pitch: 3.0 }, &options).unwrap();
    assert_eq!((r.x, r.z, r.pitch), (0.01, -0.01, 0.1));
    let nan = ThrowResidual::ZERO.updated(&ThrowResidual { x: f64::NAN, z: 0.0, pitch: 0.0 }, &options).unwrap_err();
    assert!(nan.to_string().contains("error.x"), "{nan}");
    let bad_gain = RefinementOptions { gain: 2.5, ..options };
    let e = ThrowResidual::ZERO.updated(&ThrowResidual::ZERO, &bad_gain).unwrap_err();
    assert!(e.to_string().contains("gain must be within (0, 2), got 2.5"), "{e}");
    let e = ThrowResidual { x: 0.2, z: 0.0, pitch: 0.0 }.validated(&RefinementOptions::default()).unwrap_err();
    assert!(e.to_string().contains("residual.x"), "{e}");
}

#[test]
fn a_vertical_jaw_axis_has_no_throw_frame() {
    let e = ThrowFrame::new(&Vector3::z(), &Vector3::new(0.0, 0.0, -9.81)).unwrap_err();
    assert!(e.to_string().contains("jaw axis"), "{e}");
    let f = ThrowFrame::new(&Vector3::new(0.1, 1.0, 0.05), &Vector3::new(0.0, 0.0, -9.81)).unwrap();
    assert!(
        (f.x.dot(&f.y)).abs() < 1e-15 && (f.y.dot(&f.z)).abs() < 1e-15 && f.rotation().matrix().determinant() > 0.999
    );
}
