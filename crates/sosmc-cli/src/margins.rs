//! `sosmc margins`: gain, phase and delay margins of the closed loop
//! linearised at hover on the last waypoint (the loop `sosmc poles` shows),
//! per channel, broken at the actuator input ([`sosmc::margins`]). An unstable
//! design gets the word "unstable" and its rightmost pole, no numbers (exit 0:
//! a result, not a refusal).

use crate::args::PolesArgs;
use crate::exit::{BadInput, Status, emit};
use crate::overrides;
use crate::report::{shape_text, speed_text};
use crate::table::{Table, num, pole};
use serde_json::json;
use sosmc::ChannelDesign;
use sosmc::margins::{ChannelMargins, Margins};

fn gain_text(m: &ChannelMargins) -> String {
    let up = m.gain_up.map_or_else(|| "∞".to_string(), num);
    format!("{} … {}", num(m.gain_down), up)
}

pub fn margins(a: &PolesArgs) -> Result<Status, BadInput> {
    let sc = overrides::apply_common(overrides::load(&a.scenario)?, &a.scenario)?;
    let sc = overrides::checked(overrides::apply_design(sc, &a.design)?)?;
    overrides::warn_linearised(&sc);
    let last = sc
        .reference
        .waypoints
        .last()
        .ok_or_else(|| BadInput::new("reference.waypoints: needs at least one waypoint"))?;
    let pose = [last.x, last.y, last.z, a.psi.unwrap_or(last.psi)];
    let m = sosmc::margins::margins(&sc, pose).map_err(|e| BadInput::new(e.to_string()))?;
    let sosmc = sc.controller.kind.has_surfaces();
    let x = ChannelDesign::of(&sc.controller.placement.x_theta);
    if a.json {
        let (omega0, shape) = crate::report::speed_shape_json(&x.cubic);
        let v = json!({
            "controller": sc.controller.kind.name(),
            "pose": pose,
            "design": if sosmc { json!({"omega0": omega0, "shape": shape}) } else { json!(null) },
            "margins": m,
        });
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
        return Ok(Status::Ok);
    }
    let mut out = format!(
        "controller {} at hover on (x, y, z, psi) = ({}, {}, {}, {}), loop broken at each actuator input\n",
        sc.controller.kind.name(),
        num(pose[0]),
        num(pose[1]),
        num(pose[2]),
        num(pose[3])
    );
    if sosmc && x.hurwitz {
        out.push_str(&format!(
            "x–θ design: ω0 = {} rad/s, shape {}\n",
            speed_text(&x.cubic),
            shape_text(&x.cubic)
        ));
    } else if sosmc {
        out.push_str("x–θ design: not Hurwitz (no speed or shape)\n");
    }
    out.push('\n');
    match &m {
        Margins::Unstable { rightmost } => {
            out.push_str(&format!(
                "unstable: the linearised loop has the pole {} (no margins)\n",
                pole(*rightmost)
            ));
        }
        Margins::Stable { channels } => {
            let mut t = Table::with_header([
                "channel",
                "stable gain range",
                "phase margin (°)",
                "at ω (rad/s)",
                "delay margin (ms)",
            ]);
            for c in channels {
                t.row([
                    c.channel.clone(),
                    gain_text(c),
                    c.phase_deg.map_or_else(|| "∞".into(), num),
                    c.crossover.map_or_else(|| "-".into(), num),
                    c.delay.map_or_else(|| "∞".into(), |d| num(1e3 * d)),
                ]);
            }
            out.push_str(&t.render());
        }
    }
    emit(&out);
    Ok(Status::Ok)
}
