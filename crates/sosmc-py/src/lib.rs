//! `sosmc._sosmc`: the native half of the Python package `sosmc`.
//!
//! Thin on purpose: every number comes from the `sosmc` core, every batch runs
//! on `sosmc-batch`'s pool. Scenarios cross the boundary as JSON text, so they
//! are read by the core's own parser (`Scenario::from_json`) and a bad one is
//! refused with the core's message (field, line and column) as a `ValueError`.
//! The pure-Python half (`python/sosmc/__init__.py`) turns what comes back into
//! dicts and numpy arrays; the stubs are in `python/sosmc/_sosmc.pyi`.
//!
//! Everything that simulates runs with the interpreter detached (the GIL
//! released), so other Python threads (a Dask worker's, a notebook's) go on.

mod export;
mod floats;
mod law;
mod pyctl;
mod vecenv;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde_json::Value;
use sosmc::batch::{Cell, Header, Part, Row, Shard, Spec, Status, Variant};
use sosmc::montecarlo::MonteCarlo;
use sosmc::sweep::{Axis, Param, Sweep};
use sosmc::{ControllerKind, Preset, RunOptions, Sample, Scenario};
use std::time::Duration;

fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// Reads a scenario with the core's parser; `None` is the paper's (the
/// built-in default, identical to `assets/scenarios/paper.json`).
fn scenario_of(text: Option<&str>) -> PyResult<Scenario> {
    match text {
        None => Ok(Scenario::default()),
        Some(t) => Scenario::from_json(t).map_err(|e| value_error(e.to_string())),
    }
}

/// `--phi` and `--dt` as the CLI applies them (after the file, so they override it).
fn apply_common(mut sc: Scenario, phi: Option<f64>, dt: Option<f64>) -> Scenario {
    if let Some(phi) = phi {
        sc.controller.gains.boundary_layer = phi;
    }
    if let Some(dt) = dt {
        sc.dt = dt;
    }
    sc
}

/// Re-validates after keyword overrides: a keyword can make a valid scenario
/// invalid (`dt=1e-9` asks for more steps than the core allows).
fn checked(sc: Scenario) -> PyResult<Scenario> {
    sc.validate()
        .map_err(|e| value_error(format!("scenario after keyword arguments: {e}")))?;
    Ok(sc)
}

fn shard_of(shard: Option<(usize, usize)>) -> PyResult<Option<Shard>> {
    shard
        .map(|(i, n)| {
            Shard::parse(&format!("{i}/{n}")).map_err(|e| value_error(format!("shard: {e}")))
        })
        .transpose()
}

/// The paper's scenario file as shipped (`assets/scenarios/paper.json`).
#[pyfunction]
fn paper_json() -> &'static str {
    sosmc::PAPER_SCENARIO_JSON
}

/// Reads scenario JSON text with the core's parser and gives it back whole
/// (every field, in the file's own form); raises `ValueError` with the field
/// and line of what is wrong.
#[pyfunction]
fn normalise(text: &str) -> PyResult<String> {
    Ok(scenario_of(Some(text))?.to_json_pretty())
}

/// The names of the presets, in the core's order.
#[pyfunction]
fn preset_names() -> Vec<&'static str> {
    Preset::ALL.iter().map(|p| p.name()).collect()
}

/// A preset's design as JSON (`{"coefficients": {...}}`, `{"real_poles": [...]}`, …),
/// the form of `controller.placement.x_theta`.
#[pyfunction]
fn preset_json(name: &str) -> PyResult<String> {
    let p = Preset::from_name(name.trim()).map_err(value_error)?;
    serde_json::to_string(&p.design()).map_err(|e| value_error(e.to_string()))
}

/// The known shapes: (name, description), the prototypes first, then each
/// preset's own (`sosmc::control::shape::ShapeName::all`).
#[pyfunction]
fn shape_names() -> Vec<(&'static str, &'static str)> {
    sosmc::control::shape::ShapeName::all()
        .into_iter()
        .map(|n| (n.name(), n.description()))
        .collect()
}

/// A design as JSON (the form of `controller.placement.x_theta`) from a
/// preset (its own, or re-timed to `omega0` keeping its shape) or a shape
/// (`shape_json`: a name as a JSON string, or `{"a2": .., "a1": ..}`) at
/// `omega0`; a preset's name as the shape needs no omega0 (its own speed).
/// Refusals name the keyword: `omega0` ≤ 0 or not finite, an unknown shape,
/// a shape that is not Hurwitz, both or neither of `preset` and `shape`.
#[pyfunction]
#[pyo3(signature = (preset=None, shape_json=None, omega0=None))]
fn design_json(
    preset: Option<&str>,
    shape_json: Option<&str>,
    omega0: Option<f64>,
) -> PyResult<String> {
    use sosmc::control::shape::{self, Shape, ShapeName};
    let kw = |k: &str, e: String| value_error(format!("{k}: {e}"));
    let d = match (preset, shape_json) {
        (Some(_), Some(_)) => {
            return Err(value_error(
                "preset and shape: give one (a preset re-timed keeps its own shape)",
            ));
        }
        (None, None) => return Err(value_error("shape: give a shape or a preset")),
        (Some(p), None) => {
            let p = Preset::from_name(p.trim()).map_err(|e| kw("preset", e))?;
            match omega0 {
                Some(w) => shape::retime(&p.design(), w).map_err(|e| kw("omega0", e))?,
                None => p.design(),
            }
        }
        (None, Some(text)) => {
            let s: Shape = serde_json::from_str(text).map_err(|e| kw("shape", e.to_string()))?;
            let w = match (omega0, s) {
                (Some(w), _) => w,
                (None, Shape::Named(ShapeName::Preset(p))) => shape::omega0(&p.design().cubic()),
                (None, _) => {
                    return Err(value_error(
                        "omega0: needed with a prototype or custom shape (a preset's shape alone flies at its own speed)",
                    ));
                }
            };
            if !(w.is_finite() && w > 0.0) {
                return Err(value_error(format!(
                    "omega0: must be a finite number > 0, got {w}"
                )));
            }
            s.at(w).map_err(|e| kw("shape", e))?
        }
    };
    serde_json::to_string(&d).map_err(|e| value_error(e.to_string()))
}

