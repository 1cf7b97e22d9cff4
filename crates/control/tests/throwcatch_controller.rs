//! The throw-and-catch phase machine ("Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System") on a stand-in plant that tracks the
//! reference perfectly, one tick late, with a 30 fps camera of 50 ms latency: the start
//! pose is the mean of the start frames, the jaws open at the release and close before
//! the apex, the apex frame is the one exposed nearest the apex, e_throw reads what the
//! stand-in object did, and bad input faults the controller instead of moving it.

#[path = "common/throw.rs"]
mod common;

use common::*;
use nalgebra::{Isometry3, Vector3};
use regrasp_control::Controller;
use regrasp_control::strategies::throwcatch::*;
use regrasp_kinematics::serial_chain::JointVector;

const PERIOD: i64 = 1_000_000;
const FRAME: i64 = 33_333_333;
const LATENCY: i64 = 50_000_000;

struct Run {
    controller: ThrowCatchController,
    phases: Vec<(i64, Phase)>,
    gripper: Vec<(i64, f64)>,
}

/// Runs a whole throw. After release the stand-in object sits at the desired apex moved
/// by `miss` (world); before, it rides in the gripper.
fn run(config: ThrowCatchConfig, miss: Isometry3<f64>) -> Run {
    let chain = arm();
    let mut controller = ThrowCatchController::new(chain, config).unwrap();
    let q0 = start_joints(&chain);
    controller.reset(0, &at_rest(q0)).unwrap();
    let (mut q, mut qd) = (q0, JointVector::zeros());
    let mut frames: Vec<(i64, PoseEstimate)> = Vec::new();
    let mut run = Run { controller, phases: vec![], gripper: vec![] };
    let mut last_phase = None;
    let mut last_grip = f64::NAN;
    for k in 0..1200i64 {
        let t = k * PERIOD;
        let c = &run.controller;
        let released = c.diagnostics().release_ns >= 0 && t >= c.diagnostics().release_ns;
        if t % FRAME < PERIOD {
            let exposed = t - t % FRAME;
            let pose = if released {
                miss * c.trajectory().unwrap().desired_apex()
            } else {
                let (p, r) = chain.forward_kinematics(&q).unwrap();
                iso(p, unit(&r)) * object_in_gripper()
            };
            frames.push((exposed + LATENCY, PoseEstimate { t_ns: exposed, pose }));
        }
        let visible = frames.iter().rev().find(|(at, _)| *at <= t).map(|(_, f)| *f);
        let cmd = run.controller.update(t, TICK, &ThrowCatchMeasurements { q, qd, camera: visible }).unwrap();
        if last_phase != Some(cmd.phase) {
            run.phases.push((t, cmd.phase));
            last_phase = Some(cmd.phase);
        }
        if cmd.gripper != last_grip {
            run.gripper.push((t, cmd.gripper));
            last_grip = cmd.gripper;
        }
        // The stand-in plant: it is where it was told to be, one tick late.
        q = cmd.reference.q;
        qd = cmd.reference.qd;
    }
    run
}

