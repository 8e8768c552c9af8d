//! The test vectors: the f32 firmware matches the f64 core's file natively and
//! through the C ABI; a wrong gain in the export fails it; a file whose rows do
//! not match its header is refused naming the line.

use serde_json::Value;
use sosmc::Scenario;
use sosmc_export::vectors::{self, COLUMNS, Vectors};
use sosmc_export::{config_from_json, convert, export, fw_config};
use sosmc_fw_c::{SosmcFwConfig, SosmcFwController, SosmcFwInput, SosmcFwOutput};

fn paper_vectors() -> (Scenario, Vectors) {
    let sc = Scenario::default();
    let text = vectors::generate(&sc, "the paper's scenario", 400, 400, 1).expect("vectors");
    (sc, vectors::parse(&text).expect("its own file parses"))
}

#[test]
fn f32_firmware_matches_the_f64_core_natively() {
    let (sc, v) = paper_vectors();
    assert_eq!(v.rows.len(), 800);
    let c = vectors::check(&v, fw_config::<f32>(&sc)).expect("valid");
    assert!(c.passed(), "{:?}", c.failures);
    eprintln!("worst |Δ|/tolerance (u1..u4, ω²): {:?}", c.worst);
    // The f64 firmware is the core bit for bit: far inside.
    let c64 = vectors::check(&v, fw_config::<f64>(&sc)).expect("valid");
    assert!(
        c64.passed() && c64.worst.iter().all(|w| *w < 1e-3),
        "{:?}",
        c64.worst
    );
}

#[test]
fn the_pid_vectors_match_too() {
    let mut sc = Scenario::default();
    sc.controller.kind = sosmc::ControllerKind::Pid;
    let v = vectors::parse(&vectors::generate(&sc, "pid", 200, 200, 2).expect("vectors"))
        .expect("parses");
    let c = vectors::check(&v, fw_config::<f32>(&sc)).expect("valid");
    assert!(c.passed(), "{:?}", c.failures);
}

/// The exported JSON with one number changed.
fn edited(json: &str, path: &[&str], index: Option<usize>, factor: f64) -> String {
    let mut v: Value = serde_json::from_str(json).expect("JSON");
    let mut cur = &mut v;
    for p in path {
        cur = cur.get_mut(*p).expect("field");
    }
    if let Some(i) = index {
        cur = cur.get_mut(i).expect("element");
    }
    let x = cur.as_f64().expect("number");
    *cur = Value::from(x * factor);
    v.to_string()
}

#[test]
fn a_wrong_gain_in_the_export_fails_the_vectors() {
    let (sc, v) = paper_vectors();
    let json = export(&sc, "the paper's scenario", false)
        .expect("exports")
        .render(sosmc_export::Format::Json);
    // The export read back unchanged passes.
    let back = config_from_json(&json).expect("reads back");
    assert!(
        vectors::check(&v, convert::<f32>(&back))
            .expect("valid")
            .passed()
    );
    for (path, index, factor) in [
        (&["sosmc", "eps"][..], Some(2), 1.05),
        (&["sosmc", "x_theta"][..], Some(1), 1.01),
        (&["sosmc", "n"][..], Some(0), 0.98),
        (&["model", "m"][..], None, 1.01),
        (&["sosmc", "boundary_layer"][..], None, 1.1),
    ] {
        let wrong = config_from_json(&edited(&json, path, index, factor)).expect("reads back");
        let c = vectors::check(&v, convert::<f32>(&wrong)).expect("valid");
        assert!(!c.passed(), "{path:?}[{index:?}] × {factor} went unnoticed");
        assert!(c.failed > 10, "{path:?}: only {} rows failed", c.failed);
    }
}

#[test]
fn through_the_c_abi() {
    let (sc, v) = paper_vectors();
    let json = export(&sc, "the paper's scenario", false)
        .expect("exports")
        .render(sosmc_export::Format::Json);
    let cfg: SosmcFwConfig =
        sosmc_export::c_config(&convert::<f32>(&config_from_json(&json).expect("reads")));
    let mut ctl = SosmcFwController { opaque: [0; 96] };
    // SAFETY: valid pointers to live values.
    assert_eq!(unsafe { sosmc_fw_c::sosmc_fw_init(&mut ctl, &cfg) }, 0);
    let mut worst = 0.0f64;
    for row in &v.rows {
        let inp = SosmcFwInput {
            state: row.x.map(|x| x as f32),
            pos: row.r.pos.map(|x| x as f32),
            vel: row.r.vel.map(|x| x as f32),
            acc: row.r.acc.map(|x| x as f32),
        };
        let mut out = SosmcFwOutput::default();
        // SAFETY: valid pointers to live values.
        let st = unsafe { sosmc_fw_c::sosmc_fw_step(&mut ctl, &inp, &mut out) };
        assert_eq!(
            st & (sosmc_fw_c::SOSMC_FW_INPUT_NOT_FINITE | sosmc_fw_c::SOSMC_FW_OUTPUT_NOT_FINITE),
            0
        );
        for i in 0..4 {
            let d = (f64::from(out.u[i]) - row.u[i]).abs();
            let tol = sosmc_export::tolerance::u_tolerance(i, row.u[i]);
            assert!(
                d <= tol,
                "line {}: u{} {} against {}",
                row.line,
                i + 1,
                out.u[i],
                row.u[i]
            );
            worst = worst.max(d / tol);
        }
    }
    assert!(worst > 0.0, "f32 should differ from f64 somewhere");
}

#[test]
fn a_file_that_does_not_match_its_header_is_refused_by_line() {
    let sc = Scenario::default();
    let text = vectors::generate(&sc, "paper", 3, 0, 1).expect("vectors");
    let lines: Vec<&str> = text.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.starts_with("t "))
        .expect("column names")
        + 1;
    // A row with one number too few.
    let mut short: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let n = short.len();
    short[n - 2] = short[n - 2].rsplit_once(' ').expect("fields").0.to_string();
    let e = vectors::parse(&short.join("\n")).expect_err("short row");
    assert!(
        e.starts_with(&format!("line {}:", n - 1)) && e.contains("32 numbers"),
        "{e}"
    );
    // A word where a number belongs.
    let mut word: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    word[header] = word[header]
        .replacen(' ', " x ", 1)
        .split(' ')
        .take(COLUMNS.len())
        .collect::<Vec<_>>()
        .join(" ");
    let e = vectors::parse(&word.join("\n")).expect_err("a word");
    assert!(
        e.starts_with(&format!("line {}, column phi:", header + 1)),
        "{e}"
    );
    // Column names that differ from the format's.
    let renamed = text.replacen("theta dtheta", "dtheta theta", 1);
    let e = vectors::parse(&renamed).expect_err("renamed");
    assert!(e.starts_with(&format!("line {header}:")), "{e}");
    // A row count that disagrees with `# rows:`.
    let e = vectors::parse(&lines[..n - 1].join("\n")).expect_err("a row missing");
    assert!(e.contains("rows: 3"), "{e}");
}
