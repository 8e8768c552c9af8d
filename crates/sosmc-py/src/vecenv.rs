//! `VecEnvCore`: n quadrotors on one scenario, stepped together from outside
//! (the core's [`Stepper`]), for `sosmc.VecEnv`. The stepping runs with the
//! interpreter detached; arrays cross as bytes ([`crate::floats`]).

use crate::floats::{f64_bytes, flag_bytes, rows_bytes, rows_from_bytes};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use sosmc::Scenario;
use sosmc::mixer::inputs_from_omega_sq;
use sosmc::stepper::{Status, Stepper, Vehicle, reference_row, tracking_error_sq};

/// Most vehicles one environment holds: a bound on memory (a vehicle is
/// about half a kilobyte), so a mistyped n is refused instead of exhausting it.
const MAX_VEHICLES: usize = 10_000_000;

/// Fewest vehicles worth a thread of their own: below this a thread's start
/// (tens of µs) costs more than the vehicles' steps (~0.1 µs each) save.
const MIN_PER_THREAD: usize = 512;

/// One control sample of every flying vehicle in `vehicles`, with its row
/// of `rows`; `moved` says which stepped. A row that is not finite stops its
/// vehicle as diverged, naming the entry.
fn advance(
    st: &Stepper,
    action: Action,
    vehicles: &mut [Vehicle],
    rows: &[[f64; 4]],
    moved: &mut [bool],
) {
    let (b, k) = (st.scenario().plant.b, st.scenario().plant.k);
    for ((v, row), m) in vehicles.iter_mut().zip(rows).zip(moved.iter_mut()) {
        *m = v.is_flying();
        if !*m {
            continue;
        }
        if let Some(j) = row.iter().position(|x| !x.is_finite()) {
            let name = match action {
                Action::Inputs => format!("u{}", j + 1),
                Action::OmegaSq => format!("omega{}^2", j + 1),
            };
            v.fail(st, format!("action {name} = {} is not finite", row[j]));
            *m = false;
            continue;
        }
        let u = match action {
            Action::Inputs => *row,
            Action::OmegaSq => inputs_from_omega_sq(b, k, row),
        };
        v.step(st, &u);
    }
}

/// What `step`'s u holds per vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Action {
    /// u1…u4: thrust and the three moment inputs (the law's output).
    Inputs,
    /// ω1²…ω4², turned into u by eq. 7's M before the mixer.
    OmegaSq,
}

#[pyclass(module = "sosmc._sosmc", name = "VecEnvCore")]
pub struct VecEnvCore {
    stepper: Stepper,
    vehicles: Vec<Vehicle>,
    seed: u64,
    action: Action,
    /// Whether each vehicle moved in the last step (for its reward).
    moved: Vec<bool>,
    /// Threads a step may use (at least [`MIN_PER_THREAD`] vehicles each).
    threads: usize,
}

type Arrays<'py> = (
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    f64,
);

impl VecEnvCore {
    fn fleet(&self, seed: u64) -> Vec<Vehicle> {
        (0..self.vehicles.len())
            .map(|i| self.stepper.vehicle(seed.wrapping_add(i as u64)))
            .collect()
    }

    /// The time of the fleet: the latest of its vehicles' (the flying ones
    /// all share it; a stopped one keeps the time it stopped at).
    fn t(&self) -> f64 {
        self.vehicles
            .iter()
            .map(|v| v.t(&self.stepper))
            .fold(0.0, f64::max)
    }
}

