//! `TickKernel` and `MjStepper` for Python (`regrasp_rtloop::TickKernel`, `MjStepper`):
//! a lockstep trial's native control tick and its MuJoCo plant, which `RtLoop.run` runs
//! without calling Python (a kernel as a task's callback, a stepper as the plant).
//! Conversion only: the tick is the crate's, the controller's side `regrasp_control::tick_laws`.

use std::ffi::c_void;

use numpy::{PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use regrasp_control::strategies::fourfinger::{FINGERS, FourFingerError, JOINTS};
use regrasp_control::strategies::scoop::ScoopError;
use regrasp_control::strategies::spin::SpinError;
use regrasp_control::strategies::throwcatch::ThrowCatchError;
use regrasp_control::tick_laws::{ControllerLaw, KernelIo, LawState, StopRule};
use regrasp_control::{ControlError, StrategyError};
use regrasp_rtloop::{
    CallPeriod, ExtraBank, Gather, KernelOptions, KernelSpec, MjStepFn, MjStepper, Period, Plant, RawView, RefusalHold,
    RtloopError, StepRule, Task, TaskOutcome, TickKernel, Verdict,
};

use crate::convert::{Int, Obj, choice};
use crate::detached::detached;
use crate::errors::{loop_result, pyerr};
use crate::fourfinger::PyFourFingerController;
use crate::inhand::PyInHandController;
use crate::scoop::PyScoopController;
use crate::sensor_channels::{PyDelayLine, PySensorBank};
use crate::spin::{PyGaitingController, PySpinController};
use crate::throwcatch::PyThrowCatchController;

/// MuJoCo's `mjModel`/`mjData` address, from the Python bindings' `_address`.
fn address(name: &str, obj: &Obj<'_>) -> PyResult<usize> {
    obj.getattr("_address")
        .and_then(|a| a.extract::<usize>())
        .map_err(|e| PyTypeError::new_err(format!("{name} must be a mujoco struct with an _address: {e}")))
}

/// MuJoCo stepped natively: `mj_step` (the function's address), `model`, `data`,
/// `timestep_ns` a step; `steps_done` given: steps counted from `t = 0` (rtloop's
/// `StepRule::Absolute`), else `(to - from) / timestep` an advance. The loop's plant
/// when given as `RtLoop.run`'s `plant`.
#[pyclass(name = "MjStepper", module = "regrasp._native", unsendable)]
pub struct PyMjStepper {
    pub(crate) inner: MjStepper,
    _keep: (Py<PyAny>, Py<PyAny>),
}

#[pymethods]
impl PyMjStepper {
    #[new]
    #[pyo3(signature = (mj_step, model, data, timestep_ns, *, steps_done = None))]
    fn new(
        mj_step: usize,
        model: &Obj<'_>,
        data: &Obj<'_>,
        timestep_ns: Int<u64>,
        steps_done: Option<Int<u64>>,
    ) -> PyResult<Self> {
        if mj_step == 0 {
            return Err(PyValueError::new_err("mj_step must be the address of MuJoCo's mj_step, got 0"));
        }
        let (m, d) = (address("model", model)?, address("data", data)?);
        // SAFETY: the caller gives MuJoCo's mj_step (regrasp.experiments.lockstep takes it
        // from the library the mujoco module loaded); model and data are kept alive here.
        let step: MjStepFn = unsafe { std::mem::transmute::<usize, MjStepFn>(mj_step) };
        let rule = steps_done.map_or(StepRule::Interval, |Int(steps_done)| StepRule::Absolute { steps_done });
        let inner =
            loop_result(unsafe { MjStepper::new(step, m as *const c_void, d as *mut c_void, timestep_ns.0, rule) })?;
        Ok(Self { inner, _keep: (model.clone().unbind(), data.clone().unbind()) })
    }
    /// Host time spent stepping so far (ns).
    #[getter]
    fn physics_ns(&self) -> u64 {
        self.inner.physics_ns()
    }
    /// Steps made since `t = 0` (None without `steps_done`).
    #[getter]
    fn steps_done(&self) -> Option<u64> {
        self.inner.steps_done()
    }
    /// The instant last advanced to (ns).
    #[getter]
    fn t_ns(&self) -> u64 {
        self.inner.t_ns()
    }
}

impl PyMjStepper {
    /// The plant's advance, MuJoCo stepping with the GIL released (`crate::detached`).
    pub(crate) fn advance_detached(&mut self, py: Python<'_>, from_ns: u64, to_ns: u64) -> TaskOutcome {
        detached(py, &mut self.inner, move |stepper| stepper.advance(from_ns, to_ns))
    }
}

enum Law {
    Spin(Py<PySpinController>, LawState<SpinError>),
    Gaiting(Py<PyGaitingController>, LawState<SpinError>),
    ThrowCatch(Py<PyThrowCatchController>, LawState<ThrowCatchError>),
    FourFinger(Py<PyFourFingerController>, LawState<FourFingerError>),
    InHand(Py<PyInHandController>, LawState<ControlError>),
    Scoop(Py<PyScoopController>, LawState<ScoopError>),
}

/// A trial's native control tick (see `regrasp_rtloop::TickKernel`): `views` (contiguous
/// float64 arrays, MuJoCo's), `sensed`/`command`/`recorded` as (view, index) pairs, the
/// sensor `bank` (an encoder's, copied), `noise` (ticks, width) pre-drawn or None,
/// `delay_ticks` of the command line, `capacity` rows, `controller` (a spin, gaiting,
/// throw-catch, in-hand or scoop controller), its stop rule (`hold_phase` held
/// `hold_time` s, or `planned_hold_ns` after its planned apex, `refusal_grace_ns` after a
/// refusal, or the first tick in `final_phase` or later, at the latest at `last_tick_ns`), the
/// `camera` delay line (`camera_width` values), the controller's own `extra_width`
/// values a row, what a refused tick keeps (`refusal`: "last" command or what the
/// "plant" holds; before the first command, `initial_command` or zero). A four-finger
/// controller reads the encoders' bank then one of `banks` (each `(bank, sensed, noise)`:
/// sensor banks read after the first, their readings after its); `command_gain` scales what
/// the plant gets (not the record). `last_tick_ns` ends the run after the tick at that
/// instant; with `final_phase`, at the first tick in that phase or a later one, at the
/// latest there.
#[pyclass(name = "TickKernel", module = "regrasp._native", unsendable)]
pub struct PyTickKernel {
    inner: TickKernel,
    law: Law,
    camera: Option<Py<PyDelayLine>>,
    _views: Vec<Py<PyAny>>,
}

/// (view, index) pairs, each an integer refused by name when negative or too large.
type Pairs = Vec<(Int<usize>, Int<usize>)>;

fn gathers(pairs: Pairs) -> Vec<Gather> {
    pairs.into_iter().map(|(view, index)| Gather { view: view.0, index: index.0 }).collect()
}

fn raw_view(i: usize, obj: &Obj<'_>) -> PyResult<RawView> {
    let a = obj
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| PyTypeError::new_err(format!("views[{i}] must be a float64 numpy array")))?;
    if !a.is_c_contiguous() {
        return Err(PyValueError::new_err(format!("views[{i}] must be C-contiguous")));
    }
    // SAFETY: the array is kept alive by the kernel (`_views`); its data is contiguous.
    Ok(unsafe { RawView::new(a.data(), a.len()) })
}

