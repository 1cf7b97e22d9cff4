//! MuJoCo stepped from Rust: the lockstep loop's plant without a Python call an instant.
//!
//! The caller hands the address of MuJoCo's `mj_step` and of a live `mjModel` and
//! `mjData` (the Python bindings expose them: `ctypes` for the function, `_address` for
//! the structs); [`MjStepper::advance`] steps `(to - from) / timestep` times, as the
//! plants' own `advance` does with `mujoco.mj_step(model, data, n)` (the same C function
//! on the same data: the same state, bit for bit), or, with [`StepRule::Absolute`], as
//! many steps as bring the count of steps since `t = 0` to `to / timestep` (a plant that
//! keeps its own count, so instants off the step grid lose no step). The host time spent stepping is
//! counted ([`MjStepper::physics_ns`]), never part of a result.
//!
//! [`RawView`] is one of MuJoCo's float arrays (`qpos`, `ctrl`, `sensordata`, ...) by
//! its address, read and written in place by a [`TickKernel`](crate::TickKernel).

use core::ffi::c_void;

use crate::error::{Result, RtloopError};
use crate::task::{Plant, TaskOutcome};
use crate::wall_clock::monotonic_ns;

/// MuJoCo's `void mj_step(const mjModel* m, mjData* d)`.
pub type MjStepFn = unsafe extern "C" fn(*const c_void, *mut c_void);

/// How many steps an advance makes (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepRule {
    /// `(to - from) / timestep` steps.
    Interval,
    /// Up to `to / timestep` steps since `t = 0`, `steps_done` made already.
    Absolute { steps_done: u64 },
}

/// A MuJoCo model and data, stepped at a fixed timestep (module docs).
#[derive(Debug)]
pub struct MjStepper {
    step: MjStepFn,
    model: *const c_void,
    data: *mut c_void,
    timestep_ns: u64,
    rule: StepRule,
    physics_ns: u64,
    t_ns: u64,
}

impl MjStepper {
    /// Steps `data` of `model` with `step`, `timestep_ns` (> 0) a step.
    ///
    /// # Safety
    /// `step` is MuJoCo's `mj_step`; `model` and `data` are a live `mjModel` and an
    /// `mjData` made for it, which outlive the stepper and which nothing else steps or
    /// frees while [`advance`](Plant::advance) runs.
    pub unsafe fn new(
        step: MjStepFn,
        model: *const c_void,
        data: *mut c_void,
        timestep_ns: u64,
        rule: StepRule,
    ) -> Result<Self> {
        crate::error::positive_ns("timestep_ns", timestep_ns)?;
        if model.is_null() || data.is_null() {
            return Err(RtloopError::InvalidValue { name: "model/data address", value: 0, requirement: "non-null" });
        }
        Ok(Self { step, model, data, timestep_ns, rule, physics_ns: 0, t_ns: 0 })
    }

    /// Host time spent in `mj_step` so far (ns).
    pub fn physics_ns(&self) -> u64 {
        self.physics_ns
    }

    /// The steps made since `t = 0` under [`StepRule::Absolute`] (None under `Interval`).
    pub fn steps_done(&self) -> Option<u64> {
        match self.rule {
            StepRule::Absolute { steps_done } => Some(steps_done),
            StepRule::Interval => None,
        }
    }

    /// The instant the plant was last advanced to (ns of loop time).
    pub fn t_ns(&self) -> u64 {
        self.t_ns
    }
}

impl Plant for MjStepper {
    fn advance(&mut self, from_ns: u64, to_ns: u64) -> TaskOutcome {
        let n = match &mut self.rule {
            StepRule::Interval => to_ns.saturating_sub(from_ns) / self.timestep_ns,
            StepRule::Absolute { steps_done } => {
                let n = (to_ns / self.timestep_ns).saturating_sub(*steps_done);
                *steps_done += n;
                n
            }
        };
        if n > 0 {
            let start = monotonic_ns();
            for _ in 0..n {
                // SAFETY: the contract of `new`.
                unsafe { (self.step)(self.model, self.data) };
            }
            self.physics_ns += monotonic_ns().saturating_sub(start);
        }
        self.t_ns = to_ns;
        TaskOutcome::Continue
    }
}

/// A contiguous float64 array by its address and length (module docs).
#[derive(Debug, Clone, Copy)]
pub struct RawView {
    ptr: *mut f64,
    len: usize,
}

impl RawView {
    /// The `len` floats at `ptr`.
    ///
    /// # Safety
    /// `ptr` points to `len` contiguous, aligned `f64` that stay allocated while the view
    /// is used, and that nothing else accesses while a kernel's tick reads or writes them.
    pub unsafe fn new(ptr: *mut f64, len: usize) -> Self {
        Self { ptr, len }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Element `i` (checked against the length when a kernel is built).
    #[inline]
    pub(crate) fn get(&self, i: usize) -> f64 {
        debug_assert!(i < self.len);
        // SAFETY: `i < len` (checked by the kernel's constructor) and the contract of `new`.
        unsafe { *self.ptr.add(i) }
    }

    #[inline]
    pub(crate) fn set(&self, i: usize, value: f64) {
        debug_assert!(i < self.len);
        // SAFETY: as `get`.
        unsafe { *self.ptr.add(i) = value }
    }
}
