//! Reference paths beyond waypoints: a circle and a figure-eight at a chosen
//! period, with yaw held or following the path, and a time series (read from a
//! CSV file `t,x,y,z,psi`, derivatives given as extra columns or estimated).
//!
//! A path, when a scenario gives one (`reference.path`), replaces the waypoints
//! as the reference; its velocity and acceleration are fed forward.
//!
//! Owns the paths and the reference sample ([`RefSample`]); imports nothing of
//! the crate (`reference` builds on it).

use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Desired (x, y, z, ψ) and their first two derivatives at one instant: what
/// a path here and the waypoints of [`crate::reference`] both produce.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefSample {
    pub pos: [f64; 4],
    pub vel: [f64; 4],
    pub acc: [f64; 4],
}

/// How ψ is commanded along a circle or figure-eight.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum YawMode {
    /// ψ held at `psi`.
    #[default]
    Hold,
    /// ψ along the direction of travel, atan2(ẏ, ẋ), continuous (unwrapped).
    Follow,
}

/// A closed path flown at a constant rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Orbit {
    /// Centre (x, y, z), m.
    pub center: [f64; 3],
    /// Circle: radius; figure-eight: half its width (its height is half that), m.
    pub radius: f64,
    /// Time for one lap, s.
    pub period: f64,
    pub yaw: YawMode,
    /// ψ when `yaw` is `hold`, rad.
    pub psi: f64,
}

impl Default for Orbit {
    fn default() -> Self {
        Self {
            center: [0.45, 0.45, 0.5],
            radius: 0.15,
            period: 20.0,
            yaw: YawMode::Hold,
            psi: 0.5,
        }
    }
}

/// One row of a time-series reference. Missing derivatives are estimated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathSample {
    pub t: f64,
    /// (x, y, z, ψ).
    pub pos: [f64; 4],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vel: Option<[f64; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acc: Option<[f64; 4]>,
}

/// A reference path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Path {
    /// x = cx + R cos ωt, y = cy + R sin ωt, ω = 2π/period.
    Circle(Orbit),
    /// Gerono's lemniscate: x = cx + R sin ωt, y = cy + (R/2) sin 2ωt.
    FigureEight(Orbit),
    /// Samples at increasing times: cubic Hermite between them (see [`Compiled`]).
    Samples(Vec<PathSample>),
}

/// Position, velocity, acceleration and jerk of the horizontal motion (x, y).
struct Planar {
    p: [f64; 2],
    v: [f64; 2],
    a: [f64; 2],
    j: [f64; 2],
}

fn circle(o: &Orbit, t: f64) -> Planar {
    let w = TAU / o.period;
    let (s, c) = (libm::sin(w * t), libm::cos(w * t));
    let r = o.radius;
    Planar {
        p: [o.center[0] + r * c, o.center[1] + r * s],
        v: [-r * w * s, r * w * c],
        a: [-r * w * w * c, -r * w * w * s],
        j: [r * w * w * w * s, -r * w * w * w * c],
    }
}

fn figure_eight(o: &Orbit, t: f64) -> Planar {
    let w = TAU / o.period;
    let (s1, c1) = (libm::sin(w * t), libm::cos(w * t));
    let (s2, c2) = (libm::sin(2.0 * w * t), libm::cos(2.0 * w * t));
    let r = o.radius;
    let (w2, w3) = (w * w, w * w * w);
    Planar {
        p: [o.center[0] + r * s1, o.center[1] + 0.5 * r * s2],
        v: [r * w * c1, r * w * c2],
        a: [-r * w2 * s1, -2.0 * r * w2 * s2],
        j: [-r * w3 * c1, -4.0 * r * w3 * c2],
    }
}

/// Heading of travel and its two derivatives:
/// ψ = atan2(ẏ, ẋ), ψ̇ = (ẋÿ − ẏẍ)/v², ψ̈ = ((ẋy⃛ − ẏx⃛)·v² − (ẋÿ − ẏẍ)·2(ẋẍ + ẏÿ))/v⁴.
fn heading(q: &Planar) -> (f64, f64, f64) {
    let [vx, vy] = q.v;
    let [ax, ay] = q.a;
    let [jx, jy] = q.j;
    let v2 = vx * vx + vy * vy;
    let cross = vx * ay - vy * ax;
    let rate = cross / v2;
    let acc = ((vx * jy - vy * jx) * v2 - cross * 2.0 * (vx * ax + vy * ay)) / (v2 * v2);
    (libm::atan2(vy, vx), rate, acc)
}

/// Points per lap of the table that picks the branch of atan2 for `follow`.
const HEADING_TABLE: usize = 720;

