//! `Law`: the scenario's own controller (the SOSMC or the PID its
//! `controller` section configures) as a Python object with the
//! `update(t, state, reference)` method a Python controller has, so that
//! `VecEnv` and `sosmc.run(..., controller=...)` can be checked against the
//! lab's own runs.

use crate::floats::floats;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sosmc::actuation::Loop;
use sosmc::reference::RefSample;
use sosmc::state::Trig;
use sosmc::{ControlInput, Controller, ControllerKind, Pid, Scenario, Sosmc, SuperTwisting};

enum Kind {
    Sosmc(Box<Sosmc>),
    Pid(Box<Pid>),
    SuperTwisting(Box<SuperTwisting>),
}

#[pyclass(module = "sosmc._sosmc", name = "Law")]
pub struct Law {
    kind: Kind,
    /// The law's sampling period, s (what the PID's integrators advance by).
    dt: f64,
    /// `update` calls since construction.
    calls: u64,
}

#[pymethods]
impl Law {
    #[new]
    #[pyo3(signature = (text = None))]
    fn new(text: Option<&str>) -> PyResult<Self> {
        let sc = match text {
            None => Scenario::default(),
            Some(t) => Scenario::from_json(t).map_err(|e| PyValueError::new_err(e.to_string()))?,
        };
        sc.validate()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let c = &sc.controller;
        let kind = match c.kind {
            ControllerKind::Sosmc => {
                Kind::Sosmc(Box::new(Sosmc::new(&c.model, c.gains, c.placement)))
            }
            ControllerKind::Pid => Kind::Pid(Box::new(Pid::new(&c.model, c.pid))),
            ControllerKind::SuperTwisting => Kind::SuperTwisting(Box::new(SuperTwisting::new(
                &c.model,
                c.gains,
                c.placement,
                c.super_twisting,
            ))),
        };
        let period = Loop::new(&sc).map_or(1, |l| l.period);
        Ok(Self {
            kind,
            dt: period as f64 * sc.dt,
            calls: 0,
        })
    }

    /// u1…u4 at time `t` for `state` (12 numbers, the lab's order) and
    /// `reference` (12: x, y, z, ψ, their velocities, their accelerations).
    /// sin/cos of the angles are computed fresh from `state`.
    fn update(
        &mut self,
        t: f64,
        state: &Bound<'_, PyAny>,
        reference: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, f64, f64, f64)> {
        self.calls += 1;
        let x: [f64; 12] = floats(state, "state")?;
        let r: [f64; 12] = floats(reference, "reference")?;
        let rs = RefSample {
            pos: [r[0], r[1], r[2], r[3]],
            vel: [r[4], r[5], r[6], r[7]],
            acc: [r[8], r[9], r[10], r[11]],
        };
        let inp = ControlInput {
            t,
            dt: self.dt,
            x: &x,
            trig: &Trig::of(&x),
            r: &rs,
        };
        let u = match &mut self.kind {
            Kind::Sosmc(c) => c.compute(&inp).u,
            Kind::Pid(c) => c.compute(&inp).u,
            Kind::SuperTwisting(c) => c.compute(&inp).u,
        };
        Ok((u[0], u[1], u[2], u[3]))
    }

    /// How many times `update` was called (a run calls it once per control sample).
    #[getter]
    fn calls(&self) -> u64 {
        self.calls
    }

    /// Back to the state before the first update (the PID's integrators at zero).
    fn reset(&mut self) {
        match &mut self.kind {
            Kind::Sosmc(c) => c.reset(),
            Kind::Pid(c) => c.reset(),
            Kind::SuperTwisting(c) => c.reset(),
        }
    }
}