#[pymethods]
impl VecEnvCore {
    #[new]
    #[pyo3(signature = (text, n, seed = None, action = "inputs", threads = 1))]
    fn new(
        py: Python<'_>,
        text: Option<&str>,
        n: usize,
        seed: Option<u64>,
        action: &str,
        threads: usize,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(PyValueError::new_err(
                "n: the number of vehicles must be at least 1",
            ));
        }
        if n > MAX_VEHICLES {
            return Err(PyValueError::new_err(format!(
                "n: {n} vehicles is more than the {MAX_VEHICLES} one environment holds (about 0.5 kB each)"
            )));
        }
        let action = match action {
            "inputs" => Action::Inputs,
            "omega2" => Action::OmegaSq,
            other => {
                return Err(PyValueError::new_err(format!(
                    "action: `{other}` is not one of \"inputs\" (u1..u4) or \"omega2\" (rotor ω²)"
                )));
            }
        };
        let sc = match text {
            None => Scenario::default(),
            Some(t) => Scenario::from_json(t).map_err(|e| PyValueError::new_err(e.to_string()))?,
        };
        let stepper = Stepper::new(&sc).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let seed = seed.unwrap_or(sc.noise.seed);
        let mut env = Self {
            stepper,
            vehicles: Vec::new(),
            seed,
            action,
            moved: vec![false; n],
            threads: if threads == 0 {
                sosmc_batch::default_threads()
            } else {
                threads
            },
        };
        env.vehicles = py.detach(|| {
            (0..n)
                .map(|i| env.stepper.vehicle(seed.wrapping_add(i as u64)))
                .collect()
        });
        Ok(env)
    }

    /// Back to the initial state; `seed` (default: the last one given) seeds
    /// vehicle i's noise with seed + i. Returns (obs, reference, t).
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<(Bound<'py, PyBytes>, Bound<'py, PyBytes>, f64)> {
        if let Some(s) = seed {
            self.seed = s;
        }
        let fresh = py.detach(|| self.fleet(self.seed));
        self.vehicles = fresh;
        self.moved.iter_mut().for_each(|m| *m = false);
        let obs = rows_bytes(py, self.vehicles.iter().map(|v| *v.measured()))?;
        let r = rows_bytes(
            py,
            self.vehicles.iter().map(|v| reference_row(v.reference())),
        )?;
        Ok((obs, r, self.t()))
    }

    /// Applies `u` (n × 4 native float64 bytes, C order) to every flying
    /// vehicle and advances one control sample. A vehicle whose row is not
    /// finite stops as diverged; stopped vehicles ignore their rows. Returns
    /// (obs, reference, reward, terminated, truncated, t).
    fn step<'py>(&mut self, py: Python<'py>, u: &[u8]) -> PyResult<Arrays<'py>> {
        let n = self.vehicles.len();
        let rows: Vec<[f64; 4]> = rows_from_bytes(u, n, "u")?;
        if !self.vehicles.iter().any(Vehicle::is_flying) {
            return Err(PyValueError::new_err(
                "step: every vehicle has terminated (diverged) or been truncated (the scenario's end); call reset()",
            ));
        }
        let (st, action, threads) = (&self.stepper, self.action, self.threads);
        let vehicles = &mut self.vehicles;
        let moved = &mut self.moved;
        py.detach(|| {
            let chunk = n.div_ceil(threads.max(1)).max(MIN_PER_THREAD);
            if chunk >= n {
                return advance(st, action, vehicles, &rows, moved);
            }
            // Each vehicle is its own: split into chunks, one per thread, the
            // first in this thread (the same results, any split). A chunk whose
            // thread could not be started is stepped here after the others.
            let mut failed = Vec::new();
            std::thread::scope(|s| {
                let mut parts = vehicles
                    .chunks_mut(chunk)
                    .zip(rows.chunks(chunk))
                    .zip(moved.chunks_mut(chunk))
                    .enumerate();
                let here = parts.next();
                for (i, ((v, r), m)) in parts {
                    let spawned = std::thread::Builder::new()
                        .name("sosmc-vecenv".into())
                        .spawn_scoped(s, move || advance(st, action, v, r, m));
                    if spawned.is_err() {
                        failed.push(i);
                    }
                }
                if let Some((_, ((v, r), m))) = here {
                    advance(st, action, v, r, m);
                }
            });
            for i in failed {
                let span = i * chunk..((i + 1) * chunk).min(n);
                advance(
                    st,
                    action,
                    &mut vehicles[span.clone()],
                    &rows[span.clone()],
                    &mut moved[span],
                );
            }
        });
        let reward: Vec<f64> = self
            .vehicles
            .iter()
            .zip(&self.moved)
            .map(|(v, &m)| {
                if !m {
                    return 0.0;
                }
                let e = tracking_error_sq(v.state(), v.reference());
                if e.is_finite() { -e } else { f64::NEG_INFINITY }
            })
            .collect();
        let vs = &self.vehicles;
        Ok((
            rows_bytes(py, vs.iter().map(|v| *v.measured()))?,
            rows_bytes(py, vs.iter().map(|v| reference_row(v.reference())))?,
            f64_bytes(py, &reward)?,
            flag_bytes(
                py,
                vs.iter()
                    .map(|v| matches!(v.status(), Status::Diverged { .. })),
            )?,
            flag_bytes(py, vs.iter().map(|v| v.status() == &Status::Ended))?,
            self.t(),
        ))
    }

    /// The true states (n × 12 bytes), without the measurement noise.
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        rows_bytes(py, self.vehicles.iter().map(|v| *v.state()))
    }

    /// Each vehicle's status: `{"status": "flying" | "ended"}` or
    /// `{"status": "diverged", "t", "step", "reason"}`.
    fn statuses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for v in &self.vehicles {
            let d = PyDict::new(py);
            match v.status() {
                Status::Flying => d.set_item("status", "flying")?,
                Status::Ended => d.set_item("status", "ended")?,
                Status::Diverged { t, step, reason } => {
                    d.set_item("status", "diverged")?;
                    d.set_item("t", *t)?;
                    d.set_item("step", *step)?;
                    d.set_item("reason", reason)?;
                }
            }
            out.append(d)?;
        }
        Ok(out)
    }

    #[getter]
    fn n(&self) -> usize {
        self.vehicles.len()
    }

    /// The scenario's plant step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.stepper.scenario().dt
    }

    /// One `step`'s span, s: the control period (dt in the ideal loop).
    #[getter]
    fn control_dt(&self) -> f64 {
        self.stepper.control_dt()
    }

    /// The scenario's duration as plant steps.
    #[getter]
    fn steps(&self) -> u64 {
        self.stepper.steps()
    }

    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// The scenario as JSON text (every field).
    fn scenario_json(&self) -> String {
        self.stepper.scenario().to_json_pretty()
    }
}
