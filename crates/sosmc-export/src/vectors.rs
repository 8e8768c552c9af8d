//! Test vectors: (time, state, reference with derivatives) → (u, ω² demand)
//! written by the f64 core, checked against the firmware law natively, through
//! the C ABI and on the emulated MCU (`crates/sosmc-fw-c/examples/c/vectors.c`).
//!
//! The inputs are rounded to f32 *before* the core evaluates them, and written
//! exactly (the f32's value in full, which strtof reads back as that f32): the f32 firmware reads
//! exactly the inputs the core used, so a difference is the firmware's
//! arithmetic alone (held to [`crate::tolerance`]).
//!
//! File: `#` lines (metadata: `format`, `scenario`, `design`, `law`, `rows`, …),
//! then one line of column names ([`COLUMNS`]), then one row of 33 numbers per
//! line. A file whose header or rows do not match is refused naming the line.

use sosmc::control::input;
use sosmc::mixer::omega_sq;
use sosmc::noise::Pcg32;
use sosmc::reference::RefSample;
use sosmc::state::Trig;
use sosmc::{Controller, ControllerKind, Pid, Scenario, Sosmc};
use sosmc_fw::{Config, Input, Real, Reference};

use crate::tolerance::{omega_sq_tolerance, u_tolerance};

/// The format tag of the first metadata line.
pub const FORMAT: &str = "sosmc-fw-vectors/1";

/// The column names, in order: time, the 12 states, the reference's position,
/// velocity and acceleration of (x, y, z, ψ), then u1…u4 and ω1²…ω4².
pub const COLUMNS: [&str; 33] = [
    "t", "phi", "dphi", "theta", "dtheta", "psi", "dpsi", "x", "dx", "y", "dy", "z", "dz", "xd",
    "yd", "zd", "psid", "vxd", "vyd", "vzd", "dpsid", "axd", "ayd", "azd", "ddpsid", "u1", "u2",
    "u3", "u4", "w1", "w2", "w3", "w4",
];

/// One vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// The row's line in its file (1-based; 0 when not read from a file).
    pub line: usize,
    pub t: f64,
    pub x: [f64; 12],
    pub r: RefSample,
    pub u: [f64; 4],
    pub omega_sq: [f64; 4],
}

/// A file's rows and metadata.
#[derive(Clone, Debug, PartialEq)]
pub struct Vectors {
    pub scenario: String,
    pub rows: Vec<Row>,
}

fn f32_round(v: f64) -> f64 {
    f64::from(v as f32)
}

/// The core's command at a row's inputs (the scenario's controller, PID integrals at zero).
fn core_command(sc: &Scenario, x: &[f64; 12], r: &RefSample) -> [f64; 4] {
    let c = &sc.controller;
    let trig = Trig::of(x);
    let inp = input(x, &trig, r);
    match c.kind {
        ControllerKind::Sosmc => Sosmc::new(&c.model, c.gains, c.placement).compute(&inp).u,
        ControllerKind::Pid => Pid::new(&c.model, c.pid).compute(&inp).u,
        ControllerKind::SuperTwisting => {
            sosmc::SuperTwisting::new(&c.model, c.gains, c.placement, c.super_twisting)
                .compute(&inp)
                .u
        }
    }
}

