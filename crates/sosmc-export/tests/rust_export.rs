//! The Rust export compiles against `sosmc-fw` and is the scenario's configuration:
//! `tests/exported/paper.rs` is `sosmc export --format rust` of the paper's
//! scenario, included here as code, and compared with what the export writes now.

#[allow(dead_code)]
mod exported {
    include!("exported/paper.rs");
}

#[test]
fn the_rust_export_is_the_configuration() {
    assert_eq!(
        exported::CONFIG,
        sosmc_export::fw_config::<f32>(&sosmc::Scenario::default())
    );
    assert_eq!(exported::SCENARIO, "paper");
    const { assert!(!exported::FORCED) };
}

#[test]
fn the_committed_export_is_current() {
    let now = sosmc_export::export(
        &sosmc::Scenario::default(),
        "the paper's scenario (the default)",
        false,
    )
    .expect("exports")
    .render(sosmc_export::Format::Rust);
    let committed = include_str!("exported/paper.rs");
    assert!(
        now == committed,
        "tests/exported/paper.rs is stale: regenerate with `sosmc export --format rust`"
    );
}
