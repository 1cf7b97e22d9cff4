//! The `#[pymethods]` every controller class shares, written once, and the period of a
//! Python caller's ticks ([`CallPeriod`]).
//!
//! pyo3 allows a class one `#[pymethods]` block (without its `multiple-pymethods`
//! feature), so [`controller_pymethods!`] writes the whole block: the phase getters
//! (`phase`, `phase_index`, `PHASES`), optionally the no-argument `defaults` and the
//! `config` in force, then the class's own methods as given. The class wraps its
//! controller in a field `inner` implementing `regrasp_control::Controller`; see its use in
//! `spin.rs` (two classes), `inhand.rs` and `throwcatch.rs`.

/// The period of a Python caller's ticks (moved to rtloop: a tick kernel uses it too).
pub use regrasp_rtloop::CallPeriod;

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
