//! A strategy's controller as the [`TickLaw`] of a native lockstep tick
//! ([`regrasp_rtloop::TickKernel`]): one generic law, [`ControllerLaw`], and per strategy
//! only how its measurements are made of the kernel's reading and camera sample and how
//! its command becomes floats ([`KernelIo`]).
//!
//! The law ticks the controller with the period of its calls ([`CallPeriod`]: what the
//! Python caller's `update` gives it), keeps each refusal (the controller's error, for
//! the caller after the run) and applies the trial's [`StopRule`].

use nalgebra::{Vector3, Vector4};
use regrasp_kinematics::serial_chain::JointVector;
use regrasp_rtloop::{CallPeriod, LawTick, Sample, TickLaw};

use crate::strategies::fourfinger::{FINGERS, FourFingerController, FourFingerError, FourFingerMeasurements, JOINTS};
use crate::strategies::inhand::{InHandController, InHandMeasurements, ObjectEstimate};
use crate::strategies::scoop::{Encoders, ScoopController, ScoopError};
use crate::strategies::spin::{DiskFrame, GaitingController, SpinController, SpinError, SpinMeasurements};
use crate::strategies::throwcatch::{PoseEstimate, ThrowCatchController, ThrowCatchError, ThrowCatchMeasurements};
use crate::{ControlError, Controller};

/// How a strategy's controller meets the kernel (module docs).
pub trait KernelIo: Controller {
    /// The measurements of a tick: the sensor bank's `reading`, the newest `camera` sample
    /// (an unusable sample is refused, as the Python binding's conversion refuses it).
    fn measurements(&self, reading: &[f64], camera: Option<Sample<'_>>) -> Result<Self::Measurements, Self::Error>;
    /// The command as the floats the kernel writes into the plant.
    fn command(&self, command: &Self::Command, out: &mut [f64]);
    /// The phase as its index in the phase list.
    fn phase_index(&self) -> u8;
    /// Before the first tick, at `t_ns` from `reading`: a controller that the trial
    /// resets there does so (the default: none).
    fn start(&mut self, t_ns: i64, reading: &[f64]) -> Result<bool, Self::Error> {
        let _ = (t_ns, reading);
        Ok(false)
    }
    /// The planned instant a [`StopRule::Planned`] ends the run after (ns), once known.
    fn planned_ns(&self) -> Option<i64> {
        None
    }
    /// The controller's own values of the record row (its reference, say).
    fn record(&self, out: &mut [f64]) {
        out.fill(f64::NAN);
    }
}

/// When a run ends, after a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopRule {
    /// Only at the loop's duration.
    Never,
    /// Once the controller has been in phase `phase` for `hold` s since it first entered it.
    PhaseHeld { phase: u8, hold: f64 },
    /// At `hold_ns` after the controller's planned instant (read at each change of
    /// phase), or `grace_ns` after the first refused tick, whichever comes first.
    Planned { hold_ns: i64, grace_ns: i64 },
    /// After the tick at or past `last_ns`: a run of a fixed number of ticks.
    LastTick { last_ns: u64 },
    /// After the first tick in phase `first` or a later one (the final phases), or at the
    /// tick at `last_ns`, whichever comes first.
    FinalPhase { first: u8, last_ns: i64 },
}

/// What a law keeps across a run: its stop rule's state and the refused ticks.
#[derive(Debug)]
pub struct LawState<E> {
    rule: StopRule,
    since: Option<f64>,
    stop_at_ns: i64,
    phase_seen: Option<u8>,
    refused_now: bool,
    started: bool,
    refusals: Vec<(i64, E)>,
}

impl<E> LawState<E> {
    /// Room for `capacity` refusals (a run's ticks: a refusal a tick at most), allocated now.
    pub fn new(rule: StopRule, capacity: usize) -> Self {
        Self {
            rule,
            since: None,
            stop_at_ns: i64::MAX,
            phase_seen: None,
            refused_now: false,
            started: false,
            refusals: Vec::with_capacity(capacity),
        }
    }

    fn refuse(&mut self, t_ns: i64, e: E) {
        // Within the capacity given (a refusal a tick), this never allocates.
        if self.refusals.len() < self.refusals.capacity() {
            self.refusals.push((t_ns, e));
        }
        self.refused_now = true;
    }

    /// `(t_ns, error)` of every refused tick, in order.
    pub fn refusals(&self) -> &[(i64, E)] {
        &self.refusals
    }
}

/// A controller, the period of its calls and its law's state, as one tick law.
pub struct ControllerLaw<'a, C: Controller> {
    pub controller: &'a mut C,
    pub period: &'a mut CallPeriod,
    pub state: &'a mut LawState<C::Error>,
}

