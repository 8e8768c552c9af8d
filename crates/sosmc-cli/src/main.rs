//! `sosmc`: the headless front end of the lab. Parsing is in [`args`], each
//! command in its own file; every number printed comes from the `sosmc` library.
//!
//! Exit codes: 0 ok, 2 bad input (clap's code for a bad command line too),
//! 3 a run diverged.

mod args;
mod batch;
mod bench;
mod compare;
mod csv;
mod exit;
mod export;
mod firmware;
mod margins;
mod merge;
mod montecarlo;
mod optimize;
mod overrides;
mod poles;
mod presets;
mod report;
mod reproduce;
mod run;
mod study;
mod sweep;
mod table;
mod throughput;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // clap prints its own message and exits: 0 for --help/--version, 2 for a bad command line.
    let cli = args::Cli::parse();
    let result = match &cli.command {
        args::Command::Run(a) if firmware::chosen(&a.design) => firmware::run(a),
        args::Command::Run(a) if a.firmware.fw_rate.is_some() => {
            Err(firmware::rate_without_firmware())
        }
        args::Command::Run(a) => run::run(a),
        args::Command::Compare(a) => compare::compare(a),
        args::Command::Presets(a) => Ok(presets::presets(a)),
        args::Command::Bench(a) if firmware::chosen(&a.design) => Err(firmware::refuse("bench")),
        args::Command::Bench(a) => bench::bench(a),
        args::Command::Poles(a) if firmware::chosen(&a.design) => Err(firmware::refuse("poles")),
        args::Command::Poles(a) => poles::poles(a),
        args::Command::Montecarlo(a) => montecarlo::montecarlo(a).map(exit::Status::Code),
        args::Command::Batch(a) => batch::batch(a).map(exit::Status::Code),
        args::Command::Sweep(a) => sweep::sweep(a).map(exit::Status::Code),
        args::Command::Optimize(a) => optimize::run(a).map(exit::Status::Code),
        args::Command::Merge(a) => merge::merge(a).map(exit::Status::Code),
        args::Command::Margins(a) => margins::margins(a),
        args::Command::Reproduce(a) => reproduce::reproduce(a),
        args::Command::Export(a) => export::export(a),
    };
    match result {
        Ok(status) => ExitCode::from(status.code()),
        Err(exit::BadInput(msg)) => {
            exit::warn(&format!("error: {msg}"));
            ExitCode::from(exit::BAD_INPUT)
        }
    }
}
