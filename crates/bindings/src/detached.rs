//! Native work run with the GIL released ([`Python::detach`]): a lockstep trial's MuJoCo
//! steps and control ticks, so that the campaign's other threads (the run store's
//! writer) run meanwhile instead of waiting for the whole trial.

use pyo3::Python;

/// What a detached closure works on: raw addresses into MuJoCo's `mjModel`/`mjData` and
/// numpy arrays (an `MjStepper`, a `TickKernel`'s views), not `Send`, which `detach`
/// asks of whatever the closure captures.
struct Detached<T>(T);

// SAFETY: `detach` runs the closure on the calling thread, so nothing moves to another
// thread; what the bound guards against is Python state used while other threads hold
// the GIL. The closure runs Rust and MuJoCo's C code only, on memory that stays alive
// and that no Python code touches meanwhile:
// - alive: the `mujoco.MjModel`/`MjData` objects and the numpy arrays are referenced by
//   the `MjStepper`/`TickKernel` (`_keep`, `_views`), which `RtLoop.run` holds mutably
//   borrowed (`PyRefMut`) for the whole run, and the controllers and the camera's delay
//   line are borrowed around each tick, so none is freed or re-entered during it;
// - untouched: a trial's plant (its model and data) is reachable only from the trial's
//   own code, on this thread, blocked in `RtLoop.run`: the campaign's writer thread
//   receives finished trials only, sweep points run their own plants (each its own copy
//   of the model), an env's episode thread waits while its trial runs; and the step is
//   the same contract as MuJoCo's Python `mj_step`, which releases the GIL as well.
unsafe impl<T> Send for Detached<T> {}

impl<T> Detached<T> {
    /// The value (a method, so that the closure captures the wrapper, not its field).
    fn into_inner(self) -> T {
        self.0
    }
}

/// `work(value)` with the GIL released (module docs).
pub(crate) fn detached<T, R: Send>(py: Python<'_>, value: T, work: impl FnOnce(T) -> R + Send) -> R {
    let value = Detached(value);
    py.detach(move || work(value.into_inner()))
}