/// The speed and shape of a design given as JSON (any form the scenario
/// reads, a preset's name as a JSON string too): `{"omega0", "a2", "a1",
/// "names", "coefficients": {"p2", "p1", "p0"}}`. A design that is not
/// Hurwitz has no speed: refused, naming `design`.
#[pyfunction]
fn speed_and_shape_json(design: &str) -> PyResult<String> {
    use sosmc::control::shape;
    let d: sosmc::Design = match serde_json::from_str::<String>(design) {
        Ok(name) => Preset::from_name(name.trim())
            .map_err(|e| value_error(format!("design: {e}")))?
            .design(),
        Err(_) => serde_json::from_str(design).map_err(|e| value_error(format!("design: {e}")))?,
    };
    let c = d.cubic();
    if !c.is_hurwitz() {
        return Err(value_error(format!(
            "design: (p2 {}, p1 {}, p0 {}) is not Hurwitz, so it has no speed or shape",
            c.p2, c.p1, c.p0
        )));
    }
    let [a2, a1] = shape::shape_of(&c);
    Ok(serde_json::json!({
        "omega0": shape::omega0(&c),
        "a2": a2,
        "a1": a1,
        "names": shape::names_of(&c),
        "coefficients": {"p2": c.p2, "p1": c.p1, "p0": c.p0},
    })
    .to_string())
}

/// The CSV header's column names (`sosmc::csv::columns()`), in order.
#[pyfunction]
fn csv_columns() -> Vec<String> {
    sosmc::csv::columns()
}

/// The metric keys of a batch row (`sosmc::batch::metric_keys()`), in order.
#[pyfunction]
fn metric_keys() -> Vec<String> {
    sosmc::batch::metric_keys()
}

/// The trajectory's blocks, with their widths and where each lies in a
/// [`Sample`]: `t`, the 12 states, u, the sliding variables s, the reference,
/// rotor ω², surface coefficients c1…c8, applied u (the CSV's order).
const BLOCKS: [(&str, usize, usize); 8] = [
    ("t", 1, std::mem::offset_of!(Sample, t)),
    ("states", 12, std::mem::offset_of!(Sample, x)),
    ("u", 4, std::mem::offset_of!(Sample, u)),
    ("surfaces", 4, std::mem::offset_of!(Sample, s)),
    ("reference", 4, std::mem::offset_of!(Sample, r)),
    ("omega_sq", 4, std::mem::offset_of!(Sample, omega_sq)),
    ("coefficients", 8, std::mem::offset_of!(Sample, c)),
    ("u_applied", 4, std::mem::offset_of!(Sample, u_applied)),
];

/// A run's samples, kept as the core stored them. numpy reads them in place
/// through [`Block`]'s `__array_interface__`: no copy at all, and no second
/// allocation per run (fresh megabytes per run cost page faults, measured at
/// ~2 ms on the paper run, a third of the simulation).
#[pyclass(module = "sosmc._sosmc", frozen)]
struct Trajectory {
    samples: Box<[Sample]>,
}

/// One block of a [`Trajectory`] (n × width f64, a row per sample, strided by
/// the sample's size), for `numpy.asarray`. The array it gives keeps this
/// object, and so the samples, alive; it is read-only, because the memory is
/// the core's (`.copy()` gives one to change).
#[pyclass(module = "sosmc._sosmc", frozen)]
struct Block {
    owner: Py<Trajectory>,
    width: usize,
    offset: usize,
}

#[pymethods]
impl Block {
    #[getter]
    fn __array_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let samples = &self.owner.get().samples;
        let n = samples.len();
        let stride = std::mem::size_of::<Sample>();
        // Every field of a Sample is an f64 or an array of them: 8-aligned, no padding inside.
        let ptr = samples.as_ptr() as usize + self.offset;
        let d = PyDict::new(py);
        if self.width == 1 {
            d.set_item("shape", (n,))?;
            d.set_item("strides", (stride,))?;
        } else {
            d.set_item("shape", (n, self.width))?;
            d.set_item("strides", (stride, 8))?;
        }
        d.set_item("typestr", "<f8")?;
        d.set_item("data", (ptr, true))?;
        d.set_item("version", 3)?;
        Ok(d)
    }
}

