//! A design as a firmware reads it: the scenario's controller as a C header
//! (a `SosmcFwConfig` initialiser for `sosmc_fw.h`), a Rust constant
//! (`sosmc_fw::Config<f32>`) or JSON, each naming the scenario it came from.
//!
//! An unstable design (a channel's cubic not Hurwitz) or one whose scenario
//! diverges in the lab is refused unless forced; a forced export says so in
//! the file (`forced` in JSON, a comment and `SOSMC_DESIGN_FORCED 1` in C).

use serde_json::{Value, json};
use sosmc::{ControllerKind, Scenario};
use sosmc_fw::{Config, Law, Schedule};

use crate::config::fw_config;

/// The three formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    C,
    Rust,
    Json,
}

impl Format {
    pub fn from_name(s: &str) -> Result<Format, String> {
        match s {
            "c" => Ok(Format::C),
            "rust" => Ok(Format::Rust),
            "json" => Ok(Format::Json),
            _ => Err(format!("unknown format `{s}` (one of: c, rust, json)")),
        }
    }
}

/// What the lab found about a design before exporting it.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Both channels' cubics Hurwitz (always true for the PID, which has none).
    pub stable: bool,
    /// The scenario's run in the lab: `None` if it completed, else why it diverged.
    pub diverged: Option<String>,
}

impl Verdict {
    /// Why the export is refused, if it is.
    pub fn refusal(&self) -> Option<String> {
        let mut why = Vec::new();
        if !self.stable {
            why.push("a channel's characteristic polynomial is not Hurwitz (a pole in the right half-plane)".to_string());
        }
        if let Some(d) = &self.diverged {
            why.push(format!("the scenario's run diverges in the lab ({d})"));
        }
        (!why.is_empty()).then(|| why.join("; "))
    }
}

/// Runs the scenario in the lab and checks its design.
pub fn verdict(sc: &Scenario) -> Result<Verdict, String> {
    let r = sosmc::run(sc).map_err(|e| e.to_string())?;
    let stable = sc.controller.kind == ControllerKind::Pid || r.design_stable();
    let diverged = match &r.outcome {
        sosmc::Outcome::Completed => None,
        sosmc::Outcome::Diverged { t, reason, .. } => Some(format!("at t = {t} s: {reason}")),
    };
    Ok(Verdict { stable, diverged })
}

/// An export: the design, where it came from, and whether it was forced.
#[derive(Clone, Debug)]
pub struct Export {
    /// The scenario's `name`.
    pub scenario: String,
    /// How the design was chosen (`--preset s33`, `--scenario FILE`, …).
    pub source: String,
    pub config: Config<f64>,
    pub verdict: Verdict,
    /// Exported although refused.
    pub forced: bool,
}

/// The export of `sc` (refused with the reason unless `force`).
pub fn export(sc: &Scenario, source: &str, force: bool) -> Result<Export, String> {
    // Not forcible: the firmware would run another law than the lab's.
    if let Some(why) = crate::firmware_lacks(sc) {
        return Err(format!("cannot export: {why}"));
    }
    let verdict = verdict(sc)?;
    let refused = verdict.refusal();
    if let (Some(why), false) = (&refused, force) {
        return Err(format!(
            "refusing to export: {why} (--force exports it anyway, flagged in the file)"
        ));
    }
    Ok(Export {
        scenario: sc.name.clone(),
        source: source.to_string(),
        config: fw_config::<f64>(sc),
        verdict,
        forced: refused.is_some(),
    })
}

/// Indents C or Rust text by its brace depth, four spaces a level (the
/// templates below are written flat).
fn indent(text: &str) -> String {
    let mut depth = 0usize;
    let mut out = String::with_capacity(text.len() + 256);
    for line in text.lines() {
        let l = line.trim();
        let opens = l.matches('{').count();
        let closes = l.matches('}').count();
        let lead = if l.starts_with('}') {
            depth.saturating_sub(1)
        } else {
            depth
        };
        if !l.is_empty() && !l.starts_with("//") && !l.starts_with("/*") && !l.starts_with('*') {
            out.push_str(&"    ".repeat(lead));
        }
        out.push_str(if l.starts_with('*') { line } else { l });
        out.push('\n');
        depth = (depth + opens).saturating_sub(closes);
    }
    out
}

