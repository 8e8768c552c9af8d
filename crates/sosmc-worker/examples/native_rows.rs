//! The native rows of a batch, in the text the web workers send
//! (`sosmc_worker::encode_row`), for the browser test to compare with.
//!
//!     cargo run -p sosmc-worker --example native_rows -- SPEC.json [FIRST COUNT]
//!
//! Prints a JSON array of the rows of runs FIRST..FIRST+COUNT (default: all),
//! one after another on this thread, then on stderr the time per run.

use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: native_rows SPEC.json [FIRST COUNT]");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2);
    });
    let spec = sosmc_worker::parse_spec(&text).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let num = |i: usize, default: usize| {
        args.get(i).map_or(default, |s| {
            s.parse().unwrap_or_else(|_| {
                eprintln!("not a number: {s}");
                std::process::exit(2)
            })
        })
    };
    let first = num(1, 0);
    let count = num(2, spec.len().saturating_sub(first));
    let t0 = Instant::now();
    match sosmc_worker::rows_text(&spec, first..first + count) {
        Ok(rows) => {
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            println!("{rows}");
            eprintln!(
                "native_rows: {count} runs in {ms:.1} ms ({:.2} ms per run, one thread)",
                ms / count.max(1) as f64
            );
        }
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