/// One simulation. Returns a dict: `n` samples; `blocks`, a dict name →
/// [`Block`] (`t`, `states`, `u`, `surfaces`, `reference`, `omega_sq`,
/// `coefficients`, `u_applied`) for `numpy.asarray`; `metrics`, `outcome` and `design` as JSON text
/// (serde of the core's types, as `sosmc run --json`); `steps`; `checksum`
/// (16 hex digits) when asked for.
///
/// With `controller` (any object with `update(t, state, reference)`, see
/// [`pyctl`]) that object is the law, in the core's loop, with the
/// interpreter attached; without, the scenario's own law, detached.
#[pyfunction]
#[pyo3(signature = (text, checksum = false, controller = None))]
fn run<'py>(
    py: Python<'py>,
    text: Option<&str>,
    checksum: bool,
    controller: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = RunOptions { checksum };
    // Every step recorded for the chattering spectrum, then thinned back to
    // the scenario's record_every (as `sosmc run` does).
    let (r, chatter) = match controller {
        None => {
            let text = text.map(str::to_owned);
            py.detach(move || {
                let sc = match text {
                    None => Scenario::default(),
                    Some(t) => Scenario::from_json(&t)?,
                };
                sosmc::record::run_analysed(&sc, opts)
            })
            .map_err(|e| value_error(e.to_string()))?
        }
        Some(obj) => {
            let sc = scenario_of(text)?;
            let every = sosmc::record::every_step(&sc);
            let mut law = pyctl::PyLaw::new(obj)?;
            let r = sosmc::run_with_controller(&every, &mut law, opts)
                .map_err(|e| value_error(e.to_string()))?;
            if let Some(e) = law.take_error() {
                return Err(e);
            }
            sosmc::record::analysed(&sc, &every, r)
        }
    };
    result_dict(py, r, Some(&chatter))
}

/// A run's result as the dict [`run`] returns.
/// With `chatter`, `metrics` carries it as `chattering_spectrum`, as in
/// `sosmc run --json`.
fn result_dict<'py>(
    py: Python<'py>,
    r: sosmc::SimResult,
    chatter: Option<&sosmc::spectrum::ChatteringSpectrum>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("n", r.samples.len())?;
    // With sensors, the law's estimate beside each sample (empty without).
    let estimated: Vec<Vec<f64>> = r.estimated.iter().map(|e| e.to_vec()).collect();
    d.set_item("estimated", estimated)?;
    d.set_item("estimation", to_json(&r.estimation))?;
    let owner = Py::new(
        py,
        Trajectory {
            samples: r.samples.into_boxed_slice(),
        },
    )?;
    let blocks = PyDict::new(py);
    for (name, width, offset) in BLOCKS {
        let b = Block {
            owner: owner.clone_ref(py),
            width,
            offset,
        };
        blocks.set_item(name, Py::new(py, b)?)?;
    }
    d.set_item("blocks", blocks)?;
    let mut metrics = serde_json::to_value(&r.metrics).unwrap_or_default();
    if let (Some(c), Some(m)) = (chatter, metrics.as_object_mut()) {
        m.insert(
            "chattering_spectrum".into(),
            serde_json::to_value(c).unwrap_or_default(),
        );
    }
    d.set_item("metrics", to_json(&metrics))?;
    d.set_item("outcome", to_json(&r.outcome))?;
    d.set_item("design", to_json(&r.design))?;
    d.set_item("steps", r.steps)?;
    d.set_item("checksum", r.checksum.map(|c| format!("{c:016x}")))?;
    Ok(d)
}

/// The core's serde form as JSON text. Plain data: serialising cannot fail
/// (a non-finite float becomes null, as in `sosmc run --json`).
fn to_json<T: serde::Serialize + ?Sized>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

/// The realised poles of the scenario's closed loop linearised at hover on
/// `pose` = (x, y, z, ψ) (default: the last waypoint, as `sosmc poles`), as
/// JSON text: `poles` and `modes` (each pole `{"re", "im"}`), `residual`,
/// `at_equilibrium`, `switching_included`, `pose`, and the designed poles of
/// each channel for the SOSMC.
#[pyfunction]
#[pyo3(signature = (text, pose = None))]
fn realised_poles(py: Python<'_>, text: Option<&str>, pose: Option<[f64; 4]>) -> PyResult<String> {
    let sc = scenario_of(text)?;
    let pose = match pose {
        Some(p) => p,
        None => {
            let last = sc.reference.waypoints.last().ok_or_else(|| {
                value_error("reference.waypoints: needs at least one waypoint (or give pose=)")
            })?;
            [last.x, last.y, last.z, last.psi]
        }
    };
    if pose.iter().any(|v| !v.is_finite()) {
        return Err(value_error(
            "pose: must be four finite numbers (x, y, z, psi)",
        ));
    }
    let r = py
        .detach(|| sosmc::realised_poles(&sc, pose))
        .map_err(|e| value_error(e.to_string()))?;
    let designed = sc.controller.kind.has_surfaces().then(|| {
        serde_json::json!({
            "x_theta": sosmc::ChannelDesign::of(&sc.controller.placement.x_theta).poles,
            "y_phi": sosmc::ChannelDesign::of(&sc.controller.placement.y_design()).poles,
        })
    });
    let v = serde_json::json!({
        "controller": sc.controller.kind.name(),
        "pose": pose,
        "poles": r.poles,
        "modes": r.modes,
        "residual": r.residual,
        "at_equilibrium": r.at_equilibrium,
        "switching_included": r.switching_included,
        "stable": r.stable(),
        "designed": designed,
    });
    Ok(v.to_string())
}

/// A batch as the core defines it (`sosmc::batch::Spec`): a list of
/// scenarios, patches onto a base, a Monte Carlo study or a pole sweep.
/// Built (and validated) by `montecarlo_spec`, `sweep_spec`, `list_spec` or
/// `patches_spec`; pickled as its JSON, so it can travel to a Dask worker.
#[pyclass(module = "sosmc._sosmc", name = "Spec", frozen)]
struct PySpec {
    spec: Spec,
}

/// Waits, with the interpreter detached, until `done` hears from the work's
/// thread (or it is gone), waking every 50 ms to let Python see a Ctrl-C:
/// then `interrupt` asks the work to stop (once) and the KeyboardInterrupt
/// is returned, to raise once the work has ended.
fn wait_detached(
    py: Python<'_>,
    done: std::sync::mpsc::Receiver<()>,
    interrupt: &dyn Fn(),
) -> Option<PyErr> {
    let mut seen = None;
    let mut rx = done;
    loop {
        // The receiver is Send, not Sync: it goes into the detached closure and back.
        let (back, woke) = py.detach(move || {
            let woke = rx.recv_timeout(Duration::from_millis(50));
            (rx, woke)
        });
        rx = back;
        if !matches!(woke, Err(std::sync::mpsc::RecvTimeoutError::Timeout)) {
            return seen;
        }
        if seen.is_none()
            && let Err(e) = py.check_signals()
        {
            interrupt();
            seen = Some(e);
        }
    }
}