/// An f32 literal in C or Rust: the shortest text that gives the f32 back.
fn lit(v: f64) -> String {
    format!("{:?}", v as f32)
}

fn lits(v: &[f64]) -> String {
    v.iter().map(|x| lit(*x)).collect::<Vec<_>>().join(", ")
}

impl Export {
    pub fn render(&self, f: Format) -> String {
        match f {
            Format::Json => serde_json::to_string_pretty(&self.json()).unwrap_or_default() + "\n",
            Format::C => indent(&self.c()),
            Format::Rust => indent(&self.rust()),
        }
    }

    fn provenance(&self) -> String {
        format!(
            "scenario `{}`, design from {}{}",
            self.scenario,
            self.source,
            if self.forced {
                format!(" -- FORCED: {}", self.verdict.refusal().unwrap_or_default())
            } else {
                String::new()
            }
        )
    }

    /// The JSON form (f64 values; `sosmc_export::config_from_json` reads it back).
    pub fn json(&self) -> Value {
        let c = &self.config;
        let m = &c.model;
        let s = &c.sosmc;
        let p = &c.pid;
        json!({
            "format": "sosmc-fw-config/1",
            "scenario": self.scenario,
            "source": self.source,
            "forced": self.forced,
            "stable": self.verdict.stable,
            "diverged": self.verdict.diverged,
            "law": match c.law { Law::Sosmc => "sosmc", Law::Pid => "pid" },
            "model": {"m": m.m, "l": m.l, "jx": m.jx, "jy": m.jy, "jz": m.jz, "drag": m.drag,
                      "g": m.g, "b": m.b, "k": m.k, "omega_r_jr": m.omega_r_jr},
            "sosmc": {"cz": s.gains.cz, "cpsi": s.gains.cpsi, "eps": s.gains.eps, "n": s.gains.n,
                      "boundary_layer": s.gains.boundary_layer,
                      "x_theta": [s.x_theta.p2, s.x_theta.p1, s.x_theta.p0],
                      "y_phi": [s.y_phi.p2, s.y_phi.p1, s.y_phi.p0],
                      "drag_aware": s.drag_aware, "yaw_frame": s.yaw_frame,
                      "schedule": match s.schedule { Schedule::Guarded => "guarded", Schedule::Hover => "hover" }},
            "pid": {"kp_xy": p.kp_xy, "ki_xy": p.ki_xy, "kd_xy": p.kd_xy, "kp_z": p.kp_z,
                    "ki_z": p.ki_z, "kd_z": p.kd_z, "kp_att": p.kp_att, "kd_att": p.kd_att,
                    "kp_yaw": p.kp_yaw, "kd_yaw": p.kd_yaw, "max_tilt": p.max_tilt,
                    "i_limit": p.i_limit, "i_band": p.i_band},
            "limits": {"saturate": c.limits.saturate, "omega_sq_max": c.limits.omega_sq_max},
            "dt": c.dt,
        })
    }