/// Writes `around` vectors near the scenario's own run (its recorded states,
/// perturbed) and `extremes` at and beyond the run's peaks (each state up to
/// 1.5 times the largest magnitude the run reached, tilts up to 0.9 rad), with
/// reference derivatives drawn too. Deterministic in `seed`.
pub fn generate(
    sc: &Scenario,
    source: &str,
    around: usize,
    extremes: usize,
    seed: u64,
) -> Result<String, String> {
    if let Some(why) = crate::firmware_lacks(sc) {
        return Err(why);
    }
    let run = sosmc::run(sc).map_err(|e| e.to_string())?;
    if run.samples.is_empty() {
        return Err("the scenario's run recorded no samples".into());
    }
    let mut peak = [0.0f64; 12];
    for s in &run.samples {
        for i in 0..12 {
            peak[i] = peak[i].max(s.x[i].abs());
        }
    }
    let mut rng = Pcg32::new(seed, 0);
    let mut uni = move || 2.0 * rng.next_f64() - 1.0;
    let mut rows = Vec::with_capacity(around + extremes);
    let n = run.samples.len();
    for k in 0..around {
        let s = &run.samples[(k * n) / around.max(1)];
        // Small perturbations: angles 0.02 rad, rates 0.1 rad/s, positions and velocities 0.05.
        let x: [f64; 12] = std::array::from_fn(|i| {
            let d = match i {
                0 | 2 | 4 => 0.02,
                1 | 3 | 5 => 0.1,
                _ => 0.05,
            };
            s.x[i] + d * uni()
        });
        let r = RefSample {
            pos: s.r,
            vel: std::array::from_fn(|_| 0.1 * uni()),
            acc: std::array::from_fn(|_| 0.1 * uni()),
        };
        rows.push((s.t, x, r));
    }
    for k in 0..extremes {
        let s = &run.samples[(k * 7919) % n];
        let x: [f64; 12] = std::array::from_fn(|i| {
            let lim = match i {
                0 | 2 => (1.5 * peak[i]).clamp(0.05, 0.9),
                4 => (1.5 * peak[i]).max(0.1),
                _ => (1.5 * peak[i]).max(0.1),
            };
            // Every fourth extreme row sits at the peak itself, the others anywhere up to it.
            if k % 4 == 0 {
                lim * uni().signum()
            } else {
                lim * uni()
            }
        });
        let r = RefSample {
            pos: s.r,
            vel: std::array::from_fn(|_| 0.5 * uni()),
            acc: std::array::from_fn(|_| 0.5 * uni()),
        };
        rows.push((s.t, x, r));
    }
    let m = &sc.controller.model;
    let mut out = String::new();
    out.push_str("# sosmc-fw test vectors: the f64 core's command at each row's inputs\n");
    out.push_str(&format!("# format: {FORMAT}\n"));
    out.push_str(&format!("# scenario: {}\n", sc.name));
    out.push_str(&format!("# design: {source}\n"));
    out.push_str(&format!("# law: {}\n", sc.controller.kind.name()));
    out.push_str(&format!("# rows: {}\n", rows.len()));
    out.push_str("# inputs are f32 values written exactly (strtof reads the same f32); u and w (ω² = M⁻¹u with the controller model's b, k) are f64\n");
    out.push_str("# tolerance: |u_i - u_i(file)| <= F_i * 2^-24 * (1 + |u_i(file)|), F = 512 8192 8192 512 (sosmc_export::tolerance)\n");
    out.push_str(&COLUMNS.join(" "));
    out.push('\n');
    for (t, x, r) in rows {
        let x = x.map(f32_round);
        let r = RefSample {
            pos: r.pos.map(f32_round),
            vel: r.vel.map(f32_round),
            acc: r.acc.map(f32_round),
        };
        let u = core_command(sc, &x, &r);
        let w = omega_sq(m.b, m.k, &u);
        let mut line: Vec<String> = vec![format!("{:?}", t as f32)];
        // The f32 values in full (17 digits): exact as f64, and strtof gives the same f32 back.
        line.extend(
            x.iter()
                .chain(&r.pos)
                .chain(&r.vel)
                .chain(&r.acc)
                .map(|v| format!("{v:?}")),
        );
        line.extend(u.iter().chain(&w).map(|v| format!("{v:?}")));
        out.push_str(&line.join(" "));
        out.push('\n');
    }
    Ok(out)
}