/// A path ready to be sampled: the figure-eight's unwrapped heading table, the
/// samples' slopes.
#[derive(Clone, Debug)]
pub struct Compiled {
    path: Path,
    /// Unwrapped heading over one lap (follow mode), for choosing atan2's branch.
    table: Vec<f64>,
    /// Slopes at the samples: given, or estimated by the three-point formula
    /// for uneven spacing, f′_i ≈ [h₋²(f₊ − f_i) + h₊²(f_i − f₋)]/(h₋h₊(h₋ + h₊)),
    /// one-sided at the ends.
    slopes: Vec<[f64; 4]>,
}

impl Compiled {
    pub fn new(path: &Path) -> Self {
        let table = match path {
            Path::FigureEight(o) if o.yaw == YawMode::Follow => {
                let mut out = Vec::with_capacity(HEADING_TABLE + 1);
                let mut prev = 0.0;
                for i in 0..=HEADING_TABLE {
                    let t = o.period * i as f64 / HEADING_TABLE as f64;
                    let (raw, _, _) = heading(&figure_eight(o, t));
                    let h = if i == 0 { raw } else { unwrap_near(raw, prev) };
                    out.push(h);
                    prev = h;
                }
                out
            }
            _ => Vec::new(),
        };
        let slopes = match path {
            Path::Samples(s) => slopes(s),
            _ => Vec::new(),
        };
        Self {
            path: path.clone(),
            table,
            slopes,
        }
    }

    /// The reference at time t.
    pub fn sample(&self, t: f64) -> RefSample {
        match &self.path {
            Path::Circle(o) => self.orbit(o, circle(o, t), t),
            Path::FigureEight(o) => self.orbit(o, figure_eight(o, t), t),
            Path::Samples(s) => self.samples(s, t),
        }
    }

    fn orbit(&self, o: &Orbit, q: Planar, t: f64) -> RefSample {
        let (psi, dpsi, ddpsi) = match o.yaw {
            YawMode::Hold => (o.psi, 0.0, 0.0),
            YawMode::Follow => {
                let (raw, rate, acc) = heading(&q);
                let near = match &self.path {
                    // On a circle the heading is ωt + π/2 exactly.
                    Path::Circle(_) => TAU / o.period * t + 0.5 * PI,
                    _ => {
                        let laps = t / o.period;
                        let lap = libm::floor(laps);
                        let i = ((laps - lap) * HEADING_TABLE as f64).round() as usize;
                        // The lemniscate's heading turns +2π and back each lap: periodic.
                        self.table[i.min(HEADING_TABLE)]
                    }
                };
                (unwrap_near(raw, near), rate, acc)
            }
        };
        RefSample {
            pos: [q.p[0], q.p[1], o.center[2], psi],
            vel: [q.v[0], q.v[1], 0.0, dpsi],
            acc: [q.a[0], q.a[1], 0.0, ddpsi],
        }
    }

    /// Cubic Hermite between samples i and i+1 (τ = (t − t_i)/h):
    /// p = h00·p_i + h10·h·m_i + h01·p_{i+1} + h11·h·m_{i+1}; its derivative
    /// is the velocity; the acceleration is the given one interpolated
    /// linearly, or the Hermite's second derivative. Before the first sample
    /// the first is held; after the last the last is held at rest.
    fn samples(&self, s: &[PathSample], t: f64) -> RefSample {
        let (Some(first), Some(last)) = (s.first(), s.last()) else {
            return RefSample::default();
        };
        if t < first.t {
            return RefSample {
                pos: first.pos,
                ..Default::default()
            };
        }
        if t >= last.t {
            let on = t == last.t;
            return RefSample {
                pos: last.pos,
                vel: if on {
                    self.slopes[s.len() - 1]
                } else {
                    [0.0; 4]
                },
                acc: if on {
                    last.acc.unwrap_or([0.0; 4])
                } else {
                    [0.0; 4]
                },
            };
        }
        let i = s.partition_point(|p| p.t <= t) - 1;
        let (a, b) = (&s[i], &s[i + 1]);
        let h = b.t - a.t;
        let tau = (t - a.t) / h;
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + tau,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * t2 - 6.0 * tau,
            3.0 * t2 - 4.0 * tau + 1.0,
            -6.0 * t2 + 6.0 * tau,
            3.0 * t2 - 2.0 * tau,
        );
        let (s00, s10, s01, s11) = (
            12.0 * tau - 6.0,
            6.0 * tau - 4.0,
            6.0 - 12.0 * tau,
            6.0 * tau - 2.0,
        );
        let (ma, mb) = (self.slopes[i], self.slopes[i + 1]);
        let mut out = RefSample::default();
        for j in 0..4 {
            out.pos[j] = h00 * a.pos[j] + h10 * h * ma[j] + h01 * b.pos[j] + h11 * h * mb[j];
            out.vel[j] = (d00 * a.pos[j] + d01 * b.pos[j]) / h + d10 * ma[j] + d11 * mb[j];
            out.acc[j] = match (a.acc, b.acc) {
                (Some(aa), Some(ab)) => aa[j] + tau * (ab[j] - aa[j]),
                _ => (s00 * a.pos[j] + s01 * b.pos[j]) / (h * h) + (s10 * ma[j] + s11 * mb[j]) / h,
            };
        }
        out
    }
}

