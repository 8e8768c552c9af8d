//! `sosmc sweep`: one full run per cell of a grid over two parameters of the
//! x–θ polynomial, or of the loop (control rate, delay, motor τ); a CSV row
//! per cell, and the grid of one metric on the terminal.

use crate::args::SweepArgs;
use crate::exit::{BadInput, emit};
use crate::overrides;
use crate::study::{self, Outputs};
use crate::table::Table;
use sosmc::batch::{Cell, Part, Row, Spec, Status, metric_keys};
use sosmc::cost::Cost;
use sosmc::sweep::Sweep;

/// What colours the grid: one metric, or the weighted cost.
pub enum Measure {
    Metric(usize, String),
    Cost(Cost),
}

impl Measure {
    /// `--metric NAME` (a metric key, or `cost` for `--cost EXPR`).
    pub fn parse(metric: &str, cost: Option<&str>) -> Result<Measure, BadInput> {
        if metric == "cost" {
            let c = Cost::parse(cost.unwrap_or(sosmc::cost::DEFAULT))
                .map_err(|e| BadInput::new(format!("--cost: {e}")))?;
            return Ok(Measure::Cost(c));
        }
        if cost.is_some() {
            return Err(BadInput::new("--cost needs --metric cost"));
        }
        let keys = metric_keys();
        keys.iter()
            .position(|k| k == metric)
            .map(|i| Measure::Metric(i, metric.to_string()))
            .ok_or_else(|| {
                BadInput::new(format!(
                    "--metric: unknown metric `{metric}` (cost, or one of: {})",
                    keys.join(", ")
                ))
            })
    }

    pub fn name(&self) -> String {
        match self {
            Measure::Metric(_, k) => k.clone(),
            Measure::Cost(c) => format!("cost = {c}"),
        }
    }

    /// The cell's value, or what stands in for it.
    pub fn of(&self, r: &Row) -> Result<f64, &'static str> {
        match r.status {
            Status::Ok => {}
            Status::Unstable => return Err("unstable"),
            Status::Diverged => return Err("diverged"),
            Status::Invalid => return Err("no pair"),
        }
        match self {
            Measure::Metric(i, _) => match r.metrics.get(*i) {
                Some(Cell::Value(v)) => Ok(*v),
                Some(Cell::Never) => Err("never"),
                _ => Err("-"),
            },
            Measure::Cost(c) => Ok(c.of_row(r)),
        }
    }
}

pub fn sweep(a: &SweepArgs) -> Result<u8, BadInput> {
    let measure = Measure::parse(&a.metric, a.cost.as_deref())?;
    let mut base = overrides::apply_common(overrides::load(&a.scenario)?, &a.scenario)?;
    if let Some(p) = a.preset {
        base = base.with_preset(p);
    }
    base.controller.kind = sosmc::ControllerKind::Sosmc;
    let base = overrides::checked(base)?;
    let y =
        a.y.unwrap_or_else(|| Sweep::one_cell_y(&base, &a.x, &a.hold));
    let sw = Sweep {
        base,
        x: a.x,
        y,
        hold: a.hold.clone(),
    };
    sw.validate()
        .map_err(|(flag, msg)| BadInput::new(format!("--{flag}: {msg}")))?;
    let out = Outputs::from(&a.out);
    out.check()?;
    let title = title(&sw);
    let spec = Spec::Sweep(Box::new(sw.clone()));
    let ran = study::run(&spec, &out);
    let code = study::finish_files(&ran, &out)?;
    if !matches!(out.json, Some(None)) {
        emit(&format!("{title}\n\n{}", grid(&ran.part, &sw, &measure)));
    }
    study::report_rate(&ran, &out);
    Ok(code)
}

/// The sweep's first line: its family, axes, holds and what the base gives.
fn title(sw: &Sweep) -> String {
    let axis = |a: &sosmc::sweep::Axis| {
        if a.count == 1 {
            format!("{} = {} (1 cell)", a.param, a.from)
        } else {
            format!("{} = {} … {} ({} cells)", a.param, a.from, a.to, a.count)
        }
    };
    let mut held: Vec<String> = sw.hold.iter().map(|(p, v)| format!("{p} = {v}")).collect();
    held.extend(
        sw.from_base()
            .iter()
            .map(|(p, v)| format!("{p} = {v} (base)")),
    );
    format!(
        "sweep of the {}: {} × {}{}",
        match sw.family() {
            sosmc::sweep::Family::Poles => "x–θ poles (y–φ linked)",
            sosmc::sweep::Family::Shape => "x–θ speed and shape (y–φ linked)",
            sosmc::sweep::Family::Loop => "loop around the scenario's own design",
        },
        axis(&sw.x),
        axis(&sw.y),
        if held.is_empty() {
            String::new()
        } else {
            format!(", {}", held.join(", "))
        }
    )
}

/// The grid of the measure: y down, x across; the best cell named below.
pub fn grid(part: &Part, sw: &Sweep, m: &Measure) -> String {
    let mut head = vec![format!("{} \\ {}", sw.y.param, sw.x.param)];
    head.extend(sw.x.values().iter().map(|v| sosmc::table::number(*v)));
    let mut t = Table::with_header(head);
    let mut best: Option<(f64, &Row)> = None;
    for iy in 0..sw.y.count {
        let mut cells = vec![sosmc::table::number(sw.y.value(iy))];
        for ix in 0..sw.x.count {
            let k = iy * sw.x.count + ix;
            let Some(r) = part.rows.iter().find(|r| r.run == k) else {
                cells.push("…".into());
                continue;
            };
            match m.of(r) {
                Ok(v) => {
                    if v.is_finite() && best.is_none_or(|(b, _)| v < b) {
                        best = Some((v, r));
                    }
                    cells.push(sosmc::table::number(v));
                }
                Err(s) => cells.push(s.into()),
            }
        }
        t.row(cells);
    }
    let mut s = format!("{}:\n{}", m.name(), t.render());
    if let Some((v, r)) = best {
        let p = &r.params;
        if sw.family() == sosmc::sweep::Family::Loop {
            let n = sosmc::sweep::PARAM_COLUMNS.len();
            s.push_str(&format!(
                "best: {} = {} at control_rate = {} Hz, delay = {} s, motor_tau = {} s\n",
                m.name(),
                sosmc::table::number(v),
                p[n],
                p[n + 1],
                p[n + 2]
            ));
            return s;
        }
        s.push_str(&format!(
            "best: {} = {} at real = {}, pair {} ± {}j (zeta {}, wn {}); omega0 {}, shape a2 {}, a1 {}\n",
            m.name(),
            sosmc::table::number(v),
            p[2],
            p[3],
            p[4],
            sosmc::table::number(p[5]),
            sosmc::table::number(p[6]),
            sosmc::table::number(p[7]),
            sosmc::table::number(p[8]),
            sosmc::table::number(p[9])
        ));
    }
    s
}