/// Reads a vector file; refuses a header or a row that does not match, naming the line.
pub fn parse(text: &str) -> Result<Vectors, String> {
    let mut scenario = None;
    let mut declared_rows = None;
    let mut format_seen = false;
    let mut header_seen = false;
    let mut rows = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        if let Some(meta) = l.strip_prefix('#') {
            if header_seen {
                return Err(format!("line {line}: a `#` line after the column names"));
            }
            let meta = meta.trim();
            if let Some(v) = meta.strip_prefix("format:") {
                if v.trim() != FORMAT {
                    return Err(format!(
                        "line {line}: format `{}`, expected `{FORMAT}`",
                        v.trim()
                    ));
                }
                format_seen = true;
            } else if let Some(v) = meta.strip_prefix("scenario:") {
                scenario = Some(v.trim().to_string());
            } else if let Some(v) = meta.strip_prefix("rows:") {
                declared_rows =
                    Some(v.trim().parse::<usize>().map_err(|_| {
                        format!("line {line}: rows: `{}` is not a count", v.trim())
                    })?);
            }
            continue;
        }
        if !header_seen {
            if !format_seen {
                return Err(format!(
                    "line {line}: no `# format: {FORMAT}` line before the column names"
                ));
            }
            let names: Vec<&str> = l.split_whitespace().collect();
            if names != COLUMNS {
                return Err(format!(
                    "line {line}: the column names do not match: expected `{}`",
                    COLUMNS.join(" ")
                ));
            }
            header_seen = true;
            continue;
        }
        let fields: Vec<&str> = l.split_whitespace().collect();
        if fields.len() != COLUMNS.len() {
            return Err(format!(
                "line {line}: {} numbers, the header has {} columns",
                fields.len(),
                COLUMNS.len()
            ));
        }
        let mut v = [0.0f64; 33];
        for (j, f) in fields.iter().enumerate() {
            v[j] = f
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    format!(
                        "line {line}, column {}: `{f}` is not a finite number",
                        COLUMNS[j]
                    )
                })?;
        }
        let a4 = |o: usize| [v[o], v[o + 1], v[o + 2], v[o + 3]];
        rows.push(Row {
            line,
            t: v[0],
            x: std::array::from_fn(|i| v[1 + i]),
            r: RefSample {
                pos: a4(13),
                vel: a4(17),
                acc: a4(21),
            },
            u: a4(25),
            omega_sq: a4(29),
        });
    }
    if !header_seen {
        return Err("no column names: not a vector file".into());
    }
    if let Some(n) = declared_rows
        && n != rows.len()
    {
        return Err(format!(
            "`# rows: {n}` but the file has {} rows",
            rows.len()
        ));
    }
    Ok(Vectors {
        scenario: scenario.unwrap_or_default(),
        rows,
    })
}

/// The outcome of checking a file against a firmware configuration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Check {
    pub rows: usize,
    /// (line, what) of each row outside its tolerance (the first 20).
    pub failures: Vec<(usize, String)>,
    pub failed: usize,
    /// The largest |Δ|/tolerance seen per output (u1…u4, then ω² as one).
    pub worst: [f64; 5],
}

impl Check {
    pub fn passed(&self) -> bool {
        self.failed == 0 && self.rows > 0
    }
}

/// Runs the firmware law (in `F`, reset before each row) on every row and holds
/// it to the file's command within the tolerance.
pub fn check<F: Real>(v: &Vectors, cfg: Config<F>) -> Result<Check, String> {
    let mut ctl = sosmc_fw::Controller::new(cfg).map_err(|e| {
        format!(
            "configuration refused: {}: {}",
            e.field.to_str().unwrap_or("?"),
            e.problem
        )
    })?;
    let (b, k) = (cfg.model.b.to_f64(), cfg.model.k.to_f64());
    let mut c = Check {
        rows: v.rows.len(),
        ..Check::default()
    };
    for row in &v.rows {
        ctl.reset();
        let o = ctl.step(&Input {
            x: row.x.map(F::of),
            r: Reference {
                pos: row.r.pos.map(F::of),
                vel: row.r.vel.map(F::of),
                acc: row.r.acc.map(F::of),
            },
        });
        let mut bad = Vec::new();
        if o.status & sosmc_fw::status::HELD != 0 {
            bad.push(format!("status {} (held)", o.status));
        }
        for i in 0..4 {
            let d = (o.u[i].to_f64() - row.u[i]).abs();
            let tol = u_tolerance(i, row.u[i]);
            c.worst[i] = c.worst[i].max(d / tol);
            // A NaN difference fails too.
            if d.is_nan() || d > tol {
                bad.push(format!(
                    "u{} = {} against {} (|Δ| {d:.3e} > {tol:.3e})",
                    i + 1,
                    o.u[i].to_f64(),
                    row.u[i]
                ));
            }
        }
        let tol_w = omega_sq_tolerance(&row.u, b, k);
        for i in 0..4 {
            let d = (o.omega_sq[i].to_f64() - row.omega_sq[i]).abs();
            c.worst[4] = c.worst[4].max(d / tol_w);
            if d.is_nan() || d > tol_w {
                bad.push(format!(
                    "w{} = {} against {} (|Δ| {d:.3e} > {tol_w:.3e})",
                    i + 1,
                    o.omega_sq[i].to_f64(),
                    row.omega_sq[i]
                ));
            }
        }
        if !bad.is_empty() {
            c.failed += 1;
            if c.failures.len() < 20 {
                c.failures.push((row.line, bad.join("; ")));
            }
        }
    }
    Ok(c)
}