#[test]
fn phases_follow_the_plan_and_the_jaws_its_instants() {
    let config = ThrowCatchConfig { open_lead: 0.004, ..ThrowCatchConfig::default() };
    let r = run(config, Isometry3::identity());
    let names: Vec<Phase> = r.phases.iter().map(|p| p.1).collect();
    assert_eq!(names, [Phase::Observing, Phase::Planning, Phase::Throwing, Phase::Catching, Phase::Holding]);
    let d = *r.controller.diagnostics();
    // Observing ends once three frames exposed after 0.1 s are visible: exposures at
    // 133, 167 and 200 ms, the last visible at 250 ms.
    assert_eq!(d.phase_start_ns[Phase::Planning as usize], 250 * PERIOD);
    assert_eq!(d.start_frames_used, 3);
    let plan_ticks = (d.throw_start_ns - d.phase_start_ns[Phase::Planning as usize]) / PERIOD;
    let samples = r.controller.plan().len() as i64;
    let per_tick = config.samples_per_tick as i64;
    assert_eq!(plan_ticks, (samples + per_tick - 1) / per_tick);
    assert_eq!(d.release_ns, d.throw_start_ns + 250 * PERIOD);
    assert_eq!(d.phase_start_ns[Phase::Catching as usize], d.release_ns);
    let flight = (config.vertical_speed / 9.81 * 1e9).round() as i64;
    assert_eq!(d.apex_ns, d.release_ns + flight);
    // Jaws: closed, open 4 ms before the release, closed close_lead before the apex.
    assert_eq!(r.gripper[0].1, config.grip_closed);
    assert_eq!(r.gripper[1], (d.release_ns - 4 * PERIOD, config.grip_open));
    let close_at = r.gripper[2].0;
    let lead = (config.close_lead * 1e9).round() as i64;
    assert_eq!(r.gripper[2].1, config.grip_closed);
    assert!(close_at >= d.apex_ns - lead && close_at < d.apex_ns - lead + PERIOD, "{close_at}");
    assert_eq!(r.gripper.len(), 3);
    assert_eq!((d.open_command_ns, d.close_command_ns), (r.gripper[1].0, close_at));
    // Perfect tracking one tick late: the controller's view of its error is one tick of motion.
    assert!(d.max_tracking_error.amax() < 0.02, "{}", d.max_tracking_error);
}

#[test]
fn start_and_apex_estimates_and_the_throw_error() {
    let r = run(ThrowCatchConfig::default(), Isometry3::identity());
    let c = &r.controller;
    let d = c.diagnostics();
    let apex = c.apex_estimate().expect("an apex frame");
    let nearest = ((d.apex_ns as f64 / FRAME as f64).round() as i64) * FRAME;
    assert_eq!(apex.t_ns, nearest);
    // The start estimate is the object in the gripper at the start joints.
    let chain = arm();
    let (p, rot) = chain.forward_kinematics(&start_joints(&chain)).unwrap();
    let truth = iso(p, unit(&rot)) * object_in_gripper();
    let s = c.start_estimate().unwrap();
    assert!((s.translation.vector - truth.translation.vector).norm() < 1e-12);
    assert!(c.trajectory().unwrap().grasp().translation.vector.norm() > 1e-3);
    let e = c.throw_error().unwrap();
    assert!(e.translation.norm() < 1e-12 && e.pitch.abs() < 1e-12, "{:?}", e.translation);

    // An object that came 6 mm short and 2 mm forward, turned 1 deg about y.
    let f = *c.trajectory().unwrap().frame();
    let miss = iso(f.to_world(0.002, 0.0, -0.006), f.rotation_about_y(0.0175));
    let r =
        run(ThrowCatchConfig::default(), Isometry3::from_parts(miss.translation, nalgebra::UnitQuaternion::identity()));
    let e = r.controller.throw_error().unwrap();
    assert!((e.translation - Vector3::new(-0.002, 0.0, 0.006)).norm() < 1e-9, "{}", e.translation);
    let turned = Isometry3::from_parts(nalgebra::Translation3::identity(), miss.rotation);
    // A rotation about the world y axis through the origin also moves the apex; compose it
    // about the apex instead.
    let apex_pose = r.controller.trajectory().unwrap().desired_apex();
    let about_apex = Isometry3::from_parts(
        nalgebra::Translation3::from(apex_pose.translation.vector),
        nalgebra::UnitQuaternion::identity(),
    );
    let r = run(ThrowCatchConfig::default(), about_apex * turned * about_apex.inverse());
    let e = r.controller.throw_error().unwrap();
    assert!((e.pitch + 0.0175).abs() < 1e-9 && e.translation.norm() < 1e-9, "{} {}", e.pitch, e.translation);
}

#[test]
fn reruns_are_bit_identical() {
    let a = run(ThrowCatchConfig::default(), Isometry3::identity());
    let b = run(ThrowCatchConfig::default(), Isometry3::identity());
    assert_eq!(a.controller.plan().samples(), b.controller.plan().samples());
    assert_eq!(a.controller.diagnostics(), b.controller.diagnostics());
}

