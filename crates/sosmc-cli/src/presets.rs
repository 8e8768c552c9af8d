//! `sosmc presets`: each pole preset with its characteristic polynomial
//! λ³ + p2 λ² + p1 λ + p0, its roots, the Routh–Hurwitz verdict
//! (p2 > 0, p0 > 0, p2·p1 > p0), ζ = −Re p/|p| and ωn = |p| of a complex pair,
//! and the 2 % settling estimate ln(50)/|Re p| of the slowest pole.

use crate::args::PresetsArgs;
use crate::exit::{Status, emit};
use crate::report::poles_text;
use crate::table::{Table, num, opt, polynomial};
use serde_json::{Value, json};
use sosmc::{ChannelDesign, Preset};

pub fn presets(a: &PresetsArgs) -> Status {
    let all: Vec<(Preset, ChannelDesign)> = Preset::ALL
        .into_iter()
        .map(|p| (p, ChannelDesign::of(&p.design())))
        .collect();
    if a.json {
        let v: Vec<Value> = all
            .iter()
            .map(|(p, d)| {
                let (omega0, shape) = crate::report::speed_shape_json(&d.cubic);
                json!({
                    "name": p.name(),
                    "omega0": omega0,
                    "shape": shape,
                    "description": p.description(),
                    "polynomial": polynomial(&d.cubic),
                    "cubic": d.cubic,
                    "poles": d.poles.map(crate::table::pole),
                    "hurwitz": d.hurwitz,
                    "zeta": d.zeta,
                    "wn": d.wn,
                    "settling_estimate": d.settling_estimate,
                })
            })
            .collect();
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
        return Status::Ok;
    }
    let mut t = Table::with_header([
        "preset",
        "polynomial",
        "roots",
        "ω0 (rad/s)",
        "shape (μ = λ/ω0)",
        "Hurwitz",
        "ζ",
        "ωn (rad/s)",
        "2 % settling (s)",
    ]);
    for (p, d) in &all {
        t.row([
            p.name().to_string(),
            polynomial(&d.cubic),
            poles_text(d),
            crate::report::speed_text(&d.cubic),
            crate::report::shape_text(&d.cubic),
            if d.hurwitz { "yes" } else { "no" }.to_string(),
            opt(d.zeta, "-"),
            opt(d.wn, "-"),
            d.settling_estimate.map_or_else(|| "unstable".into(), num),
        ]);
    }
    let mut out = t.render();
    out.push('\n');
    let mut notes = Table::new();
    for (p, _) in &all {
        notes.row([p.name(), p.description()]);
    }
    out.push_str(&notes.render());
    emit(&out);
    Status::Ok
}
