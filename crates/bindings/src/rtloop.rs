//! `regrasp_rtloop` for Python: the loop with Python callables as tasks and plant (or a
//! native tick kernel and MuJoCo stepper, `tick_kernel`), the reference loop of the
//! jitter benchmark, and the mapping of `RtloopError` and of the callbacks' exceptions. Conversion and error mapping only:
//! scheduling, budgets, policies and statistics live in the crate.

use std::cell::RefCell;

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use regrasp_rtloop::{
    Clock, Fault, Loop, LoopConfig, Period, Plant, RealtimeRequest, RtloopError, SimClock, Stop, Task, TaskConfig,
    TaskOutcome, Verdict, WaitThrough, WallClock, WallConfig,
};

use crate::convert::{Int, Obj, choice, from_mapping, to_mapping};
use crate::errors::{StopLoop, TaskFault, loop_pyerr, loop_result};
use crate::tick_kernel::{NativeControl, PyMjStepper};

/// Code of `RtloopError::TaskFailed` for a callback that raised `TaskFault`.
const CODE_TASK_FAULT: u32 = 1;
/// Code for a callback that raised any other exception (re-raised after the safe stop).
const CODE_PYTHON_ERROR: u32 = 2;

/// What went wrong in Python during a run: the first exception to re-raise, and the
/// message of a deliberate fault (TaskFault raised by a callback).
#[derive(Default)]
struct Raised {
    error: Option<PyErr>,
    fault_message: Option<String>,
}

/// How an exception from a callback maps onto the loop.
fn outcome_of(py: Python<'_>, err: PyErr, who: &str, raised: &RefCell<Raised>) -> TaskOutcome {
    if err.is_instance_of::<StopLoop>(py) {
        return TaskOutcome::Finish;
    }
    let mut r = raised.borrow_mut();
    if err.is_instance_of::<TaskFault>(py) {
        let kind = err.get_type(py).name().map(|n| n.to_string()).unwrap_or_else(|_| "TaskFault".into());
        r.fault_message.get_or_insert_with(|| format!("{who} raised {kind}: {}", err.value(py)));
        TaskOutcome::Fault(RtloopError::TaskFailed { code: CODE_TASK_FAULT })
    } else {
        r.fault_message.get_or_insert_with(|| format!("{who} raised {}", err.value(py)));
        r.error.get_or_insert(err);
        TaskOutcome::Fault(RtloopError::TaskFailed { code: CODE_PYTHON_ERROR })
    }
}

/// A Python callable as a task: called as `callback(t_ns, period_ns)`; its return value is
/// the task's command, published in `commands[index]` unless the loop holds it.
struct PyTask<'py, 'a> {
    py: Python<'py>,
    index: usize,
    name: &'a str,
    callback: Bound<'py, PyAny>,
    virtual_compute: Option<Bound<'py, PyAny>>,
    commands: &'a Bound<'py, PyList>,
    pending: Option<Bound<'py, PyAny>>,
    raised: &'a RefCell<Raised>,
    /// A `TickKernel` callback: the tick runs natively.
    native: Option<NativeControl<'py>>,
}

impl Task for PyTask<'_, '_> {
    fn run(&mut self, t_ns: u64, period: Period) -> TaskOutcome {
        if self.raised.borrow().error.is_some() {
            return TaskOutcome::Fault(RtloopError::TaskFailed { code: CODE_PYTHON_ERROR });
        }
        if let Some(native) = &mut self.native {
            let outcome = native.run(t_ns, period);
            if let Some(e) = native.error.take() {
                self.raised.borrow_mut().error.get_or_insert(loop_pyerr(e));
            }
            return outcome;
        }
        match self.callback.call1((t_ns, period.elapsed_ns)) {
            Ok(command) => {
                self.pending = Some(command);
                TaskOutcome::Continue
            }
            Err(err) => {
                self.pending = None;
                outcome_of(self.py, err, &format!("task '{}'", self.name), self.raised)
            }
        }
    }