impl<C: KernelIo> TickLaw for ControllerLaw<'_, C> {
    fn tick(&mut self, t_ns: i64, reading: &[f64], camera: Option<Sample<'_>>, command: &mut [f64]) -> LawTick {
        self.state.refused_now = false;
        if !self.state.started {
            self.state.started = true;
            match self.controller.start(t_ns, reading) {
                Ok(true) => self.period.restart(),
                Ok(false) => {}
                Err(e) => {
                    self.state.refuse(t_ns, e);
                    return LawTick::Failed;
                }
            }
        }
        let result = self
            .controller
            .measurements(reading, camera)
            .and_then(|m| self.controller.update(t_ns, self.period.next(t_ns), &m));
        match result {
            Ok(out) => {
                self.controller.command(&out, command);
                LawTick::Computed
            }
            Err(e) => {
                self.state.refuse(t_ns, e);
                LawTick::Refused
            }
        }
    }

    fn phase_index(&self) -> u8 {
        self.controller.phase_index()
    }

    fn finished(&mut self, t_ns: u64, t: f64) -> bool {
        let phase = self.controller.phase_index();
        match self.state.rule {
            StopRule::Never => false,
            StopRule::PhaseHeld { phase: held, hold } => {
                if phase != held {
                    return false;
                }
                let since = *self.state.since.get_or_insert(t);
                t - since >= hold
            }
            StopRule::Planned { hold_ns, grace_ns } => {
                let t_ns = t_ns.min(i64::MAX as u64) as i64;
                let s = &mut *self.state;
                if s.refused_now {
                    s.stop_at_ns = s.stop_at_ns.min(t_ns.saturating_add(grace_ns));
                }
                if s.phase_seen != Some(phase) {
                    s.phase_seen = Some(phase);
                    if let Some(planned) = self.controller.planned_ns() {
                        s.stop_at_ns = s.stop_at_ns.min(planned.saturating_add(hold_ns));
                    }
                }
                t_ns >= s.stop_at_ns
            }
            StopRule::LastTick { last_ns } => t_ns >= last_ns,
            StopRule::FinalPhase { first, last_ns } => phase >= first || signed(t_ns) >= last_ns,
        }
    }

    fn record(&self, out: &mut [f64]) {
        self.controller.record(out);
    }
}

fn signed(t_ns: u64) -> i64 {
    t_ns.min(i64::MAX as u64) as i64
}

/// The spin's: four encoder angles, the camera's disk angle; four torques.
fn spin_measurements(reading: &[f64], camera: Option<Sample<'_>>) -> Result<SpinMeasurements, SpinError> {
    Ok(SpinMeasurements {
        joints: Vector4::from_column_slice(&reading[..4]),
        camera: camera.map(|s| DiskFrame { t_ns: signed(s.t_sample_ns), angle: s.values[0] }),
    })
}

impl KernelIo for SpinController {
    fn measurements(&self, reading: &[f64], camera: Option<Sample<'_>>) -> Result<SpinMeasurements, SpinError> {
        spin_measurements(reading, camera)
    }
    fn command(&self, command: &Self::Command, out: &mut [f64]) {
        out.copy_from_slice(command.torque.as_slice());
    }
    fn phase_index(&self) -> u8 {
        Controller::phase(self) as u8
    }
}

impl KernelIo for GaitingController {
    fn measurements(&self, reading: &[f64], camera: Option<Sample<'_>>) -> Result<SpinMeasurements, SpinError> {
        spin_measurements(reading, camera)
    }
    fn command(&self, command: &Self::Command, out: &mut [f64]) {
        out.copy_from_slice(command.torque.as_slice());
    }
    fn phase_index(&self) -> u8 {
        Controller::phase(self) as u8
    }
}

/// The throw's: the arm's encoder angles then velocities, the camera's pose (position,
/// quaternion w x y z); the motor torques then the jaw target; reset at the first tick
/// from the angles; its reference angles recorded; the run ends after the planned apex.
impl KernelIo for ThrowCatchController {
    fn measurements(
        &self,
        reading: &[f64],
        camera: Option<Sample<'_>>,
    ) -> Result<ThrowCatchMeasurements, ThrowCatchError> {
        let n = self.model().dof();
        let camera = camera
            .map(|s| {
                let v = s.values;
                PoseEstimate::new(
                    signed(s.t_sample_ns),
                    &Vector3::new(v[0], v[1], v[2]),
                    &Vector4::new(v[3], v[4], v[5], v[6]),
                )
            })
            .transpose()?;
        Ok(ThrowCatchMeasurements { q: joints(&reading[..n]), qd: joints(&reading[n..2 * n]), camera })
    }
    fn command(&self, command: &Self::Command, out: &mut [f64]) {
        let n = self.model().dof();
        out[..n].copy_from_slice(&command.torque.as_slice()[..n]);
        out[n] = command.gripper;
    }
    fn phase_index(&self) -> u8 {
        Controller::phase(self) as u8
    }
    fn start(&mut self, t_ns: i64, reading: &[f64]) -> Result<bool, ThrowCatchError> {
        let n = self.model().dof();
        let m = ThrowCatchMeasurements { q: joints(&reading[..n]), qd: JointVector::zeros(), camera: None };
        Controller::reset(self, t_ns, &m)?;
        Ok(true)
    }
    fn planned_ns(&self) -> Option<i64> {
        let apex = self.diagnostics().apex_ns;
        (apex >= 0).then_some(apex)
    }
    fn record(&self, out: &mut [f64]) {
        let n = out.len().min(self.model().dof());
        out[..n].copy_from_slice(&self.reference().q.as_slice()[..n]);
    }
}

