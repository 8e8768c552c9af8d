//! The README's "Reproducing the paper" table is generated (`sosmc reproduce
//! --readme-table`) and must match what `sosmc compare` prints, digit for digit.

mod common;

mod reproduce_support;

use common::sosmc;

const BEGIN: &str = "<!-- reproduce:table -->";
const END: &str = "<!-- /reproduce:table -->";

/// The compare labels behind each README row, in order.
const ROWS: [(&str, &str); 8] = [
    ("RMSE x (m)", "RMSE y (m)"),
    ("steady-state error x (m)", "steady-state error y (m)"),
    ("2 % settling x (s)", "2 % settling y (s)"),
    ("off-axis excursion x (m)", "off-axis excursion y (m)"),
    ("zero crossings x", "zero crossings y"),
    ("peak |phi| (rad)", "peak |theta| (rad)"),
    ("chattering Σ|Δu2|", "chattering Σ|Δu3|"),
    ("steps needing ω² < 0", ""),
];

fn readme_block() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md");
    let text = std::fs::read_to_string(path).expect("README.md");
    let a = text.find(BEGIN).expect("the README has the begin marker") + BEGIN.len();
    let b = text.find(END).expect("the README has the end marker");
    text[a..b].trim().to_string() + "\n"
}

/// Checks a README table against compare's rows; Err names the first difference.
fn check(block: &str, compare: &[(String, Vec<String>)]) -> Result<(), String> {
    let rows = reproduce_support::md_rows(block);
    let body: Vec<&(String, Vec<String>)> = rows.iter().filter(|(l, _)| l != "metric").collect();
    if body.len() != ROWS.len() {
        return Err(format!("{} rows, want {}", body.len(), ROWS.len()));
    }
    let cells_of = |label: &str| {
        compare
            .iter()
            .find(|(l, _)| l == label)
            .map(|(_, c)| c.clone())
            .ok_or_else(|| format!("compare prints no row `{label}`"))
    };
    for ((_, cells), (a, b)) in body.iter().zip(ROWS) {
        let ca = cells_of(a)?;
        let cb = if b.is_empty() {
            None
        } else {
            Some(cells_of(b)?)
        };
        for (j, cell) in cells.iter().enumerate() {
            // compare marks the better value " *"; the README makes it bold.
            let want = |c: &str| {
                c.strip_suffix(" *")
                    .map_or_else(|| c.to_string(), |v| format!("**{v}**"))
            };
            let mut w = want(&ca[j]);
            if let Some(cb) = &cb {
                w = format!("{w} / {}", want(&cb[j]));
            }
            if *cell != w {
                return Err(format!(
                    "row `{a}`, column {j}: README `{cell}`, compare `{w}`"
                ));
            }
        }
    }
    Ok(())
}

#[test]
fn the_readme_table_is_what_compare_prints() {
    let block = readme_block();
    let compare = reproduce_support::compare_rows();
    check(&block, &compare).unwrap_or_else(|e| panic!("README drifted from sosmc compare: {e}"));
    // And it is the generator's output, byte for byte.
    let out = sosmc(&["reproduce", "--readme-table"]);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    assert_eq!(
        block, out.stdout,
        "README.md's table is not `sosmc reproduce --readme-table`'s"
    );
    // The check can fail: one changed digit is caught.
    let changed = block.replacen("0.1253", "0.1254", 1);
    assert_ne!(changed, block, "the table shows reference's RMSE x");
    assert!(
        check(&changed, &compare).is_err(),
        "a changed digit must fail"
    );
}
