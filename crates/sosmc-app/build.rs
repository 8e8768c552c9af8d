//! Detects whether the 3D view (`src/view3d/mod.rs`, written separately) is present,
//! so the crate builds with a flat placeholder view until it lands.
fn main() {
    println!("cargo:rustc-check-cfg=cfg(sosmc_view3d)");
    println!("cargo:rerun-if-changed=src/view3d");
    if std::path::Path::new("src/view3d/mod.rs").exists() {
        println!("cargo:rustc-cfg=sosmc_view3d");
    }
}
