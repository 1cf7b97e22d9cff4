//! The `#[pymethods]` every controller class shares, written once, and the [`Period`] of
//! a Python caller's ticks.
//!
//! pyo3 allows a class one `#[pymethods]` block (without its `multiple-pymethods`
//! feature), so [`controller_pymethods!`] writes the whole block: the phase getters
//! (`phase`, `phase_index`, `PHASES`), optionally the no-argument `defaults` and the
//! `config` in force, then the class's own methods as given. The class wraps its
//! controller in a field `inner` implementing `regrasp_control::Controller`; see its use in
//! `spin.rs` (two classes), `inhand.rs` and `throwcatch.rs`.

use regrasp_rtloop::Period;

/// The rtloop [`Period`] of a caller without a loop (Python calling `update` itself): the
/// interval between the times of its calls, each call being a run at its release instant
/// (so `nominal_ns`, `elapsed_ns` and `measured_ns` are equal), and zero on the first call
/// since construction or reset, which has no interval yet.
#[derive(Debug, Default, Clone, Copy)]
pub struct CallPeriod {
    previous_ns: Option<i64>,
}

impl CallPeriod {
    /// The period of a call at `t_ns`; the call becomes the previous one.
    pub fn next(&mut self, t_ns: i64) -> Period {
        let ns = self.previous_ns.map_or(0, |p| u64::try_from(t_ns.saturating_sub(p)).unwrap_or(0));
        self.previous_ns = Some(t_ns);
        Period { nominal_ns: ns, elapsed_ns: ns, measured_ns: ns }
    }

    /// A reset: the next call has no interval.
    pub fn restart(&mut self) {
        self.previous_ns = None;
    }
}

/// One `#[pymethods]` block for a controller class: the shared methods, then `{ ... }`.
///
/// `phases` names the phase type (with `ALL` and `name`); `defaults` gives the docstring
/// and the config value `defaults()` returns as a mapping; `config` the docstring of
/// `config()`. Both may be left out where the class has no such method.
macro_rules! controller_pymethods {
    (
        $class:ident,
        phases: $phase:ident,
        $(defaults: ($defaults_doc:literal, $defaults:expr),)?
        $(config: $config_doc:literal,)?
        { $($methods:tt)* }
    ) => {
        #[pymethods]
        impl $class {
            /// The current phase, one of `PHASES`.
            #[getter]
            fn phase(&self) -> &'static str {
                regrasp_control::Controller::phase(&self.inner).name()
            }

            /// The phase as its index in `PHASES`.
            #[getter]
            fn phase_index(&self) -> u8 {
                regrasp_control::Controller::phase(&self.inner) as u8
            }

            /// Names of the phases, indexed by `phase_index`.
            #[classattr]
            #[allow(non_snake_case)]
            fn PHASES() -> [&'static str; $phase::ALL.len()] {
                $phase::ALL.map($phase::name)
            }

            $(
                #[doc = $defaults_doc]
                #[classmethod]
                fn defaults<'py>(
                    _cls: &Bound<'py, pyo3::types::PyType>,
                    py: Python<'py>,
                ) -> PyResult<Bound<'py, PyAny>> {
                    $crate::convert::to_mapping(py, &$defaults)
                }
            )?

            $(
                #[doc = $config_doc]
                fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                    $crate::convert::to_mapping(py, regrasp_control::Controller::config(&self.inner))
                }
            )?

            $($methods)*
        }
    };
}

pub(crate) use controller_pymethods;
