//! Any [`Controller`] as an [`rtloop::Task`](regrasp_rtloop::Task), in front of any
//! hardware (or a simulated plant) that implements [`HardwareIo`].
//!
//! Each run reads the measurements, starts the controller on the first run (its
//! [`reset`](Controller::reset) at that instant), computes the command with the loop's
//! time and [`Period`], and keeps it pending; the loop's [`Verdict`] decides whether it
//! is written (`Apply`) or the previous command stays on the hardware (`Hold`, an
//! overrun). A controller error (its [`Controller::Error`]) is a safe stop of the loop:
//! the hardware's [`safe_stop`](HardwareIo::safe_stop) runs, and the error is kept for
//! the caller.

use regrasp_rtloop::{Fault, Period, RtloopError, Task, TaskOutcome, Verdict};

use crate::controller::Controller;

/// The code of the [`RtloopError::TaskFailed`] a controller error turns into.
pub const CONTROLLER_ERROR_CODE: u32 = 1;

/// What a controller talks to: a robot's drivers and sensors, or a simulator's.
/// Nothing here may allocate, lock or block for long: it runs inside the tick.
pub trait HardwareIo {
    /// What [`read`](HardwareIo::read) returns: the controller's measurements.
    type Measurements;
    /// What [`write`](HardwareIo::write) takes: the controller's command.
    type Command;

    /// The measurements available at `t_ns` (the loop's clock).
    fn read(&mut self, t_ns: i64) -> Self::Measurements;

    /// Sends a command to the actuators.
    fn write(&mut self, command: &Self::Command);

    /// The loop made a safe stop: bring the actuators to rest.
    fn safe_stop(&mut self) {}
}

/// A controller and its hardware as one rtloop task.
pub struct ControllerTask<C: Controller, H> {
    controller: C,
    io: H,
    pending: Option<C::Command>,
    started: bool,
    error: Option<C::Error>,
    finished: Option<fn(C::Phase) -> bool>,
}

impl<C, H> ControllerTask<C, H>
where
    C: Controller,
    H: HardwareIo<Measurements = C::Measurements, Command = C::Command>,
{
    /// `controller` in front of `io`; the first run resets the controller.
    pub fn new(controller: C, io: H) -> Self {
        Self { controller, io, pending: None, started: false, error: None, finished: None }
    }

    /// Ends the loop (rtloop's `Finish`) once `done(phase)` holds after a run.
    pub fn finish_when(mut self, done: fn(C::Phase) -> bool) -> Self {
        self.finished = Some(done);
        self
    }

    pub fn controller(&self) -> &C {
        &self.controller
    }
    pub fn io(&self) -> &H {
        &self.io
    }
    pub fn io_mut(&mut self) -> &mut H {
        &mut self.io
    }
    /// The controller error that stopped the loop, if one did.
    pub fn error(&self) -> Option<&C::Error> {
        self.error.as_ref()
    }

    fn step(&mut self, t_ns: i64, period: Period) -> Result<C::Command, C::Error> {
        let m = self.io.read(t_ns);
        if !self.started {
            self.controller.reset(t_ns, &m)?;
            self.started = true;
        }
        self.controller.update(t_ns, period, &m)
    }
}

impl<C, H> Task for ControllerTask<C, H>
where
    C: Controller,
    H: HardwareIo<Measurements = C::Measurements, Command = C::Command>,
{
    fn run(&mut self, t_ns: u64, period: Period) -> TaskOutcome {
        // Loop time starts at 0; it passes i64::MAX ns only after 292 years.
        let t = t_ns.min(i64::MAX as u64) as i64;
        match self.step(t, period) {
            Ok(command) => {
                self.pending = Some(command);
                match self.finished {
                    Some(done) if done(self.controller.phase()) => TaskOutcome::Finish,
                    _ => TaskOutcome::Continue,
                }
            }
            Err(e) => {
                self.pending = None;
                self.error = Some(e);
                TaskOutcome::Fault(RtloopError::TaskFailed { code: CONTROLLER_ERROR_CODE })
            }
        }
    }

    fn complete(&mut self, verdict: Verdict) {
        if let (Verdict::Apply, Some(command)) = (verdict, self.pending.take()) {
            self.io.write(&command);
        }
    }

    fn safe_stop(&mut self, _fault: &Fault) {
        self.io.safe_stop();
    }
}
