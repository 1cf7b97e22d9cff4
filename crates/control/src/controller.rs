//! The one interface every strategy's controller implements, after ros2_control's
//! `update(time, period)`: construct from a validated config, [`reset`](Controller::reset)
//! at the start of a run, then [`update`](Controller::update) once per tick.
//!
//! Time is integer nanoseconds of the loop's clock at every call, so a controller runs
//! unchanged in lockstep with a simulator, on the wall clock in front of hardware, or
//! from Python. [`ControllerTask`](crate::ControllerTask) runs any `Controller` as an
//! [`rtloop::Task`](regrasp_rtloop::Task).

use regrasp_rtloop::Period;

use crate::error::StrategyError;

/// A strategy's controller: a phase machine over the control laws.
///
/// Implementations allocate nothing, lock nothing, do no I/O and never panic inside
/// [`update`](Controller::update); every failure is a [`Controller::Error`] naming the
/// quantity and its value. A controller sees only what the real robot would: the
/// measurements it is handed.
pub trait Controller {
    /// The validated configuration it was built from.
    type Config;
    /// What the controller reads each tick (encoders, camera estimates, ...).
    type Measurements;
    /// What it commands each tick (torques, references, the phase, ...).
    type Command;
    /// Where its phase machine is.
    type Phase: Copy + Eq + core::fmt::Debug;
    /// Why it could not start or compute a command: the strategy's own error, in its
    /// folder (it wraps [`ControlError`](crate::ControlError) where the strategy runs the
    /// shared laws and checks, or is that type where the strategy has no failure of its
    /// own). Its [`kind`](StrategyError::kind) sorts it for the caller.
    type Error: StrategyError;

    /// The configuration in force.
    fn config(&self) -> &Self::Config;

    /// Starts a run at `t_ns` from the measurements `m` (the robot at rest, holding the
    /// object): the phase machine returns to its first phase. A controller that was never
    /// reset starts at its first [`update`](Controller::update), as if reset there with
    /// that tick's measurements.
    fn reset(&mut self, t_ns: i64, m: &Self::Measurements) -> Result<(), Self::Error>;

    /// One tick at `t_ns` with this tick's measurements.
    ///
    /// `period` is the scheduled interval since the previous executed run of this
    /// controller (rtloop's [`Period`]: `elapsed_ns` is the `dt` to integrate over,
    /// `nominal_ns` the schedule's, `measured_ns` the clock's). `t_ns` must increase from
    /// tick to tick; a strategy that integrates may also measure `dt` from `t_ns` itself,
    /// which gives the same value in a loop and works for callers without a loop.
    fn update(&mut self, t_ns: i64, period: Period, m: &Self::Measurements) -> Result<Self::Command, Self::Error>;

    /// The current phase.
    fn phase(&self) -> Self::Phase;
}
