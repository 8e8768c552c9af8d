//! What the reproduce tests share: `sosmc compare`'s table and a Markdown table, as rows.

#![allow(dead_code)] // each test file uses part of this

use super::common::sosmc;

pub const PRESETS: [&str; 5] = ["reference", "table1", "s33", "eq19", "eq19-complex"];

/// `sosmc compare` on the five presets, as (label, cells) per table row.
/// Cells are at least two spaces apart, and no label or cell holds two
/// spaces in a row, so a run of two or more spaces separates them.
pub fn compare_rows() -> Vec<(String, Vec<String>)> {
    let mut args = vec!["compare"];
    for p in PRESETS {
        args.extend(["--preset", p]);
    }
    let out = sosmc(&args);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    let lines: Vec<&str> = out.stdout.lines().collect();
    let h = lines
        .iter()
        .position(|l| l.starts_with("metric"))
        .expect("a header");
    let mut rows = Vec::new();
    for l in &lines[h + 2..] {
        if l.is_empty() {
            break;
        }
        let cells: Vec<String> = l
            .split("  ")
            .map(str::trim)
            .filter(|c| !c.is_empty())
            .map(String::from)
            .collect();
        assert_eq!(cells.len(), PRESETS.len() + 1, "row `{l}`");
        rows.push((cells[0].clone(), cells[1..].to_vec()));
    }
    rows
}

/// The rows of a Markdown table: (first cell, other cells), `\|` unescaped.
pub fn md_rows(text: &str) -> Vec<(String, Vec<String>)> {
    text.lines()
        .filter(|l| l.starts_with("| ") && l.ends_with(" |"))
        .map(|l| {
            let inner = &l[2..l.len() - 2];
            let mut cells: Vec<String> = inner
                .split(" | ")
                .map(|c| c.replace("\\|", "|").trim().to_string())
                .collect();
            let first = cells.remove(0);
            (first, cells)
        })
        .collect()
}