/// `raw` shifted by a whole number of turns to lie within π of `near`.
fn unwrap_near(raw: f64, near: f64) -> f64 {
    raw + TAU * libm::round((near - raw) / TAU)
}

fn slopes(s: &[PathSample]) -> Vec<[f64; 4]> {
    let n = s.len();
    (0..n)
        .map(|i| {
            if let Some(v) = s[i].vel {
                return v;
            }
            let mut m = [0.0; 4];
            for j in 0..4 {
                m[j] = if n < 2 {
                    0.0
                } else if i == 0 {
                    (s[1].pos[j] - s[0].pos[j]) / (s[1].t - s[0].t)
                } else if i == n - 1 {
                    (s[n - 1].pos[j] - s[n - 2].pos[j]) / (s[n - 1].t - s[n - 2].t)
                } else {
                    let (hm, hp) = (s[i].t - s[i - 1].t, s[i + 1].t - s[i].t);
                    (hm * hm * (s[i + 1].pos[j] - s[i].pos[j])
                        + hp * hp * (s[i].pos[j] - s[i - 1].pos[j]))
                        / (hm * hp * (hm + hp))
                };
            }
            m
        })
        .collect()
}

/// Why a reference CSV was refused: the line (1-based, the header is line 1) and the problem.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("reference CSV line {line}: {problem}")]
pub struct CsvError {
    pub line: usize,
    pub problem: String,
}

/// Column groups a reference CSV may have: the pose is required, each
/// derivative group is all-or-nothing.
const POSE: [&str; 5] = ["t", "x", "y", "z", "psi"];
const VEL: [&str; 4] = ["vx", "vy", "vz", "dpsi"];
const ACC: [&str; 4] = ["ax", "ay", "az", "ddpsi"];