#[test]
fn bad_measurements_fault_the_controller() {
    let chain = arm();
    let q0 = start_joints(&chain);
    let mut c = ThrowCatchController::new(chain, ThrowCatchConfig::default()).unwrap();
    let ok = at_rest(q0);
    c.reset(0, &ok).unwrap();
    c.update(0, TICK, &ok).unwrap();
    let late = c.update(0, TICK, &ok).unwrap_err();
    assert!(late.to_string().contains("update time must increase"), "{late}");
    let mut bad = ok;
    bad.qd[3] = f64::NAN;
    let e = c.update(PERIOD, TICK, &bad).unwrap_err();
    assert!(e.to_string().contains("qd[3]"), "{e}");
    assert_eq!(c.phase(), Phase::Fault);
    // Later ticks hold still, at rest, and stay faulted.
    let cmd = c.update(2 * PERIOD, TICK, &ok).unwrap();
    assert_eq!(cmd.phase, Phase::Fault);
    assert_eq!(cmd.reference.q, q0);
    assert_eq!(cmd.reference.qd, JointVector::zeros());
    let mut cam = ok;
    let mut pose = Isometry3::identity();
    pose.translation.vector.y = f64::INFINITY;
    cam.camera = Some(PoseEstimate { t_ns: 0, pose });
    // Faulted, it holds on the encoders alone: a bad frame no longer stops the hold.
    let held = c.update(3 * PERIOD, TICK, &cam).unwrap();
    assert_eq!((held.phase, held.reference.q), (Phase::Fault, q0));
    // A controller that is not faulted refuses the frame and faults.
    let mut fresh = ThrowCatchController::new(arm(), ThrowCatchConfig::default()).unwrap();
    fresh.reset(0, &ok).unwrap();
    let e = fresh.update(PERIOD, TICK, &cam).unwrap_err();
    assert!(e.to_string().contains("camera.y"), "{e}");
    assert_eq!(fresh.phase(), Phase::Fault);
}

#[test]
fn a_plan_the_arm_cannot_make_faults_before_moving() {
    let chain = arm();
    let q0 = start_joints(&chain);
    let config = ThrowCatchConfig { vertical_speed: 4.0, start_frames: 1, ..ThrowCatchConfig::default() };
    let (p, r) = chain.forward_kinematics(&q0).unwrap();
    let frame = PoseEstimate { t_ns: 200 * PERIOD, pose: iso(p, unit(&r)) };
    let mut c1 = ThrowCatchController::new(chain, config).unwrap();
    c1.reset(0, &at_rest(q0)).unwrap();
    let mut err = None;
    for k in 0..400 {
        let m = ThrowCatchMeasurements { q: q0, qd: JointVector::zeros(), camera: Some(frame) };
        match c1.update(k * PERIOD, TICK, &m) {
            Ok(cmd) => assert_eq!(cmd.reference.q, q0, "the arm must not move"),
            Err(e) => {
                err = Some(e);
                break;
            }
        }
    }
    let err = err.expect("a 4 m/s throw is beyond the ViperX");
    assert!(matches!(err, ThrowCatchError::TorqueInfeasible { .. } | ThrowCatchError::SpeedInfeasible { .. }), "{err}");
    assert_eq!(c1.phase(), Phase::Fault);
}

#[test]
fn bad_configs_are_refused_by_name() {
    let chain = arm();
    let base = ThrowCatchConfig::default();
    for (config, name) in [
        (ThrowCatchConfig { vertical_speed: -1.0, ..base }, "vertical_speed"),
        (ThrowCatchConfig { close_lead: 0.2, ..base }, "close_lead"),
        (ThrowCatchConfig { grip_open: 0.01, ..base }, "grip_open"),
        (ThrowCatchConfig { torque_margin: 1.5, ..base }, "torque_margin"),
        (ThrowCatchConfig { start_frames: 0, ..base }, "start_frames"),
        (ThrowCatchConfig { residual: ThrowResidual { x: 0.0, z: 0.0, pitch: 1.0 }, ..base }, "residual.pitch"),
        (ThrowCatchConfig { grasp_change: GraspChange { dx: 0.2, dz: 0.0, pitch: 0.0 }, ..base }, "grasp_change.dx"),
    ] {
        let e = ThrowCatchController::new(chain, config).unwrap_err();
        assert!(e.to_string().contains(name), "{name}: {e}");
    }
}
