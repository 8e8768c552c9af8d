//! `include/sosmc_fw.h` is what cbindgen generates from `src/lib.rs` now: a
//! change to the ABI that is not carried into the header fails here.
//! `SOSMC_BLESS=1 cargo test -p sosmc-fw-c --test header` rewrites it.

use std::path::Path;

#[test]
fn header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config =
        cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml reads");
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut generated);
    let generated = String::from_utf8(generated).expect("UTF-8");
    let path = dir.join("include/sosmc_fw.h");
    if std::env::var_os("SOSMC_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("header written");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/sosmc_fw.h differs from what cbindgen generates now; rerun with SOSMC_BLESS=1"
    );
}
