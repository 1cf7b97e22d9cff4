//! The native module `regrasp._native`: pyo3 classes and functions over the pure-Rust
//! crates. Conversion and error mapping only; the logic lives in the crates it wraps.

mod chain;
mod computed_torque;
mod controller_methods;
mod convert;
mod detached;
mod errors;
mod fourfinger;
mod inhand;
mod kinematics;
mod rapier;
mod rtloop;
mod scoop;
mod sensor_channels;
mod spin;
mod throwcatch;
mod tick_kernel;

use pyo3::prelude::*;

/// Does nothing: the floor a pyo3 call costs, for the benchmarks.
#[pyfunction]
fn noop() {}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    kinematics::register(m)?;
    inhand::register(m)?;
    rtloop::register(m)?;
    sensor_channels::register(m)?;
    chain::register(m)?;
    computed_torque::register(m)?;
    scoop::register(m)?;
    throwcatch::register(m)?;
    spin::register(m)?;
    rapier::register(m)?;
    fourfinger::register(m)?;
    tick_kernel::register(m)?;
    m.add_function(wrap_pyfunction!(noop, m)?)?;
    Ok(())
}
