//! The spin and gaiting controllers' `update` under arbitrary measurements and times:
//! a command is finite and within the torque limit, or the update is an error; never a
//! panic. Oracle: the config's torque limit, independent of the law. Also the profile
//! table against linear interpolation of its samples.

#[path = "common/spin.rs"]
mod common;

use common::TICK;
use nalgebra::Vector4;
use proptest::prelude::*;
use regrasp_control::Controller;
use regrasp_control::strategies::spin::{
    DiskFrame, GaitingConfig, GaitingController, ProfileTable, SpinController, SpinMeasurements,
};

fn any_value(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => lo..hi,
        1 => prop::num::f64::ANY,
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, 5e-324, 0.0]),
    ]
}

type Tick = (i64, [f64; 4], Option<(i64, f64)>);

fn tick() -> impl Strategy<Value = Tick> {
    (
        prop_oneof![8 => 1_000_000i64..1_000_001, 1 => 1i64..400_000_000, 1 => -5_000_000i64..1],
        [any_value(-3.0, 3.0), any_value(-3.0, 3.0), any_value(-3.0, 3.0), any_value(-3.0, 3.0)],
        prop::option::of((-100_000_000i64..1, any_value(-4.0, 4.0))),
    )
}

fn measurements(t: i64, (_, q, camera): &Tick) -> SpinMeasurements {
    SpinMeasurements {
        joints: Vector4::from_column_slice(q),
        camera: camera.map(|(age, angle)| DiskFrame { t_ns: t + age, angle }),
    }
}

/// Runs `tick` (a controller's, giving its torques or an error) over `ticks` at their
/// times: every torque it gives is finite and within `limit`.
fn torques_stay_bounded<E>(
    ticks: &[Tick],
    limit: f64,
    mut tick: impl FnMut(i64, &SpinMeasurements) -> Result<Vector4<f64>, E>,
) -> Result<(), TestCaseError> {
    let mut t = 0i64;
    for tk in ticks {
        t = t.saturating_add(tk.0);
        if let Ok(torque) = tick(t, &measurements(t, tk)) {
            for (i, v) in torque.iter().enumerate() {
                prop_assert!(v.is_finite() && v.abs() <= limit, "torque[{}] = {} with limit {}", i, v, limit);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn spin_torques_are_finite_and_bounded(ticks in prop::collection::vec(tick(), 1..300)) {
        let config = common::config(2.0);
        let limit = config.gains.torque_limit;
        let mut c = SpinController::new(config).unwrap();
        torques_stay_bounded(&ticks, limit, |t, m| c.update(t, TICK, m).map(|cmd| cmd.torque))?;
    }

    #[test]
    fn gaiting_torques_are_finite_and_bounded(ticks in prop::collection::vec(tick(), 1..300)) {
        let config = GaitingConfig::default();
        let limit = config.gains.torque_limit;
        let mut c = GaitingController::new(config).unwrap();
        torques_stay_bounded(&ticks, limit, |t, m| c.update(t, TICK, m).map(|cmd| cmd.torque))?;
    }

    #[test]
    fn the_table_interpolates_its_samples_linearly(t in -1.0f64..3.0) {
        let data = common::profile();
        let table = ProfileTable::new(&data).unwrap();
        let s = table.at(t);
        // Oracle: the two neighbouring samples of the data, weighted by hand.
        let x = (t / data.dt).clamp(0.0, (data.theta.len() - 1) as f64);
        let i = (x.floor() as usize).min(data.theta.len() - 2);
        let w = x - i as f64;
        for j in 0..4 {
            let expected = data.theta[i][j] * (1.0 - w) + data.theta[i + 1][j] * w;
            prop_assert!((s.theta[j] - expected).abs() < 1e-12);
        }
        let f = data.force[i][0] * (1.0 - w) + data.force[i + 1][0] * w;
        prop_assert!((s.force[0] - f).abs() < 1e-12);
    }
}