/// Reads a reference CSV: a header naming `t,x,y,z,psi` (any order), optionally
/// `vx,vy,vz,dpsi` and `ax,ay,az,ddpsi`; then one row per sample, at strictly
/// increasing times, at least two rows. Blank lines and lines starting with `#`
/// are skipped.
pub fn parse_csv(text: &str) -> Result<Vec<PathSample>, CsvError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines.next().ok_or(CsvError {
        line: 1,
        problem: "empty file: expected a header `t,x,y,z,psi`".into(),
    })?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| cols.iter().position(|c| *c == name);
    let pose: Vec<usize> = POSE
        .iter()
        .map(|n| {
            find(n).ok_or_else(|| CsvError {
                line: hline,
                problem: format!("the header lacks column `{n}` (it needs t,x,y,z,psi)"),
            })
        })
        .collect::<Result<_, _>>()?;
    let group = |names: [&str; 4]| -> Result<Option<Vec<usize>>, CsvError> {
        let found: Vec<Option<usize>> = names.iter().map(|n| find(n)).collect();
        match found.iter().filter(|f| f.is_some()).count() {
            0 => Ok(None),
            4 => Ok(Some(found.into_iter().flatten().collect())),
            _ => Err(CsvError {
                line: hline,
                problem: format!("give all of {} or none", names.join(",")),
            }),
        }
    };
    let (vel, acc) = (group(VEL)?, group(ACC)?);
    for c in &cols {
        if !POSE.contains(c) && !VEL.contains(c) && !ACC.contains(c) {
            return Err(CsvError {
                line: hline,
                problem: format!("unknown column `{c}`"),
            });
        }
    }
    let mut out: Vec<PathSample> = Vec::new();
    for (line, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != cols.len() {
            return Err(CsvError {
                line,
                problem: format!("{} values where the header has {}", cells.len(), cols.len()),
            });
        }
        let value = |k: usize| -> Result<f64, CsvError> {
            let v: f64 = cells[k].parse().map_err(|_| CsvError {
                line,
                problem: format!("`{}` (column {}) is not a number", cells[k], cols[k]),
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(CsvError {
                    line,
                    problem: format!("column {} must be finite, got {}", cols[k], cells[k]),
                })
            }
        };
        let four = |ix: &[usize]| -> Result<[f64; 4], CsvError> {
            Ok([value(ix[0])?, value(ix[1])?, value(ix[2])?, value(ix[3])?])
        };
        let t = value(pose[0])?;
        if let Some(p) = out.last()
            && t <= p.t
        {
            return Err(CsvError {
                line,
                problem: format!("times must increase: t = {t} follows {}", p.t),
            });
        }
        out.push(PathSample {
            t,
            pos: four(&pose[1..])?,
            vel: vel.as_deref().map(four).transpose()?,
            acc: acc.as_deref().map(four).transpose()?,
        });
    }
    if out.len() < 2 {
        return Err(CsvError {
            line: hline,
            problem: format!("needs at least two rows, got {}", out.len()),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Central-difference check of a sampled reference's velocity and acceleration.
    fn check_derivatives(c: &Compiled, t: f64, tol_v: f64, tol_a: f64) {
        let h = 1e-5;
        let (m, p, z) = (c.sample(t - h), c.sample(t + h), c.sample(t));
        for j in 0..4 {
            let v = (p.pos[j] - m.pos[j]) / (2.0 * h);
            let a = (p.vel[j] - m.vel[j]) / (2.0 * h);
            assert!(
                (v - z.vel[j]).abs() < tol_v,
                "t {t} axis {j}: vel {} vs {v}",
                z.vel[j]
            );
            assert!(
                (a - z.acc[j]).abs() < tol_a,
                "t {t} axis {j}: acc {} vs {a}",
                z.acc[j]
            );
        }
    }

    #[test]
    fn orbits_feed_their_own_derivatives_forward() {
        for follow in [YawMode::Hold, YawMode::Follow] {
            let o = Orbit {
                yaw: follow,
                ..Default::default()
            };
            for path in [Path::Circle(o), Path::FigureEight(o)] {
                let c = Compiled::new(&path);
                for t in [0.3, 4.9, 7.7, 13.0, 26.1] {
                    check_derivatives(&c, t, 1e-6, 1e-5);
                }
            }
        }
    }

    #[test]
    fn followed_heading_is_continuous_over_laps() {
        let o = Orbit {
            yaw: YawMode::Follow,
            ..Default::default()
        };
        for path in [Path::Circle(o), Path::FigureEight(o)] {
            let c = Compiled::new(&path);
            let mut prev = c.sample(0.0).pos[3];
            for k in 1..=6000 {
                let psi = c.sample(k as f64 * 0.01).pos[3];
                assert!(
                    (psi - prev).abs() < 0.05,
                    "{path:?} jumps at t = {}",
                    k as f64 * 0.01
                );
                prev = psi;
            }
        }
        // On the circle the heading is ωt + π/2.
        let c = Compiled::new(&Path::Circle(o));
        let t = 33.0;
        assert!((c.sample(t).pos[3] - (TAU / o.period * t + 0.5 * PI)).abs() < 1e-12);
    }

    #[test]
    fn estimated_slopes_follow_a_smooth_series() {
        // x = sin t sampled every 0.05 s, unevenly jittered; no derivative columns.
        let mut text = String::from("t,x,y,z,psi\n");
        for i in 0..200 {
            let t = i as f64 * 0.05 + if i % 2 == 1 { 0.01 } else { 0.0 };
            text.push_str(&format!("{t},{},0,0.5,0\n", libm::sin(t)));
        }
        let s = parse_csv(&text).expect("valid");
        let c = Compiled::new(&Path::Samples(s));
        for t in [1.0, 2.02, 5.55] {
            let r = c.sample(t);
            assert!((r.pos[0] - libm::sin(t)).abs() < 1e-5, "{t}");
            assert!((r.vel[0] - libm::cos(t)).abs() < 2e-3, "{t}: {}", r.vel[0]);
            assert!((r.acc[0] + libm::sin(t)).abs() < 0.1, "{t}: {}", r.acc[0]);
        }
    }

    #[test]
    fn bad_csv_rows_name_their_line() {
        for (text, line, what) in [
            ("", 1, "empty"),
            ("t,x,y,z\n0,0,0,0\n", 1, "lacks column `psi`"),
            ("t,x,y,z,psi,vx\n0,0,0,0,0,0\n", 1, "all of vx,vy,vz,dpsi"),
            ("t,x,y,z,psi,w\n", 1, "unknown column `w`"),
            ("t,x,y,z,psi\n0,0,0,0,0\n1,0,0,0\n", 3, "4 values"),
            ("t,x,y,z,psi\n0,0,0,0,0\n1,a,0,0,0\n", 3, "`a` (column x)"),
            (
                "t,x,y,z,psi\n0,0,0,0,0\n0,1,0,0,0\n",
                3,
                "times must increase",
            ),
            ("t,x,y,z,psi\n0,0,0,0,0\n1,inf,0,0,0\n", 3, "must be finite"),
            ("t,x,y,z,psi\n0,0,0,0,0\n", 1, "at least two rows"),
        ] {
            let e = parse_csv(text).expect_err(text);
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.to_string().contains(what), "{text:?}: {e}");
        }
        let ok =
            parse_csv("# a comment\nt,x,y,z,psi\n\n0,0,0,0.5,0\n1,1,0,0.5,0\n").expect("valid");
        assert_eq!(ok.len(), 2);
    }
}
