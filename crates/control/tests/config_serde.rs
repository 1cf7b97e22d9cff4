//! The configs' serde form (the `serde` feature, which the Python binding enables): every
//! field but the in-hand `object_size` has the Rust default, an unknown field is refused
//! by name, the serialized default deserializes to itself, and range checks stay in
//! `validated()`. Oracles: the configs' own `Default`/`paper` values and their field
//! names.
#![cfg(feature = "serde")]

use regrasp_control::ControlError;
use regrasp_control::strategies::inhand::{CatchTrigger, InHandConfig, InHandController};
use regrasp_control::strategies::scoop::{ScoopConfig, ScoopPlan};
use regrasp_control::strategies::throwcatch::ThrowCatchConfig;
use serde_json::json;

#[test]
fn missing_fields_take_the_defaults_and_defaults_round_trip() {
    let c: InHandConfig = serde_json::from_value(json!({"object_size": 0.05, "catch_trigger": "predicted"})).unwrap();
    assert_eq!(c, InHandConfig { catch_trigger: CatchTrigger::Predicted, ..InHandConfig::paper(0.05) });
    let round: InHandConfig = serde_json::from_value(serde_json::to_value(InHandConfig::paper(0.05)).unwrap()).unwrap();
    assert_eq!(round, InHandConfig::paper(0.05));
    let s: ScoopConfig = serde_json::from_value(json!({"d": 0.01})).unwrap();
    assert_eq!(s, ScoopConfig { d: 0.01, ..ScoopConfig::default() });
    let t: ThrowCatchConfig =
        serde_json::from_value(json!({"vertical_speed": 1.2, "refinement": {"gain": 0.5}})).unwrap();
    assert_eq!((t.vertical_speed, t.refinement.gain, t.refinement.max_pitch), (1.2, 0.5, 0.35));
}

#[test]
fn unknown_fields_and_wrong_types_are_refused_by_name() {
    let e = serde_json::from_value::<InHandConfig>(json!({"object_size": 0.05, "omegaa": 1.0})).unwrap_err();
    assert!(e.to_string().contains("unknown field `omegaa`"), "{e}");
    let e = serde_json::from_value::<InHandConfig>(json!({"servo": {"kp": 1.0, "ki": 2.0}})).unwrap_err();
    assert!(e.to_string().contains("unknown field `ki`"), "{e}");
    let e = serde_json::from_value::<ScoopConfig>(json!({"alpha": "steep"})).unwrap_err();
    assert!(e.to_string().contains("invalid type: string \"steep\", expected f64"), "{e}");
    let e = serde_json::from_value::<ThrowCatchConfig>(json!({"kp": vec![1.0; 9]})).unwrap_err();
    assert!(e.to_string().contains("invalid length 9"), "{e}");
    let e = serde_json::from_value::<InHandConfig>(
        json!({"left": {"l1": -0.06, "l2": 0.03, "tip_radius": 0.01, "base_offset": 0.04, "side": "left"}}),
    )
    .unwrap_err();
    assert!(e.to_string().contains("l1 must be > 0, got -0.06"), "{e}");
}

#[test]
fn range_checks_stay_in_validated() {
    // Deserializes (a float), refused when the controller is built, by name and value.
    let c: InHandConfig = serde_json::from_value(json!({"object_size": 0.05, "squeeze": 0.5})).unwrap();
    let e = InHandController::new(c).unwrap_err();
    assert_eq!(e.to_string(), "squeeze must be within [0, 0.01] m, got 0.5");
    // object_size has no default: unset, it is NaN and refused.
    let e = InHandController::new(serde_json::from_value(json!({})).unwrap()).unwrap_err();
    assert!(matches!(e, ControlError::InvalidConfig { name: "object_size", .. }), "{e}");
    let s: ScoopConfig = serde_json::from_value(json!({"alpha": 2.0})).unwrap();
    assert_eq!(ScoopPlan::new(&s).unwrap_err().to_string(), "alpha must be in (0, pi/2) rad, got 2");
    // A per-joint list shorter than the chain is refused when validated for the chain.
    let t: ThrowCatchConfig = serde_json::from_value(json!({"kd": [80.0, 80.0]})).unwrap();
    let e = t.validated(6).unwrap_err();
    assert_eq!(e, ControlError::WrongLength { name: "kd", expected: 6, got: 2 });
    let fits = ThrowCatchConfig::default().validated(6).unwrap();
    assert_eq!(fits.kp.as_slice()[6..], [0.0, 0.0], "entries past the chain's joints are zeroed");
}