fn law_of(controller: &Obj<'_>, rule: StopRule, capacity: usize, reading_width: usize) -> PyResult<Law> {
    if let Ok(c) = controller.cast::<PySpinController>() {
        return Ok(Law::Spin(c.clone().unbind(), LawState::new(rule, capacity)));
    }
    if let Ok(c) = controller.cast::<PyGaitingController>() {
        return Ok(Law::Gaiting(c.clone().unbind(), LawState::new(rule, capacity)));
    }
    if let Ok(c) = controller.cast::<PyThrowCatchController>() {
        return Ok(Law::ThrowCatch(c.clone().unbind(), LawState::new(rule, capacity)));
    }
    if let Ok(c) = controller.cast::<PyFourFingerController>() {
        if reading_width != FOUR_FINGER_READING {
            return Err(PyValueError::new_err(format!(
                "a FourFingerController reads {FOUR_FINGER_READING} values a tick (13 joints, 12 forces), \
                 the banks give {reading_width}"
            )));
        }
        return Ok(Law::FourFinger(c.clone().unbind(), LawState::new(rule, capacity)));
    }
    if let Ok(c) = controller.cast::<PyInHandController>() {
        return Ok(Law::InHand(c.clone().unbind(), LawState::new(rule, capacity)));
    }
    if let Ok(c) = controller.cast::<PyScoopController>() {
        return Ok(Law::Scoop(c.clone().unbind(), LawState::new(rule, capacity)));
    }
    Err(PyTypeError::new_err(
        "controller must be a SpinController, a GaitingController, a ThrowCatchController, a FourFingerController, \
         an InHandController or a ScoopController",
    ))
}

/// The four-finger controller's reading: its encoders then its fingertip forces.
const FOUR_FINGER_READING: usize = JOINTS + 3 * FINGERS;

/// An extra sensor bank as Python gives it: `(bank, sensed, noise)`.
type BankArgs<'py> = (PyRef<'py, PySensorBank>, Pairs, Option<Bound<'py, PyArray2<f64>>>);