    fn c(&self) -> String {
        let c = &self.config;
        let m = &c.model;
        let s = &c.sosmc;
        let p = &c.pid;
        let b = |v: bool| if v { "1" } else { "0" };
        format!(
            "/* sosmc export: {prov}.\n * The design of a sosmc-fw controller (include after sosmc_fw.h). */\n\
#ifndef SOSMC_DESIGN_H\n#define SOSMC_DESIGN_H\n\n#include \"sosmc_fw.h\"\n\n\
#define SOSMC_DESIGN_SCENARIO \"{scen}\"\n#define SOSMC_DESIGN_FORCED {forced}\n\n\
static const SosmcFwConfig SOSMC_DESIGN = {{\n\
    .law = {law},\n\
    .model = {{ .m = {mm}f, .l = {l}f, .jx = {jx}f, .jy = {jy}f, .jz = {jz}f,\n\
               .drag = {{ {drag} }}, .g = {g}f, .b = {bb}f, .k = {k}f, .omega_r_jr = {orj}f }},\n\
    .sosmc = {{ .cz = {cz}f, .cpsi = {cpsi}f, .eps = {{ {eps} }}, .n = {{ {n} }},\n\
               .boundary_layer = {bl}f,\n\
               .x_theta = {{ {xt} }}, /* p2, p1, p0 */\n\
               .y_phi = {{ {yp} }},\n\
               .drag_aware = {da}, .yaw_frame = {yf}, .schedule = {sch} }},\n\
    .pid = {{ .kp_xy = {kpxy}f, .ki_xy = {kixy}f, .kd_xy = {kdxy}f, .kp_z = {kpz}f, .ki_z = {kiz}f,\n\
             .kd_z = {kdz}f, .kp_att = {kpa}f, .kd_att = {kda}f, .kp_yaw = {kpy}f, .kd_yaw = {kdy}f,\n\
             .max_tilt = {mt}f, .i_limit = {il}f, .i_band = {ib}f }},\n\
    .saturate = {sat},\n\
    .omega_sq_max = {wmax}f,\n\
    .dt = {dt}f,\n}};\n\n#endif\n",
            prov = self.provenance().replace("*/", "* /"),
            scen = self.scenario.replace(['"', '\\'], "_"),
            forced = b(self.forced),
            law = match c.law {
                Law::Sosmc => "SOSMC_FW_LAW_SOSMC",
                Law::Pid => "SOSMC_FW_LAW_PID",
            },
            mm = lit(m.m),
            l = lit(m.l),
            jx = lit(m.jx),
            jy = lit(m.jy),
            jz = lit(m.jz),
            drag = lits(&m.drag).replace(", ", "f, ") + "f",
            g = lit(m.g),
            bb = lit(m.b),
            k = lit(m.k),
            orj = lit(m.omega_r_jr),
            cz = lit(s.gains.cz),
            cpsi = lit(s.gains.cpsi),
            eps = lits(&s.gains.eps).replace(", ", "f, ") + "f",
            n = lits(&s.gains.n).replace(", ", "f, ") + "f",
            bl = lit(s.gains.boundary_layer),
            xt = lits(&[s.x_theta.p2, s.x_theta.p1, s.x_theta.p0]).replace(", ", "f, ") + "f",
            yp = lits(&[s.y_phi.p2, s.y_phi.p1, s.y_phi.p0]).replace(", ", "f, ") + "f",
            da = b(s.drag_aware),
            yf = b(s.yaw_frame),
            sch = match s.schedule {
                Schedule::Guarded => "SOSMC_FW_SCHEDULE_GUARDED",
                Schedule::Hover => "SOSMC_FW_SCHEDULE_HOVER",
            },
            kpxy = lit(p.kp_xy),
            kixy = lit(p.ki_xy),
            kdxy = lit(p.kd_xy),
            kpz = lit(p.kp_z),
            kiz = lit(p.ki_z),
            kdz = lit(p.kd_z),
            kpa = lit(p.kp_att),
            kda = lit(p.kd_att),
            kpy = lit(p.kp_yaw),
            kdy = lit(p.kd_yaw),
            mt = lit(p.max_tilt),
            il = lit(p.i_limit),
            ib = lit(p.i_band),
            sat = b(c.limits.saturate),
            wmax = lit(c.limits.omega_sq_max),
            dt = lit(c.dt),
        )
    }

