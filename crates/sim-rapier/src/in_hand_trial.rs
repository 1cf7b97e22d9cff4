//! One in-hand regrasp trial in pure Rust: the in-hand controller through
//! [`ControllerTask`], the rapier plant, and rtloop on its simulated clock, as the Python
//! experiment's lockstep driver runs it on MuJoCo:
//!
//! * `camera` at `camera.fps` (first at equal instants): a frame of the cube's true pose
//!   through the camera model, visible `camera.latency_ns` later;
//! * `control` at 1 kHz: encoder readings and the newest visible estimate go to the
//!   controller; its torques are held on the motors until the next tick;
//! * between instants the loop advances the physics (whole 0.1 ms substeps).
//!
//! Loop time 0 is the start of grasping; the record's time counts from the start of
//! rotating (`grasp_duration_ns` later), as the paper's figures do. The controller sees
//! only the sensors; the judge reads only ground truth.
//!
//! The three share the scene through an `Rc<RefCell<..>>`: the loop calls them one after
//! another, and each borrow is checked (`try_borrow_mut`) and ends inside its call.

use std::cell::RefCell;
use std::rc::Rc;

use nalgebra::Vector2;
use regrasp_control::strategies::inhand::{InHandCommand, InHandConfig, InHandController, InHandMeasurements, Phase};
use regrasp_control::{ControlError, ControllerTask, HardwareIo};
use regrasp_rtloop::{Loop, LoopConfig, Period, Plant, Rate, RtloopError, SimClock, Task, TaskOutcome, TaskSpec};

use crate::encoders::Encoders;
use crate::error::{Result, SimError};
use crate::in_hand_judge::{InHandVerdict, JudgeRules, TruthSample, judge};
use crate::in_hand_plant::InHandPlant;
use crate::normal_deviates::NormalDeviates;
use crate::parameters::{ContactParameters, Cube, HandParameters};
use crate::planar_camera::{CameraParameters, PlanarCamera};

/// The fault code of a plant or scene failure (the controller's is 1).
pub const SCENE_FAULT_CODE: u32 = 2;
const CONTROL_PERIOD_NS: u64 = 1_000_000;

/// Per-trial randomness (the experiment's `RandomizationSpec` defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Randomization {
    /// Uniform +- on the cube's initial x and y (m): 0.001.
    pub position: f64,
    /// Uniform +- on its initial angle (deg): 1.
    pub angle_deg: f64,
    /// Uniform +- fraction on the table and tip frictions: 0.2.
    pub friction_spread: f64,
}

impl Default for Randomization {
    fn default() -> Self {
        Self { position: 0.001, angle_deg: 1.0, friction_spread: 0.2 }
    }
}

/// Everything one trial needs: a pure function of this (the seed included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InHandTrialSetup {
    pub cube: Cube,
    /// Initial x of the cube's CoG (m): one of the paper's Table 2 settings.
    pub cog_x: f64,
    /// Initial grasp x minus `cog_x` (m).
    pub grasp_offset: f64,
    /// Time after rotating starts (s): 0.4.
    pub duration_s: f64,
    pub hand: HandParameters,
    pub contact: ContactParameters,
    pub camera: CameraParameters,
    /// Encoder counts per turn: 65 536; count jitter (counts): 0.
    pub counts_per_rev: u32,
    pub noise_counts: f64,
    pub randomization: Randomization,
    pub judge: JudgeRules,
    pub controller: InHandConfig,
    pub seed: u64,
}

impl InHandTrialSetup {
    /// The experiment's defaults for `cube` at a setting (`cog_x`, `grasp_offset`): the
    /// controller as the Python experiment configures it (vision extrapolated over its
    /// age, the predicted catch trigger; the paper's gains and angles otherwise).
    pub fn experiment(cube: Cube, cog_x: f64, grasp_offset: f64, seed: u64) -> Self {
        let mut controller = InHandConfig::paper(cube.size);
        controller.extrapolate_vision = true;
        controller.catch_trigger = regrasp_control::strategies::inhand::CatchTrigger::Predicted;
        Self {
            cube,
            cog_x,
            grasp_offset,
            duration_s: 0.4,
            hand: HandParameters::default(),
            contact: ContactParameters::default(),
            camera: CameraParameters::default(),
            counts_per_rev: 65_536,
            noise_counts: 0.0,
            randomization: Randomization::default(),
            judge: JudgeRules::default(),
            controller,
            seed,
        }
    }
}