/// `values` zero-padded to a [`JointVector`].
fn joints(values: &[f64]) -> JointVector {
    let mut out = JointVector::zeros();
    out.as_mut_slice()[..values.len()].copy_from_slice(values);
    out
}

/// The four-finger's: the 13 encoder angles then the four fingertip sensors' forces (12,
/// thumb first); the 13 joint torques; its grasping parameters recorded (reference then
/// measured, 12; NaN before its first tick).
impl KernelIo for FourFingerController {
    fn measurements(
        &self,
        reading: &[f64],
        _camera: Option<Sample<'_>>,
    ) -> Result<FourFingerMeasurements, FourFingerError> {
        let mut m = FourFingerMeasurements { joints: [0.0; JOINTS], tip_forces: [[0.0; 3]; FINGERS] };
        m.joints.copy_from_slice(&reading[..JOINTS]);
        for (f, row) in m.tip_forces.iter_mut().enumerate() {
            row.copy_from_slice(&reading[JOINTS + 3 * f..JOINTS + 3 * f + 3]);
        }
        Ok(m)
    }
    fn command(&self, command: &Self::Command, out: &mut [f64]) {
        out.copy_from_slice(command.torque.as_slice());
    }
    fn phase_index(&self) -> u8 {
        Controller::phase(self) as u8
    }
    fn record(&self, out: &mut [f64]) {
        let mut values = [f64::NAN; 12];
        if let Some(c) = self.last() {
            for (i, row) in c.reference.iter().chain(c.measured.iter()).enumerate() {
                values[3 * i..3 * i + 3].copy_from_slice(row.as_slice());
            }
        }
        let n = out.len().min(values.len());
        out[..n].copy_from_slice(&values[..n]);
    }
}

/// The in-hand's: four encoder angles, the camera's planar estimate (x, y, theta; a
/// shorter sample is refused); four torques; reset at the first tick from the angles; its
/// belief of the cube's angle recorded.
impl KernelIo for InHandController {
    fn measurements(&self, reading: &[f64], camera: Option<Sample<'_>>) -> Result<InHandMeasurements, ControlError> {
        let camera = camera
            .map(|s| match *s.values {
                [x, y, theta, ..] => Ok(ObjectEstimate { t_ns: signed(s.t_sample_ns), x, y, theta }),
                _ => Err(ControlError::WrongLength { name: "camera sample", expected: 3, got: s.values.len() }),
            })
            .transpose()?;
        Ok(InHandMeasurements { joints: Vector4::from_column_slice(&reading[..4]), camera })
    }
    fn command(&self, command: &Self::Command, out: &mut [f64]) {
        out.copy_from_slice(command.torque.as_slice());
    }
    fn phase_index(&self) -> u8 {
        Controller::phase(self) as u8
    }
    fn start(&mut self, t_ns: i64, reading: &[f64]) -> Result<bool, ControlError> {
        let m = InHandMeasurements { joints: Vector4::from_column_slice(&reading[..4]), camera: None };
        Controller::reset(self, t_ns, &m)?;
        Ok(true)
    }
    fn record(&self, out: &mut [f64]) {
        out.fill(f64::NAN);
        if let Some(first) = out.first_mut() {
            *first = self.theta_obj();
        }
    }
}

/// The scoop's: four motor encoder angles; four torques, then the arm's reference position
/// and velocity (the slide's servo acts on them in the plant's own step).
impl KernelIo for ScoopController {
    fn measurements(&self, reading: &[f64], _camera: Option<Sample<'_>>) -> Result<Encoders, ScoopError> {
        Ok(Encoders::from_column_slice(&reading[..4]))
    }
    fn command(&self, command: &Self::Command, out: &mut [f64]) {
        out[..4].copy_from_slice(command.torque.as_slice());
        out[4] = command.arm.position;
        out[5] = command.arm.velocity;
    }
    fn phase_index(&self) -> u8 {
        Controller::phase(self) as u8
    }
}