    fn rust(&self) -> String {
        let c = &self.config;
        let m = &c.model;
        let s = &c.sosmc;
        let p = &c.pid;
        let arr = |v: &[f64]| format!("[{}]", lits(v));
        let cubic = |k: &sosmc_fw::Cubic<f64>| {
            format!(
                "Cubic {{ p2: {}, p1: {}, p0: {} }}",
                lit(k.p2),
                lit(k.p1),
                lit(k.p0)
            )
        };
        format!(
            "// sosmc export: {prov}.\n// The design of a sosmc-fw controller, in f32.\n\n\
use sosmc_fw::{{Config, Cubic, Design, Gains, Law, Limits, Model, PidGains, Schedule}};\n\n\
/// The scenario the design came from.\npub const SCENARIO: &str = {scen:?};\n\
/// Exported although the lab refused it.\npub const FORCED: bool = {forced};\n\n\
pub const CONFIG: Config<f32> = Config {{\n\
    law: Law::{law},\n\
    model: Model {{ m: {mm}, l: {l}, jx: {jx}, jy: {jy}, jz: {jz}, drag: {drag}, g: {g}, b: {bb}, k: {k}, omega_r_jr: {orj} }},\n\
    sosmc: Design {{\n\
        gains: Gains {{ cz: {cz}, cpsi: {cpsi}, eps: {eps}, n: {n}, boundary_layer: {bl} }},\n\
        x_theta: {xt},\n        y_phi: {yp},\n\
        drag_aware: {da},\n        yaw_frame: {yf},\n        schedule: Schedule::{sch},\n    }},\n\
    pid: PidGains {{ kp_xy: {kpxy}, ki_xy: {kixy}, kd_xy: {kdxy}, kp_z: {kpz}, ki_z: {kiz}, kd_z: {kdz}, kp_att: {kpa}, kd_att: {kda}, kp_yaw: {kpy}, kd_yaw: {kdy}, max_tilt: {mt}, i_limit: {il}, i_band: {ib} }},\n\
    limits: Limits {{ saturate: {sat}, omega_sq_max: {wmax} }},\n\
    dt: {dt},\n}};\n",
            prov = self.provenance(),
            scen = self.scenario,
            forced = self.forced,
            law = match c.law {
                Law::Sosmc => "Sosmc",
                Law::Pid => "Pid",
            },
            mm = lit(m.m),
            l = lit(m.l),
            jx = lit(m.jx),
            jy = lit(m.jy),
            jz = lit(m.jz),
            drag = arr(&m.drag),
            g = lit(m.g),
            bb = lit(m.b),
            k = lit(m.k),
            orj = lit(m.omega_r_jr),
            cz = lit(s.gains.cz),
            cpsi = lit(s.gains.cpsi),
            eps = arr(&s.gains.eps),
            n = arr(&s.gains.n),
            bl = lit(s.gains.boundary_layer),
            xt = cubic(&s.x_theta),
            yp = cubic(&s.y_phi),
            da = s.drag_aware,
            yf = s.yaw_frame,
            sch = match s.schedule {
                Schedule::Guarded => "Guarded",
                Schedule::Hover => "Hover",
            },
            kpxy = lit(p.kp_xy),
            kixy = lit(p.ki_xy),
            kdxy = lit(p.kd_xy),
            kpz = lit(p.kp_z),
            kiz = lit(p.ki_z),
            kdz = lit(p.kd_z),
            kpa = lit(p.kp_att),
            kda = lit(p.kd_att),
            kpy = lit(p.kp_yaw),
            kdy = lit(p.kd_yaw),
            mt = lit(p.max_tilt),
            il = lit(p.i_limit),
            ib = lit(p.i_band),
            sat = c.limits.saturate,
            wmax = lit(c.limits.omega_sq_max),
            dt = lit(c.dt),
        )
    }
}