/// What one trial gives: the verdict, the ground truth at each control tick, the
/// controller's phase starts and the loop's figures.
#[derive(Debug, Clone)]
pub struct InHandTrialOutcome {
    pub verdict: InHandVerdict,
    pub series: Vec<TruthSample>,
    /// Start (ns of loop time, -1: never) of each phase, by `Phase as usize`.
    pub phase_start_ns: [i64; 6],
    /// Simulated time (s) of the run.
    pub simulated_s: f64,
    /// The controller error that stopped the loop, if one did.
    pub controller_error: Option<ControlError>,
    /// The initial pose of the cube (x, y, theta) and the frictions drawn.
    pub initial: (f64, f64, f64),
    pub table_friction: f64,
    pub tip_friction: f64,
}

struct Scene {
    plant: InHandPlant,
    camera: PlanarCamera,
    encoders: Encoders,
    series: Vec<TruthSample>,
    grasp_ns: i64,
    theta: f64,
    error: Option<SimError>,
}

impl Scene {
    /// The ground truth now, the yaw unwrapped from the previous sample.
    fn record(&mut self, t_ns: i64, phase: Phase) {
        let pose = self.plant.cube_pose();
        let v = self.plant.cube_velocity();
        let step =
            (pose.yaw - self.theta + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU) - core::f64::consts::PI;
        self.theta += step;
        let [force_left, force_right] = self.plant.finger_forces();
        let q = self.plant.joint_positions();
        let tip_contacts = self.plant.tip_contact_points().map(|p| p.map(|p| [p[0], p[1]]));
        if self.series.len() < self.series.capacity() {
            self.series.push(TruthSample {
                t: (t_ns - self.grasp_ns) as f64 * 1e-9,
                x: pose.x,
                y: pose.y,
                z: pose.z,
                theta: self.theta,
                omega: v[5],
                speed: v[0].hypot(v[1]),
                phase: phase as u8,
                force_left,
                force_right,
                q: [q[0], q[1], q[2], q[3]],
                tip_contacts,
            });
        }
    }
}

type Shared = Rc<RefCell<Scene>>;

fn scene_fault() -> TaskOutcome {
    TaskOutcome::Fault(RtloopError::TaskFailed { code: SCENE_FAULT_CODE })
}

/// The physics between the loop's instants.
struct Physics(Shared);
impl Plant for Physics {
    fn advance(&mut self, _from_ns: u64, to_ns: u64) -> TaskOutcome {
        let Ok(mut scene) = self.0.try_borrow_mut() else { return scene_fault() };
        match scene.plant.advance(to_ns.min(i64::MAX as u64) as i64) {
            Ok(()) => TaskOutcome::Continue,
            Err(e) => {
                scene.error = Some(e);
                scene_fault()
            }
        }
    }
}

/// The camera task: exposes a frame of the true pose.
struct Camera(Shared);
impl Task for Camera {
    fn run(&mut self, t_ns: u64, _period: Period) -> TaskOutcome {
        let Ok(mut scene) = self.0.try_borrow_mut() else { return scene_fault() };
        let pose = scene.plant.cube_pose();
        scene.camera.expose(t_ns, pose.x, pose.y, pose.yaw);
        TaskOutcome::Continue
    }
}

/// The hand's drivers and sensors for the controller.
struct Hand(Shared);
impl HardwareIo for Hand {
    type Measurements = InHandMeasurements;
    type Command = InHandCommand;
    fn read(&mut self, t_ns: i64) -> InHandMeasurements {
        let Ok(mut scene) = self.0.try_borrow_mut() else {
            // Not finite: the controller refuses it and the loop makes a safe stop.
            return InHandMeasurements { joints: nalgebra::Vector4::repeat(f64::NAN), camera: None };
        };
        let q = scene.plant.joint_positions();
        let joints = scene.encoders.read(&q);
        let camera = scene.camera.latest(t_ns.max(0) as u64);
        InHandMeasurements { joints, camera }
    }
    fn write(&mut self, command: &InHandCommand) {
        let Ok(mut scene) = self.0.try_borrow_mut() else { return };
        if let Err(e) = scene.plant.set_torque(&command.torque) {
            scene.error = Some(e);
        }
        let t = scene.plant.t_ns();
        scene.record(t, command.phase);
    }
    fn safe_stop(&mut self) {
        if let Ok(mut scene) = self.0.try_borrow_mut() {
            let _ = scene.plant.set_torque(&nalgebra::Vector4::zeros());
        }
    }
}

