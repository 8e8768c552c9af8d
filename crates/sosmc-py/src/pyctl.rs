//! A Python object as the core's [`Controller`]: `sosmc.run(scenario,
//! controller=obj)` flies `obj.update(t, state, reference)` in the core's own
//! loop (`run_with_controller`), so its result has every metric, array and
//! check a Rust law's has.
//!
//! The interpreter stays attached (the law is Python). An exception in
//! `update`, a result that is not 4 numbers, or Ctrl-C (checked every
//! [`SIGNAL_EVERY`] calls) is kept, every later output is NaN, which the
//! divergence check stops at the next step, and the run raises it.

use crate::floats::{f64_bytes, floats, type_name};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use sosmc::stepper::reference_row;
use sosmc::{ControlInput, ControlOutput, Controller};

/// Calls between checks for a pending signal (Ctrl-C): about a millisecond.
const SIGNAL_EVERY: u32 = 256;

pub struct PyLaw<'py> {
    update: Bound<'py, PyAny>,
    reset: Option<Bound<'py, PyAny>>,
    frombuffer: Bound<'py, PyAny>,
    error: Option<PyErr>,
    calls: u32,
}

impl<'py> PyLaw<'py> {
    /// `obj` must have a callable `update`; its `reset()`, if it has one, is
    /// called before the run.
    pub fn new(obj: &Bound<'py, PyAny>) -> PyResult<Self> {
        let py = obj.py();
        let update = match obj.getattr("update") {
            Ok(u) if u.is_callable() => u,
            _ => {
                return Err(PyTypeError::new_err(format!(
                    "controller: {} has no method update(t, state, reference)",
                    type_name(obj)
                )));
            }
        };
        let reset = obj.getattr("reset").ok().filter(|r| r.is_callable());
        Ok(Self {
            update,
            reset,
            frombuffer: py.import("numpy")?.getattr("frombuffer")?,
            error: None,
            calls: 0,
        })
    }

    /// The first error the law raised, if any (the run must raise it).
    pub fn take_error(&mut self) -> Option<PyErr> {
        self.error.take()
    }

    fn call(&mut self, inp: &ControlInput) -> PyResult<[f64; 4]> {
        let py = self.update.py();
        self.calls = self.calls.wrapping_add(1);
        if self.calls.is_multiple_of(SIGNAL_EVERY) {
            py.check_signals()?;
        }
        let x = self.frombuffer.call1((f64_bytes(py, inp.x)?,))?;
        let r = self
            .frombuffer
            .call1((f64_bytes(py, &reference_row(inp.r))?,))?;
        let out = self.update.call1((inp.t, x, r))?;
        floats(&out, "controller.update(t, state, reference)'s result")
    }
}

impl Controller for PyLaw<'_> {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        if self.error.is_none() {
            match self.call(inp) {
                Ok(u) => return u.into(),
                Err(e) => self.error = Some(e),
            }
        }
        [f64::NAN; 4].into()
    }

    fn reset(&mut self) {
        if let Some(r) = &self.reset
            && let Err(e) = r.call0()
        {
            self.error.get_or_insert(e);
        }
    }
}