    fn complete(&mut self, verdict: Verdict) {
        if let Some(native) = &mut self.native {
            native.complete(verdict);
            return;
        }
        let pending = self.pending.take();
        if let (Verdict::Apply, Some(command)) = (verdict, pending) {
            if let Err(e) = self.commands.set_item(self.index, command) {
                self.raised.borrow_mut().error.get_or_insert(e);
            }
        }
    }

    fn virtual_compute_ns(&mut self, run: u64, t_ns: u64) -> Option<u64> {
        let f = self.virtual_compute.as_ref()?;
        match f.call1((run, t_ns)).and_then(|v| v.extract::<u64>()) {
            Ok(ns) => Some(ns),
            Err(e) => {
                let e = PyValueError::new_err(format!(
                    "virtual_compute_ns of task '{}' must return an int >= 0 ns: {e}",
                    self.name
                ));
                self.raised.borrow_mut().error.get_or_insert(e);
                Some(0)
            }
        }
    }
}

/// The optional Python plant `plant(t_prev_ns, t_ns)` and fault handler `on_fault(fault)`.
struct PyPlant<'py, 'a> {
    py: Python<'py>,
    plant: Option<Bound<'py, PyAny>>,
    /// An `MjStepper` plant: MuJoCo steps natively.
    stepper: Option<PyRefMut<'py, PyMjStepper>>,
    on_fault: Option<Bound<'py, PyAny>>,
    names: &'a [String],
    raised: &'a RefCell<Raised>,
}

impl Plant for PyPlant<'_, '_> {
    fn advance(&mut self, from_ns: u64, to_ns: u64) -> TaskOutcome {
        if let Some(stepper) = &mut self.stepper {
            return stepper.advance_detached(self.py, from_ns, to_ns);
        }
        let Some(plant) = &self.plant else {
            return TaskOutcome::Continue;
        };
        if self.raised.borrow().error.is_some() {
            return TaskOutcome::Fault(RtloopError::TaskFailed { code: CODE_PYTHON_ERROR });
        }
        match plant.call1((from_ns, to_ns)) {
            Ok(_) => TaskOutcome::Continue,
            Err(err) => outcome_of(self.py, err, "plant", self.raised),
        }
    }

    fn safe_stop(&mut self, fault: &Fault) {
        let Some(on_fault) = &self.on_fault else { return };
        let message = self.raised.borrow().fault_message.clone();
        let result = fault_dict(self.py, fault, self.names, message.as_deref()).and_then(|d| on_fault.call1((d,)));
        if let Err(e) = result {
            self.raised.borrow_mut().error.get_or_insert(e);
        }
    }
}

fn fault_dict<'py>(py: Python<'py>, fault: &Fault, names: &[String], own: Option<&str>) -> PyResult<Bound<'py, PyAny>> {
    let d = to_mapping(py, fault)?;
    d.set_item("task", fault.task.map(|i| names[i].as_str()))?;
    d.set_item("message", fault.message_with(own))?;
    Ok(d)
}

/// Linux's EINTR.
const EINTR: i32 = 4;

enum ClockKind {
    Sim(SimClock),
    Wall(Box<WallClock>),
}

struct TaskEntry {
    callback: Py<PyAny>,
    virtual_compute: Option<Py<PyAny>>,
}

/// The native loop behind `regrasp.rtloop.Loop` (see there for the documentation).
#[pyclass(name = "RtLoop", module = "regrasp._native")]
pub struct PyRtLoop {
    inner: Loop,
    clock: ClockKind,
    tasks: Vec<TaskEntry>,
    names: Vec<String>,
    commands: Py<PyList>,
    fault_message: Option<String>,
}

#[pymethods]
impl PyRtLoop {
    /// A loop on the `mode` clock ("sim" or "wall"), sized by `config` (the fields of
    /// `LoopConfig`), the wall clock set by `wall` (the fields of `WallConfig`).
    #[new]
    fn new(py: Python<'_>, mode: &str, config: &Obj<'_>, wall: &Obj<'_>) -> PyResult<Self> {
        let wall = from_mapping::<WallConfig>(wall)?;
        let clock = match choice("mode", mode, &[("sim", false), ("wall", true)])? {
            false => ClockKind::Sim(SimClock::new()),
            true => ClockKind::Wall(Box::new(WallClock::new(wall))),
        };
        let inner = loop_result(Loop::new(from_mapping::<LoopConfig>(config)?))?;
        let commands = PyList::empty(py).unbind();
        Ok(Self { inner, clock, tasks: Vec::new(), names: Vec::new(), commands, fault_message: None })
    }