/// Runs one trial and judges it.
pub fn run_trial(setup: &InHandTrialSetup) -> Result<InHandTrialOutcome> {
    // Three streams from the seed: the plant's draws, the camera's, the encoders'.
    let mut streams = NormalDeviates::new(setup.seed);
    let mut draw_seed = || (streams.uniform_in(0.0, 1.0) * (1u64 << 53) as f64) as u64;
    let (plant_seed, camera_seed, encoder_seed) = (draw_seed(), draw_seed(), draw_seed());
    let mut draws = NormalDeviates::new(plant_seed);
    let r = setup.randomization;
    let mut spread = || 1.0 + draws.uniform_in(-r.friction_spread, r.friction_spread);
    let mut contact = setup.contact;
    contact.table_friction *= spread();
    contact.tip_friction *= spread();
    let mut hand = setup.hand;
    hand.torque_limit = setup.controller.servo.torque_limit;
    let mut plant = InHandPlant::new(hand, contact, setup.cube)?;
    let x0 = setup.cog_x + draws.uniform_in(-r.position, r.position);
    let y0 = draws.uniform_in(-r.position, r.position);
    let th0 = draws.uniform_in(-r.angle_deg, r.angle_deg).to_radians();
    plant.place(Vector2::new(x0, y0), th0, setup.cog_x + setup.grasp_offset, 0)?;

    let grasp_ns = setup.controller.grasp_duration_ns;
    let total_ns = grasp_ns + (setup.duration_s * 1e9).round() as i64;
    let ticks = (total_ns as u64 / CONTROL_PERIOD_NS + 1) as usize;
    let scene = Rc::new(RefCell::new(Scene {
        plant,
        camera: PlanarCamera::new(setup.camera, setup.cube.size, camera_seed)?,
        encoders: Encoders::new(setup.counts_per_rev, setup.noise_counts, encoder_seed)?,
        series: Vec::with_capacity(ticks),
        grasp_ns,
        theta: th0,
        error: None,
    }));
    let controller = InHandController::new(setup.controller)?;
    let mut control = ControllerTask::new(controller, Hand(scene.clone()));
    let mut camera = Camera(scene.clone());
    let mut physics = Physics(scene.clone());

    let loop_error = |e: RtloopError| SimError::Loop(e.to_string());
    let mut lp = Loop::new(LoopConfig::default()).map_err(loop_error)?;
    let camera_rate = Rate::from_hz(setup.camera.fps).map_err(loop_error)?;
    lp.add_task(TaskSpec::new("camera", camera_rate).order(0)).map_err(loop_error)?;
    let control_rate = Rate::from_period_ns(CONTROL_PERIOD_NS).map_err(loop_error)?;
    lp.add_task(TaskSpec::new("control", control_rate).order(1)).map_err(loop_error)?;
    // A safe stop ends the run early: the controller's or the scene's error says why.
    let _summary = lp.run(&mut SimClock::new(), total_ns as u64 + 1, &mut physics, &mut [&mut camera, &mut control]);

    let controller_error = control.error().cloned();
    let phase_start_ns = control.controller().diagnostics().phase_start_ns;
    drop(control);
    drop(camera);
    drop(physics);
    let scene = Rc::try_unwrap(scene).map_err(|_| SimError::Loop("the scene is still shared".into()))?.into_inner();
    if let Some(e) = scene.error {
        return Err(e);
    }
    let verdict = judge(&scene.series, setup.cube.size, &setup.judge);
    Ok(InHandTrialOutcome {
        verdict,
        simulated_s: total_ns as f64 * 1e-9,
        series: scene.series,
        phase_start_ns,
        controller_error,
        initial: (x0, y0, th0),
        table_friction: contact.table_friction,
        tip_friction: contact.tip_friction,
    })
}
