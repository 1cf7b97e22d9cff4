//! Grasp mechanics of "Regrasping Control by Multi-fingered Robot Hand" against
//! independent oracles: rigid-body motion by finite differences for `J_o`, the
//! definitions `J_oᵀ B_g = 0` and `J_oᵀ F_m = T` on random grasps, exact recovery of
//! known components (eqs. 22 and the grasping/manipulating split), and the friction
//! angle in closed form.

use nalgebra::{Rotation3, SVector, Vector3, Vector6};
use proptest::prelude::*;
use regrasp_kinematics::grasp::{
    ContactForces, DirectionBasis, GraspError, ThreeContactGrasp, WeightedGrasp, decompose_along, friction_angle,
    in_friction_cone,
};

fn vec3() -> impl Strategy<Value = Vector3<f64>> {
    (-0.1..0.1f64, -0.1..0.1f64, -0.1..0.1f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Three contacts whose triangle is far from degenerate (area > 1e-4 m²).
fn grasp() -> impl Strategy<Value = ThreeContactGrasp> {
    (vec3(), vec3(), vec3())
        .prop_filter("non-degenerate", |(a, b, c)| 0.5 * (b - a).cross(&(c - a)).norm() > 1e-4)
        .prop_map(|(a, b, c)| ThreeContactGrasp::new([a, b, c]).unwrap())
}

fn weights() -> impl Strategy<Value = [f64; 3]> {
    [0.2..3.0f64, 0.2..3.0f64, 0.2..3.0f64]
}

fn wrench() -> impl Strategy<Value = Vector6<f64>> {
    proptest::array::uniform6(-5.0..5.0f64).prop_map(Vector6::from)
}

proptest! {
    #[test]
    fn grasp_map_gives_rigid_body_contact_velocities(g in grasp(), v in vec3(), w in vec3()) {
        // Finite difference of the contact points moved by the rigid motion (v, w) over dt.
        let dt = 1e-7;
        let twist = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let jv = g.grasp_map() * twist;
        let rot = Rotation3::new(w * dt);
        for (i, p) in g.points().iter().enumerate() {
            let moved = rot * p + v * dt;
            let fd = (moved - p) / dt;
            for k in 0..3 {
                prop_assert!((jv[3 * i + k] - fd[k]).abs() < 1e-6, "contact {i}: {} vs {}", jv[3 * i + k], fd[k]);
            }
        }
    }

    #[test]
    fn resultant_is_sum_of_forces_and_moments(g in grasp(), f in proptest::array::uniform9(-3.0..3.0f64)) {
        let forces = ContactForces::from(f);
        let t = g.resultant(&forces);
        let mut sum = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for (i, p) in g.points().iter().enumerate() {
            let fi = forces.fixed_rows::<3>(3 * i).into_owned();
            sum += fi;
            moment += p.cross(&fi);
        }
        prop_assert!((t.fixed_rows::<3>(0) - sum).norm() < 1e-12);
        prop_assert!((t.fixed_rows::<3>(3) - moment).norm() < 1e-12);
    }

    #[test]
    fn grasping_forces_give_no_resultant(g in grasp()) {
        let product = g.grasp_map().transpose() * g.grasping_basis();
        prop_assert!(product.abs().max() < 1e-12, "J_oᵀ B_g = {product}");
    }

    #[test]
    fn manipulating_forces_give_the_resultant(g in grasp(), w in weights(), t in wrench()) {
        let fm = g.manipulating_forces(&w, &t).unwrap();
        let back = g.grasp_map().transpose() * fm;
        prop_assert!((back - t).norm() < 1e-8 * (1.0 + t.norm()), "J_oᵀ F_m = {back} for T = {t}");
    }

    #[test]
    fn equal_weights_give_least_norm_forces_orthogonal_to_grasping(g in grasp(), t in wrench()) {
        let fm = g.manipulating_forces(&[1.0; 3], &t).unwrap();
        let along = g.grasping_basis().transpose() * fm;
        prop_assert!(along.norm() < 1e-8 * (1.0 + fm.norm()), "B_gᵀ F_m = {along}");
    }

    #[test]
    fn split_recovers_known_parameters(g in grasp(), w in weights(),
                                       hg in proptest::array::uniform3(0.0..3.0f64),
                                       hm in proptest::array::uniform6(-3.0..3.0f64)) {
        let (hg, hm) = (Vector3::from(hg), SVector::<f64, 6>::from(hm));
        let forces = g.grasping_basis() * hg + g.manipulating_basis(&w).unwrap() * hm;
        let (hg2, hm2) = g.decompose(&w, &forces).unwrap();
        prop_assert!((hg2 - hg).norm() < 1e-7, "h_g {hg2} vs {hg}");
        prop_assert!((hm2 - hm).norm() < 1e-7, "h_m {hm2} vs {hm}");
    }

    /// The factorised grasp a tick uses gives the general LU solutions' figures.
    #[test]
    fn weighted_grasp_matches_the_general_solutions(g in grasp(), w in weights(), t in wrench(),
                                                   f in proptest::array::uniform9(-3.0..3.0f64),
                                                   hg in proptest::array::uniform3(0.0..3.0f64)) {
        let fast = WeightedGrasp::new(&g, &w).unwrap();
        let scale = |v: f64| 1e-9 * (1.0 + v);
        let (fm, fm_lu) = (fast.manipulating_forces(&t).unwrap(), g.manipulating_forces(&w, &t).unwrap());
        prop_assert!((fm - fm_lu).norm() < scale(fm_lu.norm()), "F_m {fm} vs {fm_lu}");
        let hg = Vector3::from(hg);
        prop_assert!((fast.grasping_forces(&hg) - g.grasping_forces(&hg)).norm() < 1e-12);
        let f = ContactForces::from(f);
        let ((hg1, hm1), (hg2, hm2)) = (fast.decompose(&f).unwrap(), g.decompose(&w, &f).unwrap());
        prop_assert!((hg1 - hg2).norm() < scale(hg2.norm()), "h_g {hg1} vs {hg2}");
        prop_assert!((hm1 - hm2).norm() < scale(hm2.norm()), "h_m {hm1} vs {hm2}");
    }

    /// One factorised basis used for two forces gives each force's fresh
    /// `decompose_along`, bit for bit (the four-finger tick shares one between its grasps).
    #[test]
    fn a_direction_basis_is_reusable(e0 in vec3(), e1 in vec3(), e2 in vec3(), f in vec3(), g in vec3()) {
        let e = [e0, e1, e2];
        prop_assume!(e0.normalize().cross(&e1.normalize()).dot(&e2.normalize()).abs() > 0.05);
        let basis = DirectionBasis::new(&e).unwrap();
        for force in [f, g, f] {
            prop_assert_eq!(basis.components(&force).unwrap(), decompose_along(&force, &e).unwrap());
        }
    }

    #[test]
    fn eq22_recovers_known_components(e0 in vec3(), e1 in vec3(), e2 in vec3(),
                                      abc in proptest::array::uniform3(-5.0..5.0f64)) {
        let (u0, u1, u2) = (e0.normalize(), e1.normalize(), e2.normalize());
        prop_assume!(u0.cross(&u1).dot(&u2).abs() > 0.05);
        let f = u0 * abc[0] + u1 * abc[1] + u2 * abc[2];
        // Unnormalised directions: the function normalises them.
        let got = decompose_along(&f, &[e0, e1, e2]).unwrap();
        for k in 0..3 {
            prop_assert!((got[k] - abc[k]).abs() < 1e-9 * (1.0 + abc[k].abs()) / u0.cross(&u1).dot(&u2).abs());
        }
    }

    #[test]
    fn friction_angle_matches_closed_form(normal in 0.01..10.0f64, tangential in 0.0..10.0f64, phi in 0.0..std::f64::consts::TAU, mu in 0.0..2.0f64) {
        // Normal along z, tangential part in the x-y plane at angle phi.
        let f = Vector3::new(tangential * phi.cos(), tangential * phi.sin(), normal);
        let a = Vector3::new(0.0, 0.0, 2.0);
        let angle = friction_angle(&f, &a).unwrap();
        prop_assert!((angle - (tangential / normal).atan()).abs() < 1e-12);
        // Eq. 10 as the paper writes it: fᵀa/|f||a| >= 1/sqrt(1 + mu²), away from the boundary.
        let lhs = f.dot(&a) / (f.norm() * a.norm());
        let rhs = 1.0 / (1.0 + mu * mu).sqrt();
        prop_assume!((lhs - rhs).abs() > 1e-9);
        prop_assert_eq!(in_friction_cone(&f, &a, mu).unwrap(), lhs >= rhs);
    }
}

#[test]
fn collinear_contacts_are_refused_with_their_area() {
    let p = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.01, 0.0, 0.0), Vector3::new(0.02, 0.0, 0.0)];
    let err = ThreeContactGrasp::new(p).unwrap_err();
    assert!(matches!(err, GraspError::Degenerate { .. }));
    assert!(err.to_string().contains("area 0 m^2"), "{err}");
}

#[test]
fn coplanar_directions_are_refused_by_eq22() {
    let e = [Vector3::x(), Vector3::y(), Vector3::new(1.0, 1.0, 0.0)];
    let err = decompose_along(&Vector3::new(1.0, 2.0, 3.0), &e).unwrap_err();
    assert!(err.to_string().contains("[e_14 e_13 e_12] is singular"), "{err}");
}

#[test]
fn bad_inputs_name_the_quantity() {
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(
        ThreeContactGrasp::new([nan, Vector3::y(), Vector3::z()]).unwrap_err().to_string().contains("contact position")
    );
    let g = ThreeContactGrasp::new([Vector3::x(), Vector3::y(), Vector3::z()]).unwrap();
    let err = g.manipulating_forces(&[1.0, -1.0, 1.0], &Vector6::zeros()).unwrap_err();
    assert_eq!(err.to_string(), "manipulating weight must be in (0, 1e6], got -1");
    assert!(friction_angle(&Vector3::zeros(), &Vector3::z()).unwrap_err().to_string().contains("|contact force|"));
    assert!(
        in_friction_cone(&Vector3::z(), &Vector3::z(), -0.1).unwrap_err().to_string().contains("friction coefficient")
    );
}