/// Extra banks from `(bank, sensed, noise)` triples.
fn extra_banks(banks: Vec<BankArgs<'_>>) -> PyResult<Vec<ExtraBank>> {
    banks
        .into_iter()
        .enumerate()
        .map(|(i, (bank, sensed, noise))| {
            let noise = noise
                .map(|n| n.to_vec())
                .transpose()
                .map_err(|e| PyValueError::new_err(format!("banks[{i}] noise: {e}")))?;
            Ok(ExtraBank { sensed: gathers(sensed), bank: bank.inner.clone(), noise: noise.unwrap_or_default() })
        })
        .collect()
}

#[pymethods]
impl PyTickKernel {
    #[new]
    #[pyo3(signature = (
        views, sensed, bank, noise, command, delay_ticks, recorded, camera_width, capacity, controller,
        *, hold_phase = None, hold_time = 0.0, planned_hold_ns = None, refusal_grace_ns = 0, camera = None,
        extra_width = Int(0), refusal = "last", banks = Vec::new(), command_gain = 1.0, final_phase = None,
        last_tick_ns = None, initial_command = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        views: Vec<Bound<'_, PyAny>>,
        sensed: Pairs,
        bank: PyRef<'_, PySensorBank>,
        noise: Option<Bound<'_, PyArray2<f64>>>,
        command: Pairs,
        delay_ticks: Int<usize>,
        recorded: Pairs,
        camera_width: Int<usize>,
        capacity: Int<usize>,
        controller: &Obj<'_>,
        hold_phase: Option<u8>,
        hold_time: f64,
        planned_hold_ns: Option<i64>,
        refusal_grace_ns: i64,
        camera: Option<Py<PyDelayLine>>,
        extra_width: Int<usize>,
        refusal: &str,
        banks: Vec<BankArgs<'_>>,
        command_gain: f64,
        final_phase: Option<u8>,
        last_tick_ns: Option<Int<u64>>,
        initial_command: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let refusal = choice("refusal", refusal, &[("last", RefusalHold::Last), ("plant", RefusalHold::Plant)])?;
        let raw = views.iter().enumerate().map(|(i, v)| raw_view(i, v)).collect::<PyResult<Vec<_>>>()?;
        let noise = noise.map(|n| n.to_vec()).transpose().map_err(|e| PyValueError::new_err(format!("noise: {e}")))?;
        let spec = KernelSpec {
            views: raw,
            sensed: gathers(sensed),
            bank: bank.inner.clone(),
            noise: noise.unwrap_or_default(),
            command: gathers(command),
            delay_ticks: delay_ticks.0,
            recorded: gathers(recorded),
            camera_width: camera_width.0,
            extra_width: extra_width.0,
            refusal,
            capacity: capacity.0,
        };
        let last_ns = last_tick_ns.map(|Int(t)| t);
        let rule = match (hold_phase, planned_hold_ns, final_phase, last_ns) {
            (Some(phase), None, None, None) => StopRule::PhaseHeld { phase, hold: hold_time },
            (None, Some(hold_ns), None, None) => StopRule::Planned { hold_ns, grace_ns: refusal_grace_ns },
            (None, None, Some(first), last) => {
                StopRule::FinalPhase { first, last_ns: last.map_or(i64::MAX, |t| t.min(i64::MAX as u64) as i64) }
            }
            (None, None, None, Some(last_ns)) => StopRule::LastTick { last_ns },
            (None, None, None, None) => StopRule::Never,
            _ => {
                return Err(PyValueError::new_err(
                    "give at most one of hold_phase, planned_hold_ns and final_phase or last_tick_ns",
                ));
            }
        };
        let options = KernelOptions { banks: extra_banks(banks)?, command_gain };
        let reading_width = spec.bank.width() + options.banks.iter().map(|b| b.bank.width()).sum::<usize>();
        let law = law_of(controller, rule, capacity.0, reading_width)?;
        let mut inner = loop_result(TickKernel::with_options(spec, options))?;
        if let Some(command) = initial_command {
            loop_result(inner.set_initial_command(&command))?;
        }
        Ok(Self { inner, law, camera, _views: views.into_iter().map(Bound::unbind).collect() })
    }

    /// Runs inside `RtLoop.run` only (it is a task's callback there).
    fn __call__(&self, _t_ns: u64, _period_ns: u64) -> PyResult<()> {
        Err(PyTypeError::new_err("a TickKernel ticks inside RtLoop.run, as the control task's callback"))
    }

    /// Ticks run.
    #[getter]
    fn ticks(&self) -> usize {
        self.inner.ticks()
    }

    /// The record (ticks, row width): t, phase, recorded, command, reading, camera.
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (n, w) = (self.inner.ticks(), self.inner.row_width());
        let flat = numpy::PyArray1::from_slice(py, self.inner.rows());
        flat.reshape([n, w])
    }

    /// `(t_ns, exception)` of every tick the controller refused.
    fn refusals<'py>(&self, py: Python<'py>) -> Vec<(i64, Bound<'py, PyAny>)> {
        match &self.law {
            Law::Spin(_, state) | Law::Gaiting(_, state) => exceptions(py, state.refusals()),
            Law::ThrowCatch(_, state) => exceptions(py, state.refusals()),
            Law::FourFinger(_, state) => exceptions(py, state.refusals()),
            Law::InHand(_, state) => exceptions(py, state.refusals()),
            Law::Scoop(_, state) => exceptions(py, state.refusals()),
        }
    }
}