/// Reads the JSON form back (what a wrong-gain test edits). Errors name the field.
pub fn config_from_json(text: &str) -> Result<Config<f64>, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let num = |path: &str| -> Result<f64, String> {
        let mut cur = &v;
        for part in path.split('.') {
            cur = cur.get(part).ok_or_else(|| format!("{path}: missing"))?;
        }
        cur.as_f64().ok_or_else(|| format!("{path}: not a number"))
    };
    let arr = |path: &str, n: usize| -> Result<Vec<f64>, String> {
        let mut cur = &v;
        for part in path.split('.') {
            cur = cur.get(part).ok_or_else(|| format!("{path}: missing"))?;
        }
        let a = cur
            .as_array()
            .ok_or_else(|| format!("{path}: not an array"))?;
        if a.len() != n {
            return Err(format!("{path}: expected {n} numbers, got {}", a.len()));
        }
        a.iter()
            .enumerate()
            .map(|(i, x)| {
                x.as_f64()
                    .ok_or_else(|| format!("{path}[{i}]: not a number"))
            })
            .collect()
    };
    let flag = |path: &str| -> Result<bool, String> {
        let mut cur = &v;
        for part in path.split('.') {
            cur = cur.get(part).ok_or_else(|| format!("{path}: missing"))?;
        }
        cur.as_bool()
            .ok_or_else(|| format!("{path}: not true/false"))
    };
    let text_of = |path: &str| -> Result<String, String> {
        let mut cur = &v;
        for part in path.split('.') {
            cur = cur.get(part).ok_or_else(|| format!("{path}: missing"))?;
        }
        cur.as_str()
            .map(str::to_string)
            .ok_or_else(|| format!("{path}: not a string"))
    };
    let a4 = |p: &str| arr(p, 4).map(|a| [a[0], a[1], a[2], a[3]]);
    let cubic = |p: &str| {
        arr(p, 3).map(|a| sosmc_fw::Cubic {
            p2: a[0],
            p1: a[1],
            p0: a[2],
        })
    };
    let d = arr("model.drag", 6)?;
    Ok(Config {
        law: match text_of("law")?.as_str() {
            "sosmc" => Law::Sosmc,
            "pid" => Law::Pid,
            o => return Err(format!("law: unknown `{o}` (sosmc or pid)")),
        },
        model: sosmc_fw::Model {
            m: num("model.m")?,
            l: num("model.l")?,
            jx: num("model.jx")?,
            jy: num("model.jy")?,
            jz: num("model.jz")?,
            drag: [d[0], d[1], d[2], d[3], d[4], d[5]],
            g: num("model.g")?,
            b: num("model.b")?,
            k: num("model.k")?,
            omega_r_jr: num("model.omega_r_jr")?,
        },
        sosmc: sosmc_fw::Design {
            gains: sosmc_fw::Gains {
                cz: num("sosmc.cz")?,
                cpsi: num("sosmc.cpsi")?,
                eps: a4("sosmc.eps")?,
                n: a4("sosmc.n")?,
                boundary_layer: num("sosmc.boundary_layer")?,
            },
            x_theta: cubic("sosmc.x_theta")?,
            y_phi: cubic("sosmc.y_phi")?,
            drag_aware: flag("sosmc.drag_aware")?,
            yaw_frame: flag("sosmc.yaw_frame")?,
            schedule: match text_of("sosmc.schedule")?.as_str() {
                "guarded" => Schedule::Guarded,
                "hover" => Schedule::Hover,
                o => return Err(format!("sosmc.schedule: unknown `{o}` (guarded or hover)")),
            },
        },
        pid: sosmc_fw::PidGains {
            kp_xy: num("pid.kp_xy")?,
            ki_xy: num("pid.ki_xy")?,
            kd_xy: num("pid.kd_xy")?,
            kp_z: num("pid.kp_z")?,
            ki_z: num("pid.ki_z")?,
            kd_z: num("pid.kd_z")?,
            kp_att: num("pid.kp_att")?,
            kd_att: num("pid.kd_att")?,
            kp_yaw: num("pid.kp_yaw")?,
            kd_yaw: num("pid.kd_yaw")?,
            max_tilt: num("pid.max_tilt")?,
            i_limit: num("pid.i_limit")?,
            i_band: num("pid.i_band")?,
        },
        limits: sosmc_fw::Limits {
            saturate: flag("limits.saturate")?,
            omega_sq_max: num("limits.omega_sq_max")?,
        },
        dt: num("dt")?,
    })
}

