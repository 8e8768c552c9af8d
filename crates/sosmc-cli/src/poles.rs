//! `sosmc poles`: the designed poles of each under-actuated channel (for the
//! SOSMC) and the realised poles of the whole closed loop linearised at hover
//! on the last waypoint, split by mode, each with ζ = −Re p/|p| and ωn = |p|.
//! When the hover point is not an equilibrium of the loop (a model mass error,
//! wind) the poles are printed with a warning that they mean little.

use crate::args::PolesArgs;
use crate::exit::{BadInput, Status, emit, warn};
use crate::overrides;
use crate::report::CHANNELS;
use crate::table::{Table, num, pole, polynomial};
use serde_json::{Value, json};
use sosmc::control::placement::zeta_wn;
use sosmc::{ChannelDesign, Complex, realised_poles};

/// Finite differences leave imaginary parts of ~1e-13 on real poles: show those as real.
fn cleaned(p: &Complex) -> Complex {
    if p.im.abs() <= 1e-9 * p.re.abs().max(1.0) {
        Complex::real(p.re)
    } else {
        *p
    }
}

fn pole_json(p: &Complex) -> Value {
    let p = &cleaned(p);
    let (zeta, wn) = zeta_wn(*p);
    json!({"pole": pole(*p), "re": p.re, "im": p.im, "zeta": zeta, "wn": wn})
}

/// One row per pole, the group's name on the first.
fn pole_rows(t: &mut Table, what: &str, poles: &[Complex]) {
    for (i, p) in poles.iter().enumerate() {
        let p = cleaned(p);
        let (zeta, wn) = zeta_wn(p);
        let name = if i == 0 { what } else { "" };
        t.row([name.to_string(), pole(p), num(zeta), num(wn)]);
    }
}

pub fn poles(a: &PolesArgs) -> Result<Status, BadInput> {
    let sc = overrides::apply_common(overrides::load(&a.scenario)?, &a.scenario)?;
    let sc = overrides::checked(overrides::apply_design(sc, &a.design)?)?;
    overrides::warn_linearised(&sc);
    let last = sc
        .reference
        .waypoints
        .last()
        .ok_or_else(|| BadInput::new("reference.waypoints: needs at least one waypoint"))?;
    let pose = [last.x, last.y, last.z, a.psi.unwrap_or(last.psi)];
    let r = realised_poles(&sc, pose).map_err(|e| BadInput::new(e.to_string()))?;
    let sosmc = sc.controller.kind.has_surfaces();
    let designs = [
        ChannelDesign::of(&sc.controller.placement.x_theta),
        ChannelDesign::of(&sc.controller.placement.y_design()),
    ];
    let note = (!r.at_equilibrium).then(|| {
        format!(
            "the hover point is not an equilibrium of this loop (largest |derivative| {}): \
             the poles describe the loop only near a point it does not stay at",
            num(r.residual)
        )
    });
    if a.json {
        let v = json!({
            "controller": sc.controller.kind.name(),
            "pose": pose,
            "at_equilibrium": r.at_equilibrium,
            "residual": r.residual,
            "switching_included": r.switching_included,
            "designed": if sosmc {
                {
                    let one = |d: &ChannelDesign| {
                        let (omega0, shape) = crate::report::speed_shape_json(&d.cubic);
                        json!({
                            "polynomial": polynomial(&d.cubic),
                            "omega0": omega0,
                            "shape": shape,
                            "poles": d.poles.iter().map(pole_json).collect::<Vec<_>>(),
                        })
                    };
                    json!({"x_theta": one(&designs[0]), "y_phi": one(&designs[1])})
                }
            } else {
                Value::Null
            },
            "realised": r.modes.iter().map(|m| json!({
                "mode": m.name,
                "poles": m.poles.iter().map(pole_json).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        });
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut out = format!(
            "controller {} at hover on (x, y, z, psi) = ({}, {}, {}, {})\n\n",
            sc.controller.kind.name(),
            num(pose[0]),
            num(pose[1]),
            num(pose[2]),
            num(pose[3])
        );
        if sosmc {
            for (i, d) in designs.iter().enumerate() {
                out.push_str(&format!(
                    "designed {}: {}   ω0 = {} rad/s, shape {}\n",
                    CHANNELS[i],
                    polynomial(&d.cubic),
                    crate::report::speed_text(&d.cubic),
                    crate::report::shape_text(&d.cubic)
                ));
            }
            out.push('\n');
        }
        let mut t = Table::with_header(["poles", "pole", "zeta", "wn (rad/s)"]);
        if sosmc {
            for (i, d) in designs.iter().enumerate() {
                pole_rows(&mut t, &format!("designed {}", CHANNELS[i]), &d.poles);
            }
        }
        for m in &r.modes {
            pole_rows(&mut t, &format!("realised {}", m.name), &m.poles);
        }
        out.push_str(&t.render());
        if !r.switching_included {
            out.push_str("\nwith boundary layer 0 the switching term has no derivative: linearised without it\n");
        }
        emit(&out);
    }
    if let Some(n) = note {
        warn(&format!("warning: {n}"));
    }
    Ok(Status::Ok)
}
