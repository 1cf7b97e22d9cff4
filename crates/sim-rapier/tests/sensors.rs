//! The sensor models against their definitions: normal deviates' moments, the quarter
//! wrap, the camera's latency and noise, the encoders' quantisation.

use nalgebra::Vector4;
use regrasp_sim_rapier::{CameraParameters, Encoders, NormalDeviates, PlanarCamera, wrap_quarter};

#[test]
fn deviates_have_the_standard_normal_moments() {
    let mut d = NormalDeviates::new(7);
    let n = 200_000;
    let xs: Vec<f64> = (0..n).map(|_| d.standard_normal()).collect();
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    let within_one = xs.iter().filter(|x| x.abs() < 1.0).count() as f64 / n as f64;
    assert!(mean.abs() < 0.01, "mean {mean}");
    assert!((var - 1.0).abs() < 0.01, "variance {var}");
    assert!((within_one - 0.682_689).abs() < 0.005, "P(|z| < 1) = {within_one}");
}

#[test]
fn wrap_quarter_is_modulo_90_degrees_in_the_half_open_interval() {
    let d = |x: f64| x.to_radians();
    for (angle, wrapped) in
        [(0.0, 0.0), (44.0, 44.0), (45.0, 45.0), (46.0, -44.0), (-45.0, 45.0), (100.0, 10.0), (-100.0, -10.0)]
    {
        assert!(
            (wrap_quarter(d(angle)) - d(wrapped)).abs() < 1e-12,
            "{angle} -> {}",
            wrap_quarter(d(angle)).to_degrees()
        );
    }
}

#[test]
fn the_camera_shows_a_frame_after_its_latency_with_its_noise() {
    let p = CameraParameters::default();
    let mut camera = PlanarCamera::new(p, 0.05, 1).unwrap();
    camera.expose(0, 0.1, 0.0, 0.2);
    assert!(camera.latest(999_999).is_none());
    let e = camera.latest(1_000_000).unwrap();
    assert_eq!(e.t_ns, 0);
    // Noise of the stated size: 0.3 px of 0.25 mm, 0.5 px over half the side.
    let (mut sx, mut st, n) = (0.0, 0.0, 5000u64);
    for k in 1..=n {
        camera.expose(k * 1_428_571, 0.1, 0.0, 0.2);
        let e = camera.latest(k * 1_428_571 + 1_000_000).unwrap();
        sx += (e.x - 0.1).powi(2);
        st += (e.theta - 0.2).powi(2);
    }
    let (sigma_x, sigma_theta) = ((sx / n as f64).sqrt(), (st / n as f64).sqrt());
    assert!((sigma_x / 7.5e-5 - 1.0).abs() < 0.05, "centroid sigma {sigma_x}");
    assert!((sigma_theta / 5e-3 - 1.0).abs() < 0.05, "angle sigma {sigma_theta}");
}

#[test]
fn encoders_round_to_whole_counts() {
    let mut enc = Encoders::new(65_536, 0.0, 0).unwrap();
    let step = core::f64::consts::TAU / 65_536.0;
    let q = Vector4::new(0.4 * step, 0.6 * step, -10.49 * step, 1.0);
    let read = enc.read(&q);
    assert_eq!(read, Vector4::new(0.0, step, -10.0 * step, (1.0 / step).round() * step));
    assert!(Encoders::new(0, 0.0, 0).is_err());
}