    #[getter]
    fn mode(&self) -> &'static str {
        match self.clock {
            ClockKind::Sim(_) => "sim",
            ClockKind::Wall(_) => "wall",
        }
    }

    /// Adds the task `config` (the fields of `TaskConfig`) calling `callback`, and
    /// `virtual_compute(run, t_ns)` for its compute time when given.
    #[pyo3(signature = (config, callback, virtual_compute = None))]
    fn add_task(
        &mut self,
        py: Python<'_>,
        config: &Obj<'_>,
        callback: Bound<'_, PyAny>,
        virtual_compute: Option<Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let index = loop_result(self.inner.add_task(loop_result(from_mapping::<TaskConfig>(config)?.spec())?))?;
        self.commands.bind(py).append(py.None())?;
        self.names.push(self.inner.spec(index).map(|s| s.name.clone()).unwrap_or_default());
        self.tasks.push(TaskEntry { callback: callback.unbind(), virtual_compute: virtual_compute.map(Bound::unbind) });
        Ok(index)
    }

    #[pyo3(signature = (duration_ns, plant = None, *, on_fault = None))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        duration_ns: Int<u64>,
        plant: Option<Bound<'py, PyAny>>,
        on_fault: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let duration_ns = duration_ns.0;
        let raised = RefCell::new(Raised::default());
        let commands = self.commands.bind(py).clone();
        let mut py_tasks: Vec<PyTask<'py, '_>> = self
            .tasks
            .iter()
            .enumerate()
            .map(|(index, t)| {
                Ok(PyTask {
                    py,
                    index,
                    name: &self.names[index],
                    callback: t.callback.bind(py).clone(),
                    virtual_compute: t.virtual_compute.as_ref().map(|v| v.bind(py).clone()),
                    commands: &commands,
                    pending: None,
                    raised: &raised,
                    native: NativeControl::of(py, t.callback.bind(py))?,
                })
            })
            .collect::<PyResult<_>>()?;
        let mut task_refs: Vec<&mut dyn Task> = py_tasks.iter_mut().map(|t| t as &mut dyn Task).collect();
        let stepper = match &plant {
            Some(p) => p.cast::<PyMjStepper>().ok().map(|s| s.try_borrow_mut()).transpose()?,
            None => None,
        };
        let mut py_plant = PyPlant { py, plant, stepper, on_fault, names: &self.names, raised: &raised };
        let summary = match &mut self.clock {
            ClockKind::Sim(clock) => self.inner.run(clock, duration_ns, &mut py_plant, &mut task_refs),
            ClockKind::Wall(clock) => {
                // The GIL is released while the clock sleeps; Python signals (Ctrl-C) are
                // checked at each wake-up.
                let mut clock = WaitThrough::new(&mut **clock, |c: &mut WallClock, t_ns| {
                    let woke = py.detach(|| c.wait_until(t_ns));
                    py.check_signals().map_err(|e| {
                        raised.borrow_mut().error.get_or_insert(e);
                        RtloopError::Clock { call: "waiting (interrupted by a Python signal)", errno: EINTR }
                    })?;
                    woke
                });
                self.inner.run(&mut clock, duration_ns, &mut py_plant, &mut task_refs)
            }
        };
        drop(task_refs);
        drop(py_tasks);
        let summary = loop_result(summary)?;
        let mut raised = raised.into_inner();
        if let Stop::Fault(_) = summary.stop {
            self.fault_message = raised.fault_message.take();
        }
        if let Some(err) = raised.error {
            return Err(err);
        }
        let d = PyDict::new(py);
        let (stop, task) = match summary.stop {
            Stop::Duration => ("duration", None),
            Stop::Finished { task } => ("finished", task),
            Stop::Fault(f) => ("fault", f.task),
        };
        d.set_item("stop", stop)?;
        d.set_item("task", task.map(|i| self.names[i].as_str()))?;
        d.set_item("end_ns", summary.end_ns)?;
        d.set_item("instants", summary.instants)?;
        d.set_item("fault", self.fault(py)?)?;
        Ok(d)
    }

    /// The safe stop the loop made, as a dict, or None.
    #[getter]
    fn fault<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.inner.fault().map(|f| fault_dict(py, f, &self.names, self.fault_message.as_deref())).transpose()
    }

    #[getter]
    fn now_ns(&self) -> u64 {
        self.inner.now_ns()
    }

    /// The published command of each task (index as added), None before its first.
    #[getter]
    fn commands<'py>(&self, py: Python<'py>) -> Bound<'py, PyList> {
        self.commands.bind(py).clone()
    }

    #[getter]
    fn trace_hash(&self) -> u64 {
        self.inner.trace_hash()
    }

    fn realtime_status<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match &self.clock {
            ClockKind::Sim(_) => Ok(None),
            ClockKind::Wall(c) => to_mapping(py, c.realtime_status()).map(Some),
        }
    }

    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("mode", self.mode())?;
        d.set_item("now_ns", self.inner.now_ns())?;
        d.set_item("instants", self.inner.instants())?;
        d.set_item("trace_hash", self.inner.trace_hash())?;
        d.set_item("trace_events", self.inner.trace().total())?;
        d.set_item("fault", self.fault(py)?)?;
        d.set_item("realtime", self.realtime_status(py)?)?;
        d.set_item("wakeup_ns", to_mapping(py, self.inner.wakeup())?)?;
        let tasks = PyDict::new(py);
        for (i, name) in self.names.iter().enumerate() {
            tasks.set_item(name, self.inner.report(i).map(|r| to_mapping(py, &r)).transpose()?)?;
        }
        d.set_item("tasks", tasks)?;
        Ok(d)
    }

    /// The kept trace events as numpy arrays, one per field.
    fn trace<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let events = self.inner.trace().events();
        let d = PyDict::new(py);
        d.set_item("kind", PyArray1::from_iter(py, events.iter().map(|e| e.kind as u8)))?;
        d.set_item("flags", PyArray1::from_iter(py, events.iter().map(|e| e.flags)))?;
        d.set_item("task", PyArray1::from_iter(py, events.iter().map(|e| e.task)))?;
        d.set_item("missed", PyArray1::from_iter(py, events.iter().map(|e| e.missed)))?;
        d.set_item("release_ns", PyArray1::from_iter(py, events.iter().map(|e| e.release_ns)))?;
        d.set_item("start_ns", PyArray1::from_iter(py, events.iter().map(|e| e.start_ns)))?;
        d.set_item("compute_ns", PyArray1::from_iter(py, events.iter().map(|e| e.compute_ns)))?;
        Ok(d)
    }
}

/// The benchmark's reference: a plain clock_nanosleep(TIMER_ABSTIME) loop for `count`
/// periods of `period_ns`; returns each wake-up's lateness (ns) and what became of the
/// real-time settings (`request`: the fields of `RealtimeRequest`). The GIL is released
/// meanwhile.
#[pyfunction]
fn rtloop_reference_loop<'py>(
    py: Python<'py>,
    period_ns: Int<u64>,
    count: Int<usize>,
    request: &Obj<'py>,
) -> PyResult<(Bound<'py, PyArray1<u64>>, Bound<'py, PyAny>)> {
    let period_ns = period_ns.0;
    let count = count.0;
    let request = from_mapping::<RealtimeRequest>(request)?;
    let mut latencies = loop_result(regrasp_rtloop::latency_buffer(count))?;
    let result = py.detach(|| regrasp_rtloop::reference_loop(period_ns, &mut latencies, &request));
    let (wakeups, status) = loop_result(result)?;
    latencies.truncate(wakeups);
    Ok((PyArray1::from_vec(py, latencies), to_mapping(py, &status)?))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRtLoop>()?;
    m.add_function(wrap_pyfunction!(rtloop_reference_loop, m)?)?;
    Ok(())
}
