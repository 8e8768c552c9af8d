//! The report assembled: its sections in order as Markdown blocks and
//! figures, the same text for `report.md` and (rendered) for `report.html`.
//! The sections live in `setup_md`, `verdict_md`, `options_md`,
//! `robustness_md`, `fair_md`, `readings_md`, `conditions_md` and
//! `chattering`; the tables in `tables`, the figures in `figures`.
//!
//! Owns the order and the two page formats; imports the sections.

use crate::figures::{Figure, figures, trajectory_figures};
use crate::findings::findings;
use crate::study::{Flown, Study};
use crate::svg;
use crate::tables::metrics_table;
use crate::verdict::{Verdict, verdicts};
use std::fmt::Write;

/// One piece of the report.
#[derive(Clone, Debug)]
pub enum Block {
    Md(String),
    /// An index into the figures, with its caption.
    Figure(usize, String),
}

/// The whole report as blocks, with its figures and verdicts.
pub fn blocks(s: &Study) -> (Vec<Block>, Vec<Figure>, Vec<Verdict>) {
    let figs = figures(s);
    let f = findings(s);
    let vs = verdicts(&f);
    let mut b = Vec::new();
    let mut head = format!(
        "# Reproducing \"Second Order Sliding Mode Controller Design with Optimum Characteristic Equation for Quadrotors\"\n\n\
         Written by `sosmc reproduce` (sosmc-report {}). Every number below comes from the runs this report \
         made; each verdict is computed from these numbers by the rules in `crates/sosmc-report/src/verdict.rs` \
         (a design beats the reference on a claim when it is better on every metric of the claim, values that \
         read the same at 4 digits being level).\n\n",
        env!("CARGO_PKG_VERSION")
    );
    head.push_str(&crate::verdict_md::verdicts_md(&vs));
    b.push(Block::Md(head));
    b.push(Block::Md(crate::setup_md::setup_md(s)));
    b.push(Block::Md(crate::setup_md::designs_md(s)));
    b.push(Block::Md(
        "## Figures\n\nEvery preset on each quantity the paper plots (samples every 10 ms, drawn every 50 ms); \
         colours as in the lab: `reference` blue (the lab's A), `s33` orange (B), the setpoint grey.\n"
            .into(),
    ));
    let n_traj = trajectory_figures();
    for (i, (_, _, cap)) in figs.iter().enumerate().take(n_traj) {
        b.push(Block::Figure(i, cap.clone()));
    }
    let flown: Vec<&Flown> = s.presets.iter().collect();
    b.push(Block::Md(format!(
        "## Metrics\n\nAs `sosmc compare --preset reference --preset table1 --preset s33 --preset eq19 --preset eq19-complex` \
         prints them (lower is better on every row).\n\n{}\n### The metrics, as defined in `docs/model.md`\n\n{}",
        metrics_table(&flown),
        crate::setup_md::model_section("Metrics")
    )));
    b.push(Block::Md(crate::fair_md::speed_md(s)));
    b.push(Block::Md(crate::readings_md::step_md(s)));
    b.push(Block::Md(crate::readings_md::offset_md(s)));
    b.push(Block::Md(crate::readings_md::section4_md(s)));
    b.push(Block::Md(crate::conditions_md::conditions_md(s, &vs)));
    b.push(Block::Md(crate::chattering::chattering_md(&s.chattering)));
    b.push(Block::Md(crate::setup_md::poles_md(s)));
    b.push(Block::Md(crate::options_md::options_md(s)));
    b.push(Block::Md(crate::options_md::optimiser_md(s)));
    b.push(Block::Md(crate::robustness_md::robustness_md(s)));
    for (i, (_, _, cap)) in figs.iter().enumerate().skip(n_traj) {
        b.push(Block::Figure(i, cap.clone()));
    }
    (b, figs, vs)
}

/// The blocks as one Markdown file, figures as images beside it.
pub fn markdown(blocks: &[Block], figs: &[Figure]) -> String {
    let mut out = String::new();
    for b in blocks {
        match b {
            Block::Md(t) => {
                out.push_str(t);
                out.push('\n');
            }
            Block::Figure(i, cap) => {
                let name = figs.get(*i).map_or("", |f| f.0.as_str());
                let _ = write!(out, "![{}]({name})\n\n", cap.replace(['[', ']'], ""));
            }
        }
    }
    out
}

/// The blocks as one self-contained HTML page, figures inline.
pub fn html(blocks: &[Block], figs: &[Figure]) -> String {
    use pulldown_cmark::{Options, Parser, html::push_html};
    let mut out = String::from(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Reproducing the paper: sosmc-lab report</title>\
         <style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\
         table{border-collapse:collapse;margin:1em 0;font-size:0.9em}td,th{border:1px solid #ccc;padding:2px 6px}\
         th{background:#f2f2f2}figure{margin:1.5em 0}figcaption{font-size:0.9em;color:#555}\
         code{background:#f4f4f4;padding:0 2px}</style></head><body>\n",
    );
    for b in blocks {
        match b {
            Block::Md(t) => push_html(&mut out, Parser::new_ext(t, Options::ENABLE_TABLES)),
            Block::Figure(i, cap) => {
                if let Some((_, svg, _)) = figs.get(*i) {
                    let _ = writeln!(
                        out,
                        "<figure>{svg}<figcaption>{}</figcaption></figure>",
                        svg::escape(cap)
                    );
                }
            }
        }
    }
    out.push_str("</body></html>\n");
    out
}