/// A configuration in another float type (each value the nearest).
pub fn convert<F: sosmc_fw::Real>(c: &Config<f64>) -> Config<F> {
    let f = F::of;
    let cu = |k: &sosmc_fw::Cubic<f64>| sosmc_fw::Cubic {
        p2: f(k.p2),
        p1: f(k.p1),
        p0: f(k.p0),
    };
    let (m, s, p) = (&c.model, &c.sosmc, &c.pid);
    Config {
        law: c.law,
        model: sosmc_fw::Model {
            m: f(m.m),
            l: f(m.l),
            jx: f(m.jx),
            jy: f(m.jy),
            jz: f(m.jz),
            drag: m.drag.map(f),
            g: f(m.g),
            b: f(m.b),
            k: f(m.k),
            omega_r_jr: f(m.omega_r_jr),
        },
        sosmc: sosmc_fw::Design {
            gains: sosmc_fw::Gains {
                cz: f(s.gains.cz),
                cpsi: f(s.gains.cpsi),
                eps: s.gains.eps.map(f),
                n: s.gains.n.map(f),
                boundary_layer: f(s.gains.boundary_layer),
            },
            x_theta: cu(&s.x_theta),
            y_phi: cu(&s.y_phi),
            drag_aware: s.drag_aware,
            yaw_frame: s.yaw_frame,
            schedule: s.schedule,
        },
        pid: sosmc_fw::PidGains {
            kp_xy: f(p.kp_xy),
            ki_xy: f(p.ki_xy),
            kd_xy: f(p.kd_xy),
            kp_z: f(p.kp_z),
            ki_z: f(p.ki_z),
            kd_z: f(p.kd_z),
            kp_att: f(p.kp_att),
            kd_att: f(p.kd_att),
            kp_yaw: f(p.kp_yaw),
            kd_yaw: f(p.kd_yaw),
            max_tilt: f(p.max_tilt),
            i_limit: f(p.i_limit),
            i_band: f(p.i_band),
        },
        limits: sosmc_fw::Limits {
            saturate: c.limits.saturate,
            omega_sq_max: f(c.limits.omega_sq_max),
        },
        dt: f(c.dt),
    }
}

/// The C ABI's configuration struct of a configuration (flags as 0/1, the law
/// and schedule as their `SOSMC_FW_*` numbers).
#[cfg(feature = "c-abi")]
pub fn c_config(c: &Config<f32>) -> sosmc_fw_c::SosmcFwConfig {
    use sosmc_fw_c::*;
    let (m, s, p) = (&c.model, &c.sosmc, &c.pid);
    SosmcFwConfig {
        law: match c.law {
            Law::Sosmc => SOSMC_FW_LAW_SOSMC,
            Law::Pid => SOSMC_FW_LAW_PID,
        },
        model: SosmcFwModel {
            m: m.m,
            l: m.l,
            jx: m.jx,
            jy: m.jy,
            jz: m.jz,
            drag: m.drag,
            g: m.g,
            b: m.b,
            k: m.k,
            omega_r_jr: m.omega_r_jr,
        },
        sosmc: SosmcFwSosmc {
            cz: s.gains.cz,
            cpsi: s.gains.cpsi,
            eps: s.gains.eps,
            n: s.gains.n,
            boundary_layer: s.gains.boundary_layer,
            x_theta: [s.x_theta.p2, s.x_theta.p1, s.x_theta.p0],
            y_phi: [s.y_phi.p2, s.y_phi.p1, s.y_phi.p0],
            drag_aware: u32::from(s.drag_aware),
            yaw_frame: u32::from(s.yaw_frame),
            schedule: match s.schedule {
                Schedule::Guarded => SOSMC_FW_SCHEDULE_GUARDED,
                Schedule::Hover => SOSMC_FW_SCHEDULE_HOVER,
            },
        },
        pid: SosmcFwPid {
            kp_xy: p.kp_xy,
            ki_xy: p.ki_xy,
            kd_xy: p.kd_xy,
            kp_z: p.kp_z,
            ki_z: p.ki_z,
            kd_z: p.kd_z,
            kp_att: p.kp_att,
            kd_att: p.kd_att,
            kp_yaw: p.kp_yaw,
            kd_yaw: p.kd_yaw,
            max_tilt: p.max_tilt,
            i_limit: p.i_limit,
            i_band: p.i_band,
        },
        saturate: u32::from(c.limits.saturate),
        omega_sq_max: c.limits.omega_sq_max,
        dt: c.dt,
    }
}