/// Runs `indices` of `spec` on the pool with the interpreter detached. The
/// calling thread wakes when the pool is done, or every 50 ms to let Python
/// see a Ctrl-C: the pool is then cancelled (runs under way finish) and the
/// KeyboardInterrupt raised, so a long study can be stopped in a notebook.
fn run_indices(
    py: Python<'_>,
    spec: &Spec,
    indices: &[usize],
    threads: usize,
) -> PyResult<Vec<Row>> {
    let progress = sosmc_batch::Progress::new();
    let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
    std::thread::scope(|scope| {
        let progress = &progress;
        let worker = scope.spawn(move || {
            let out = sosmc_batch::run(spec, indices, threads, progress);
            // The receiver only goes away after join: sending cannot fail then.
            let _ = done_tx.send(());
            out
        });
        let interrupt = wait_detached(py, done_rx, &|| progress.cancel());
        let outcome = py
            .detach(|| worker.join())
            .map_err(|_| PyRuntimeError::new_err("a run panicked (a bug in the simulation)"))?;
        match interrupt {
            Some(e) => Err(e),
            None => Ok(outcome.rows),
        }
    })
}

/// A batch's fingerprint when a Python object is its law: the spec's, then
/// the object's qualified type name (`f3a…+python:mylaws.Pd`).
fn python_law_fingerprint(spec_fp: &str, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    let ty = obj.get_type();
    let module = ty.module().map(|m| m.to_string()).unwrap_or_default();
    let name = ty.qualname().map(|n| n.to_string()).unwrap_or_default();
    Ok(format!("{spec_fp}+python:{module}.{name}"))
}

/// The runs `indices` of `spec`, each flown by the Python object `obj` as its
/// law (`sosmc::batch::run_job_with`), in order, with the interpreter
/// attached. The first exception the law raises (Ctrl-C's
/// `KeyboardInterrupt` too) stops the study and is raised.
fn run_indices_with(spec: &Spec, indices: &[usize], obj: &Bound<'_, PyAny>) -> PyResult<Vec<Row>> {
    let mut law = pyctl::PyLaw::new(obj)?;
    let mut rows = Vec::with_capacity(indices.len());
    for &i in indices {
        let Some(job) = spec.job(i) else { continue };
        let row = sosmc::batch::run_job_with(job, &mut law);
        if let Some(e) = law.take_error() {
            return Err(e);
        }
        rows.push(row);
    }
    Ok(rows)
}

#[pymethods]
impl PySpec {
    /// Runs in the whole batch.
    fn __len__(&self) -> usize {
        self.spec.len()
    }

    /// `batch`, `montecarlo` or `sweep`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.spec.kind()
    }

    /// The per-run parameter columns (Monte Carlo draws, sweep cells).
    #[getter]
    fn param_columns(&self) -> Vec<String> {
        self.spec.param_columns()
    }

    /// The batch's fingerprint (spec and crate version).
    #[getter]
    fn fingerprint(&self) -> String {
        self.spec.fingerprint()
    }

    /// The scenario run `index` flies, as JSON text (to run it with
    /// `sosmc.run` for its trajectory); `ValueError` for a refused one.
    fn scenario(&self, index: usize) -> PyResult<String> {
        let job = self.spec.job(index).ok_or_else(|| {
            value_error(format!(
                "index {index} is past the batch's {} runs",
                self.spec.len()
            ))
        })?;
        job.scenario
            .map(|s| s.to_json_pretty())
            .map_err(|e| value_error(e.to_string()))
    }

    /// Runs the whole batch, or with `shard=(i, n)` the i-th (1-based) of n
    /// interleaved slices, on `threads` threads (0: one per core). With
    /// `controller` (an object with `update(t, state, reference)`, as
    /// `sosmc.run` takes) every run is flown by that object instead of its
    /// scenario's law, one after another on this thread (the law is Python);
    /// the part's fingerprint then names the object's type, so that `merge`
    /// never joins it with parts flown by another law.
    #[pyo3(signature = (shard = None, threads = 0, controller = None))]
    fn run(
        &self,
        py: Python<'_>,
        shard: Option<(usize, usize)>,
        threads: usize,
        controller: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyPart> {
        let shard = shard_of(shard)?;
        let indices: Vec<usize> = match shard {
            Some(s) => s.indices(self.spec.len()).collect(),
            None => (0..self.spec.len()).collect(),
        };
        let mut batch = self.spec.header(shard);
        let rows = match controller {
            None => run_indices(py, &self.spec, &indices, threads)?,
            Some(obj) => {
                batch.fingerprint = python_law_fingerprint(&batch.fingerprint, obj)?;
                run_indices_with(&self.spec, &indices, obj)?
            }
        };
        Ok(PyPart {
            part: Part { batch, rows },
        })
    }

    /// The spec as JSON (what pickling sends).
    fn to_json(&self) -> String {
        to_json(&self.spec)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let f = py.import("sosmc._sosmc")?.getattr("spec_from_json")?;
        PyTuple::new(py, [f, PyTuple::new(py, [self.to_json()])?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "<sosmc Spec {} of {} runs>",
            self.spec.kind(),
            self.spec.len()
        )
    }
}

/// Reads a spec back from its JSON (unpickling).
#[pyfunction]
fn spec_from_json(text: &str) -> PyResult<PySpec> {
    let spec: Spec = serde_json::from_str(text).map_err(|e| value_error(format!("spec: {e}")))?;
    Ok(PySpec { spec })
}

/// A batch's rows (all, or one shard's) with its header: `sosmc::batch::Part`.
#[pyclass(module = "sosmc._sosmc", name = "Part", frozen)]
struct PyPart {
    part: Part,
}

fn cell_to_py<'py>(py: Python<'py>, c: Cell) -> PyResult<Bound<'py, PyAny>> {
    Ok(match c {
        Cell::Value(v) => v.into_pyobject(py)?.into_any(),
        Cell::Never => "never".into_pyobject(py)?.into_any(),
        Cell::Absent => py.None().into_bound(py),
    })
}

