//! The cube's angular rate from both fingers' joint rates by the rolling kinematics
//! (eqs. 4-13 of "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed
//! Vision"): while the cube turns in place about its centre, each finger's joint rates are
//! `omega` times eq. 13's solution for a unit rate, so `omega` is their least-squares
//! projection onto those two directions.

use nalgebra::Vector2;
use regrasp_kinematics::PlanarFinger;

use super::measurements::HandJoints;

/// The least-squares `omega` (rad/s) of a cube turning in place about `center` that
/// explains the joint rates `q_dot` of both fingers at joints `q` and cube angle
/// `theta_obj`; None where eq. 13 is singular for both fingers.
pub fn rolling_rate(
    fingers: [&PlanarFinger; 2],
    q: &HandJoints,
    q_dot: &HandJoints,
    theta_obj: f64,
    center: &Vector2<f64>,
) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for (finger, offset) in fingers.into_iter().zip([0, 2]) {
        let qf = Vector2::new(q[offset], q[offset + 1]);
        // Near a singularity this finger's rates say nothing about omega: left out.
        let Ok(unit) = finger.rotate_in_place(&qf, theta_obj, center, 1.0) else { continue };
        let direction = Vector2::new(unit[0], unit[1]);
        num += direction.dot(&Vector2::new(q_dot[offset], q_dot[offset + 1]));
        den += direction.norm_squared();
    }
    (den > 0.0).then(|| num / den)
}