fn exceptions<'py, E: StrategyError>(py: Python<'py>, list: &[(i64, E)]) -> Vec<(i64, Bound<'py, PyAny>)> {
    list.iter().map(|(t, e)| (*t, pyerr(e).into_value(py).into_bound(py).into_any())).collect()
}

/// One tick of `kernel` with `controller` (its `inner` and `period`) as the law, run with
/// the GIL released (`crate::detached`).
#[allow(clippy::too_many_arguments)] // the law's three parts, borrowed apart from their controller
fn tick_with<C: KernelIo>(
    py: Python<'_>,
    kernel: &mut TickKernel,
    controller: &mut C,
    period: &mut CallPeriod,
    state: &mut LawState<C::Error>,
    t_ns: u64,
    camera: Option<regrasp_rtloop::Sample<'_>>,
) -> Result<bool, RtloopError> {
    detached(py, (kernel, controller, period, state, camera), move |(kernel, controller, period, state, camera)| {
        kernel.tick(t_ns, &mut ControllerLaw { controller, period, state }, camera)
    })
}

/// A kernel as the control task of a run (`RtLoop.run` builds it from the callback).
pub(crate) struct NativeControl<'py> {
    py: Python<'py>,
    kernel: PyRefMut<'py, PyTickKernel>,
    pub(crate) error: Option<RtloopError>,
}

impl<'py> NativeControl<'py> {
    pub(crate) fn of(py: Python<'py>, callback: &Bound<'py, PyAny>) -> PyResult<Option<Self>> {
        let Ok(kernel) = callback.cast::<PyTickKernel>() else { return Ok(None) };
        Ok(Some(Self { py, kernel: kernel.try_borrow_mut()?, error: None }))
    }
}

impl Task for NativeControl<'_> {
    fn run(&mut self, t_ns: u64, _period: Period) -> TaskOutcome {
        let k = &mut *self.kernel;
        let line = k.camera.as_ref().map(|c| c.bind(self.py).borrow());
        let camera = match line.as_ref().map(|l| l.inner.latest(t_ns)).transpose() {
            Ok(sample) => sample.flatten(),
            Err(e) => return self.fail(e),
        };
        let py = self.py;
        let result = match &mut k.law {
            Law::Spin(c, state) => {
                let c = &mut *c.bind(py).borrow_mut();
                tick_with(py, &mut k.inner, &mut c.inner, &mut c.period, state, t_ns, camera)
            }
            Law::Gaiting(c, state) => {
                let c = &mut *c.bind(py).borrow_mut();
                tick_with(py, &mut k.inner, &mut c.inner, &mut c.period, state, t_ns, camera)
            }
            Law::ThrowCatch(c, state) => {
                let c = &mut *c.bind(py).borrow_mut();
                tick_with(py, &mut k.inner, &mut c.inner, &mut c.period, state, t_ns, camera)
            }
            Law::FourFinger(c, state) => {
                let c = &mut *c.bind(py).borrow_mut();
                tick_with(py, &mut k.inner, &mut c.inner, &mut c.period, state, t_ns, camera)
            }
            Law::InHand(c, state) => {
                let c = &mut *c.bind(py).borrow_mut();
                tick_with(py, &mut k.inner, &mut c.inner, &mut c.period, state, t_ns, camera)
            }
            Law::Scoop(c, state) => {
                let c = &mut *c.bind(py).borrow_mut();
                tick_with(py, &mut k.inner, &mut c.inner, &mut c.period, state, t_ns, camera)
            }
        };
        drop(line);
        match result {
            Ok(true) => TaskOutcome::Finish,
            Ok(false) => TaskOutcome::Continue,
            Err(e) => self.fail(e),
        }
    }

    fn complete(&mut self, verdict: Verdict) {
        self.kernel.inner.complete(verdict);
    }
}

impl NativeControl<'_> {
    fn fail(&mut self, e: RtloopError) -> TaskOutcome {
        self.error.get_or_insert(e);
        TaskOutcome::Fault(e)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMjStepper>()?;
    m.add_class::<PyTickKernel>()?;
    Ok(())
}