fn cell_from_py(v: &Bound<'_, PyAny>) -> PyResult<Cell> {
    if v.is_none() {
        return Ok(Cell::Absent);
    }
    if let Ok(s) = v.extract::<String>() {
        return Cell::parse(&s)
            .ok_or_else(|| value_error(format!("a metric `{s}` is neither a number nor `never`")));
    }
    Ok(Cell::Value(v.extract::<f64>()?))
}

#[pymethods]
impl PyPart {
    fn __len__(&self) -> usize {
        self.part.rows.len()
    }

    /// The header (`sosmc::batch::Header`) as JSON text.
    fn header_json(&self) -> String {
        to_json(&self.part.batch)
    }

    /// The distributions per group (`sosmc::batch::summarise`) as JSON text.
    fn summary_json(&self) -> String {
        to_json(&self.part.summary())
    }

    /// One dict per run, keyed by the CSV's columns: `run`, `group`, the
    /// parameters, `status`, `stopped_at`, every metric (a float, `"never"`
    /// for a step that never settled, None for nothing to measure), `reason`.
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let h = &self.part.batch;
        let list = PyList::empty(py);
        for r in &self.part.rows {
            let d = PyDict::new(py);
            d.set_item("run", r.run)?;
            d.set_item("group", &r.group)?;
            for (k, v) in h.params.iter().zip(&r.params) {
                d.set_item(k, *v)?;
            }
            d.set_item("status", r.status.name())?;
            d.set_item("stopped_at", r.stopped_at)?;
            for (k, c) in h.metrics.iter().zip(&r.metrics) {
                d.set_item(k, cell_to_py(py, *c)?)?;
            }
            d.set_item("reason", &r.reason)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The CSV text `sosmc montecarlo/sweep/batch --csv PATH` writes, byte
    /// for byte: a plain table (pandas reads it as it is).
    fn to_csv(&self) -> String {
        self.part.to_csv()
    }

    /// The text of the CSV's sidecar `PATH.json` (`{"batch": header}`), which
    /// `sosmc merge` reads beside each CSV part.
    fn csv_sidecar(&self) -> String {
        self.part.csv_sidecar()
    }

    /// The JSON text `--json PATH` writes (header, rows, summary).
    fn to_json(&self) -> String {
        self.part.to_json()
    }

    /// Whether the part holds every run its header promises.
    fn is_complete(&self) -> bool {
        self.part.is_complete()
    }

    fn __eq__(&self, other: PyRef<'_, PyPart>) -> bool {
        self.part == other.part
    }

    /// Pickled as (header JSON, rows as plain tuples): exact for every f64,
    /// non-finite ones included (JSON would turn those into null).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rows = PyList::empty(py);
        for r in &self.part.rows {
            let metrics = PyList::empty(py);
            for c in &r.metrics {
                metrics.append(cell_to_py(py, *c)?)?;
            }
            let t = (
                r.run,
                &r.group,
                r.params.clone(),
                r.status.name(),
                r.stopped_at,
                &r.reason,
                metrics,
            )
                .into_pyobject(py)?;
            rows.append(t)?;
        }
        let f = py.import("sosmc._sosmc")?.getattr("part_from_state")?;
        let args = PyTuple::new(
            py,
            [
                self.header_json().into_pyobject(py)?.into_any(),
                rows.into_any(),
            ],
        )?;
        PyTuple::new(py, [f, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let h = &self.part.batch;
        format!(
            "<sosmc Part {} of {} rows{}>",
            h.kind,
            self.part.rows.len(),
            h.shard.map(|s| format!(", shard {s}")).unwrap_or_default()
        )
    }
}

/// Rebuilds a part from what `Part.__reduce__` gave (unpickling).
#[pyfunction]
fn part_from_state(header: &str, rows: &Bound<'_, PyList>) -> PyResult<PyPart> {
    let batch: Header =
        serde_json::from_str(header).map_err(|e| value_error(format!("part header: {e}")))?;
    let mut out = Vec::with_capacity(rows.len());
    for item in rows.iter() {
        let (run, group, params, status, stopped_at, reason, metrics): (
            usize,
            String,
            Vec<f64>,
            String,
            Option<f64>,
            String,
            Bound<'_, PyList>,
        ) = item.extract()?;
        let status = Status::from_name(&status)
            .ok_or_else(|| value_error(format!("unknown status `{status}`")))?;
        let metrics = metrics
            .iter()
            .map(|m| cell_from_py(&m))
            .collect::<PyResult<Vec<_>>>()?;
        out.push(Row {
            run,
            group,
            params,
            status,
            stopped_at,
            reason,
            metrics,
        });
    }
    Ok(PyPart {
        part: Part { batch, rows: out },
    })
}

/// Joins the shard parts of one batch into the whole (`sosmc::batch::merge`):
/// refuses parts of different batches, a shard given twice, one missing or short.
#[pyfunction]
fn merge(parts: Vec<PyRef<'_, PyPart>>) -> PyResult<PyPart> {
    let named = parts
        .iter()
        .map(|p| {
            let name = p
                .part
                .batch
                .shard
                .map_or_else(|| "whole batch".to_string(), |s| format!("shard {s}"));
            (name, p.part.clone())
        })
        .collect();
    let part = sosmc::batch::merge(named).map_err(value_error)?;
    Ok(PyPart { part })
}

/// The keywords of `sosmc.montecarlo` (the CLI's flags), one dict: the
/// scenario's JSON text (None: the paper's), then as `sosmc montecarlo`.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct MonteCarloOptions {
    scenario: Option<String>,
    runs: usize,
    spread: f64,
    seed: u64,
    presets: Vec<String>,
    controllers: Vec<String>,
    wind: f64,
    vary_noise: bool,
    phi: Option<f64>,
    dt: Option<f64>,
    /// ± % of each rotor's τ (`--motor-tau-spread`).
    motor_tau_spread: f64,
    /// Largest extra delay drawn, s (`--delay-spread`).
    delay_spread: f64,
    /// ± % of the sensors' noises (`--sensor-noise-spread`).
    sensor_noise_spread: f64,
    /// ± % of the control period (`--control-rate-spread`).
    control_rate_spread: f64,
}

/// A Monte Carlo study built as `sosmc montecarlo` builds it: the base
/// scenario (the paper's without one) with `phi`/`dt`; the variants are each
/// preset (the SOSMC with those poles), then each controller kind (with the
/// scenario's own design), or the scenario as it is.
#[pyfunction]
fn montecarlo_spec(options: MonteCarloOptions) -> PyResult<PySpec> {
    let MonteCarloOptions {
        scenario,
        runs,
        spread,
        seed,
        presets,
        controllers,
        wind,
        vary_noise,
        phi,
        dt,
        motor_tau_spread,
        delay_spread,
        sensor_noise_spread,
        control_rate_spread,
    } = options;
    let scenario = scenario.as_deref();
    let base = apply_common(scenario_of(scenario)?, phi, dt);
    let mut variants = Vec::new();
    for name in &presets {
        let p = Preset::from_name(name.trim()).map_err(|e| value_error(format!("presets: {e}")))?;
        let mut sc = base.clone().with_preset(p);
        sc.controller.kind = ControllerKind::Sosmc;
        variants.push(Variant {
            name: p.name().to_string(),
            scenario: sc,
        });
    }
    for name in &controllers {
        let k = ControllerKind::from_name(name.trim())
            .map_err(|e| value_error(format!("controllers: {e}")))?;
        let mut sc = base.clone();
        sc.controller.kind = k;
        variants.push(Variant {
            name: k.name().to_string(),
            scenario: sc,
        });
    }
    if variants.is_empty() {
        variants.push(Variant {
            name: base.name.clone(),
            scenario: base,
        });
    }
    for (i, x) in variants.iter().enumerate() {
        if variants[..i].iter().any(|y| y.name == x.name) {
            return Err(value_error(format!("`{}` is given twice", x.name)));
        }
    }
    for v in &mut variants {
        v.scenario = checked(v.scenario.clone())?;
    }
    let mut mc = MonteCarlo::new(runs, spread, seed, variants);
    mc.wind = wind;
    mc.vary_noise = vary_noise;
    mc.motor_tau_pct = motor_tau_spread;
    mc.delay_spread = delay_spread;
    mc.sensor_noise_pct = sensor_noise_spread;
    mc.control_period_pct = control_rate_spread;
    mc.validate().map_err(|(setting, msg)| {
        // Name the keyword, not the CLI's flag.
        let setting = match setting {
            "motor-tau-spread" => "motor_tau_spread",
            "delay-spread" => "delay_spread",
            "sensor-noise-spread" => "sensor_noise_spread",
            "control-rate-spread" => "control_rate_spread",
            other => other,
        };
        value_error(format!("{setting}: {msg}"))
    })?;
    Ok(PySpec {
        spec: Spec::MonteCarlo(mc),
    })
}

/// A pole-grid sweep built as `sosmc sweep` builds it: axes `x` and `y` as
/// `NAME=FROM:TO:COUNT`, `hold` as (name, value) pairs, the base design from
/// `preset` or the scenario; the SOSMC flies every cell.
#[pyfunction]
#[pyo3(signature = (scenario, x, y, hold, preset, phi, dt))]
fn sweep_spec(
    scenario: Option<&str>,
    x: &str,
    y: &str,
    hold: Vec<(String, f64)>,
    preset: Option<&str>,
    phi: Option<f64>,
    dt: Option<f64>,
) -> PyResult<PySpec> {
    let x = Axis::parse(x).map_err(|e| value_error(format!("x: {e}")))?;
    let y = Axis::parse(y).map_err(|e| value_error(format!("y: {e}")))?;
    let hold = hold
        .into_iter()
        .map(|(name, v)| {
            let p = Param::from_name(name.trim()).map_err(|e| value_error(format!("hold: {e}")))?;
            if !v.is_finite() {
                return Err(value_error(format!(
                    "hold: {name} must be a finite number, got {v}"
                )));
            }
            Ok((p, v))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let mut base = apply_common(scenario_of(scenario)?, phi, dt);
    if let Some(name) = preset {
        let p = Preset::from_name(name.trim()).map_err(|e| value_error(format!("preset: {e}")))?;
        base = base.with_preset(p);
    }
    base.controller.kind = ControllerKind::Sosmc;
    let sw = Sweep {
        base: checked(base)?,
        x,
        y,
        hold,
    };
    sw.validate()
        .map_err(|(setting, msg)| value_error(format!("{setting}: {msg}")))?;
    Ok(PySpec {
        spec: Spec::Sweep(Box::new(sw)),
    })
}

/// A list of named scenarios (JSON texts), each run once, as `sosmc batch
/// FILE...`: one that does not parse refuses the whole batch, naming it.
#[pyfunction]
#[pyo3(signature = (items, phi, dt))]
fn list_spec(
    py: Python<'_>,
    items: Vec<(String, String)>,
    phi: Option<f64>,
    dt: Option<f64>,
) -> PyResult<PySpec> {
    let parsed = py.detach(|| {
        items
            .iter()
            .enumerate()
            .map(|(i, (name, text))| {
                Scenario::from_json(text)
                    .map(|sc| Variant {
                        name: name.clone(),
                        scenario: apply_common(sc, phi, dt),
                    })
                    .map_err(|e| format!("scenarios[{i}] (`{name}`): {e}"))
            })
            .collect::<Result<Vec<_>, String>>()
    });
    Ok(PySpec {
        spec: Spec::List(parsed.map_err(value_error)?),
    })
}

/// A base scenario and merge patches (JSON texts), as `sosmc batch --patches`:
/// a patch the scenario refuses is an `invalid` row, not an error.
#[pyfunction]
#[pyo3(signature = (base, patches, phi, dt))]
fn patches_spec(
    base: Option<&str>,
    patches: Vec<(String, String)>,
    phi: Option<f64>,
    dt: Option<f64>,
) -> PyResult<PySpec> {
    let base = checked(apply_common(scenario_of(base)?, phi, dt))?;
    let patches = patches
        .into_iter()
        .enumerate()
        .map(
            |(i, (name, text))| match serde_json::from_str::<Value>(&text) {
                Ok(v @ Value::Object(_)) => Ok((name, v)),
                Ok(other) => Err(value_error(format!(
                    "patches[{i}]: a patch is a JSON object, not {other}"
                ))),
                Err(e) => Err(value_error(format!("patches[{i}]: {e}"))),
            },
        )
        .collect::<PyResult<Vec<_>>>()?;
    if patches.is_empty() {
        return Err(value_error("patches: holds no patches"));
    }
    Ok(PySpec {
        spec: Spec::Patches {
            base: Box::new(base),
            patches,
        },
    })
}

/// The keywords of `sosmc.optimize` (the CLI's flags), one dict: the
/// scenario's JSON text (None: the paper's), the cost (None: the core's
/// default) and `weights` as `NAME=W,...`, the start presets' names, the
/// form's name, then as `sosmc optimize`.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct OptimizeOptions {
    scenario: Option<String>,
    cost: Option<String>,
    weights: Option<String>,
    start: Vec<String>,
    starts: usize,
    robust: Option<usize>,
    spread: f64,
    seed: u64,
    max_evals: usize,
    form: String,
    max_pole: f64,
    min_zeta: f64,
    min_decay: f64,
    phi: Option<f64>,
    dt: Option<f64>,
    threads: usize,
    /// `--omega0 W`: the optimum shape at this fixed speed instead of the poles.
    omega0: Option<f64>,
    /// `--fastest`: the fastest design of every shape within the bounds.
    fastest: bool,
    /// `--max-tilt`, `--realisable`, `--settled`: the hard constraints of
    /// either question (refused without one of them).
    max_tilt: Option<f64>,
    realisable: bool,
    settled: bool,
}

/// Which of the three searches `sosmc.optimize` runs, as the CLI's flags
/// pick it: the poles for a cost (no question), the optimum shape at a fixed
/// ω0 (`omega0=W`), or the fastest design within the bounds (`fastest=True`).
enum Question {
    Poles,
    ShapeAt(Box<sosmc::shape_search::ShapeSearch>),
    Fastest(sosmc::fastest::Bounds),
}

/// The question the keywords ask, checked as the CLI checks its flags
/// (ValueError naming the keyword): `omega0` and `fastest` exclude each
/// other, ω0 is finite and > 0, the constraints are valid and only asked
/// with one of the two questions (the poles' search has a region instead).
fn question_of(
    p: &sosmc::optimize::Problem,
    omega0: Option<f64>,
    fastest: bool,
    constraints: sosmc::fastest::Constraints,
) -> PyResult<Question> {
    constraints
        .validate()
        .map_err(|(k, m)| value_error(format!("{}: {m}", k.replace('-', "_"))))?;
    match (omega0, fastest) {
        (Some(_), true) => Err(value_error(
            "fastest: cannot be combined with omega0 (one question at a time)",
        )),
        (Some(w), false) if !(w.is_finite() && w > 0.0) => Err(value_error(format!(
            "omega0: must be a finite speed > 0 rad/s, got {w}"
        ))),
        (Some(w), false) => Ok(Question::ShapeAt(Box::new(
            sosmc::shape_search::ShapeSearch {
                base: p.base.clone(),
                omega0: w,
                cost: p.cost.clone(),
                max_evals: p.max_evals,
                constraints,
            },
        ))),
        (None, true) => Ok(Question::Fastest(sosmc::fastest::Bounds::of(&constraints))),
        (None, false) if !constraints.none() => {
            let k = if constraints.max_tilt.is_some() {
                "max_tilt"
            } else if constraints.realisable {
                "realisable"
            } else {
                "settled"
            };
            Err(value_error(format!(
                "{k}: a hard constraint of omega0= or fastest=True; the poles' search has \
                 max_pole, min_zeta and min_decay instead"
            )))
        }
        (None, false) => Ok(Question::Poles),
    }
}

/// `sosmc optimize` from Python: Nelder–Mead over the x–θ poles (y–φ
/// linked) from the presets, inside the region Re p ≤ −min_decay,
/// ζ ≥ min_zeta, |p| ≤ max_pole, minimising `cost` (the core's default when
/// None) with `weights` set on it (`NAME=W,...`), optionally the mean over a
/// Monte Carlo set of `robust` plants. Returns the JSON text of
/// `optimize --json` (the core's `optimize::summary_json`). The search runs
/// with the interpreter detached; Ctrl-C stops it after the evaluation
/// under way and raises KeyboardInterrupt.
#[pyfunction]
fn optimize_json(py: Python<'_>, options: OptimizeOptions) -> PyResult<String> {
    let OptimizeOptions {
        scenario,
        cost,
        weights,
        start,
        starts,
        robust,
        spread,
        seed,
        max_evals,
        form,
        max_pole,
        min_zeta,
        min_decay,
        phi,
        dt,
        threads,
        omega0,
        fastest,
        max_tilt,
        realisable,
        settled,
    } = options;
    let (scenario, form) = (scenario.as_deref(), form.as_str());
    use sosmc::optimize::{Form, Settings, optimize, summary_json};
    use std::sync::atomic::{AtomicBool, Ordering};
    let base = checked(apply_common(scenario_of(scenario)?, phi, dt))?;
    let start = start
        .iter()
        .map(|n| Preset::from_name(n.trim()).map_err(|e| value_error(format!("start: {e}"))))
        .collect::<PyResult<Vec<_>>>()?;
    let form = Form::from_name(form).map_err(|e| value_error(format!("form: {e}")))?;
    let p = Settings {
        cost,
        weights,
        start,
        starts,
        robust,
        spread_pct: spread,
        seed,
        max_evals,
        form,
        max_pole,
        min_zeta,
        min_decay,
    }
    .problem(base)
    .map_err(|(what, why)| value_error(format!("{}: {why}", what.replace('-', "_"))))?;
    let constraints = sosmc::fastest::Constraints {
        max_tilt,
        realisable,
        settled,
    };
    let question = question_of(&p, omega0, fastest, constraints)?;
    let stop = AtomicBool::new(false);
    let progress = sosmc_batch::Progress::new();
    let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
    let (p, stop, progress, question) = (&p, &stop, &progress, &question);
    std::thread::scope(|scope| {
        let worker = scope.spawn(move || {
            let runner = sosmc_batch::runner(threads, progress);
            let out = match question {
                Question::Poles => {
                    let t0 = std::time::Instant::now();
                    let found = optimize(p, &runner, &mut |_| !stop.load(Ordering::Relaxed));
                    let seconds = t0.elapsed().as_secs_f64();
                    sosmc::run(&p.scenario(found.best.design))
                        .map(|flown| summary_json(p, &found, &flown, seconds).to_string())
                        .map_err(|e| e.to_string())
                }
                Question::ShapeAt(s) => sosmc::shape_search::optimum_shape(s, &runner)
                    .and_then(|found| sosmc::shape_search::summary_json(s, &found))
                    .map(|v| v.to_string())
                    .map_err(|e| format!("omega0: {e}")),
                Question::Fastest(b) => {
                    let r = sosmc::fastest::Range::default();
                    sosmc::fastest::fastest(&p.base, &sosmc::fastest::all_shapes(), b, &r, &runner)
                        .map(|found| sosmc::fastest::summary_json(b, &r, &found).to_string())
                        .map_err(|e| format!("fastest: {e}"))
                }
            };
            let _ = done_tx.send(());
            out
        });
        let interrupt = wait_detached(py, done_rx, &|| {
            stop.store(true, Ordering::Relaxed);
            progress.cancel();
        });
        let out = py.detach(|| worker.join()).map_err(|_| {
            PyRuntimeError::new_err("the search panicked (a bug in the simulation)")
        })?;
        match interrupt {
            Some(e) => Err(e),
            None => out.map_err(value_error),
        }
    })
}

#[pyfunction]
fn default_threads() -> usize {
    sosmc_batch::default_threads()
}

#[pymodule]
fn _sosmc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STATE_NAMES", sosmc::state::STATE_NAMES.to_vec())?;
    m.add_class::<PySpec>()?;
    m.add_class::<PyPart>()?;
    m.add_class::<Trajectory>()?;
    m.add_class::<Block>()?;
    m.add_class::<vecenv::VecEnvCore>()?;
    m.add_class::<law::Law>()?;
    m.add_function(wrap_pyfunction!(paper_json, m)?)?;
    m.add_function(wrap_pyfunction!(normalise, m)?)?;
    m.add_function(wrap_pyfunction!(preset_names, m)?)?;
    m.add_function(wrap_pyfunction!(preset_json, m)?)?;
    m.add_function(wrap_pyfunction!(csv_columns, m)?)?;
    m.add_function(wrap_pyfunction!(shape_names, m)?)?;
    m.add_function(wrap_pyfunction!(design_json, m)?)?;
    m.add_function(wrap_pyfunction!(speed_and_shape_json, m)?)?;
    m.add_function(wrap_pyfunction!(metric_keys, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(realised_poles, m)?)?;
    m.add_function(wrap_pyfunction!(spec_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(part_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo_spec, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_spec, m)?)?;
    m.add_function(wrap_pyfunction!(list_spec, m)?)?;
    m.add_function(wrap_pyfunction!(patches_spec, m)?)?;
    m.add_function(wrap_pyfunction!(optimize_json, m)?)?;
    m.add_function(wrap_pyfunction!(default_threads, m)?)?;
    m.add_function(wrap_pyfunction!(export::export_design, m)?)?;
    Ok(())
}
