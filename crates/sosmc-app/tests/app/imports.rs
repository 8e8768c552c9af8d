//! The lab's modules import one way: no circle among its top modules (`app`,
//! `model`, `study`, `ui`, `view3d`, `platform`, `web`), nor among its files.
//!
//! Read from the sources as text by the core's reader
//! (`crates/sosmc/tests/imports/graph.rs`, which says what it reads; its own
//! tests are there): both targets at once, so a graph without circles here has
//! none natively nor on wasm32 (each target's graph is a part of it).

#[path = "../../../sosmc/tests/imports/graph.rs"]
mod graph;

use graph::{assert_no_top_circle, circle, file_graph, top_graph};

#[test]
fn the_top_modules_import_one_way() {
    let (g, why) = top_graph(&file_graph(true));
    // The reading must see the imports it is there to judge.
    for (a, b) in [
        ("app", "ui"),
        ("ui", "model"),
        ("study", "model"),
        ("web", "app"),
    ] {
        assert!(g[a].contains(b), "{a} → {b} not seen: {g:?}");
    }
    assert_no_top_circle(&g, &why);
}

/// A file's use of its own folder's `mod.rs` (its parent, or further up) is
/// left out here: a folder is one unit to the rest of the crate, its `mod.rs`
/// declares its files and holds what they share (`super::warn_color`), and
/// Rust lets a child see its parent's private items for that reason. Every
/// other use counts, a folder's `mod.rs` using its own files included.
#[test]
fn the_files_import_one_way() {
    let mut g = file_graph(true);
    assert!(g["app"].contains("ui::panels::controls"), "{:?}", g["app"]);
    assert!(
        g["ui::panels::controls"].contains("ui::panels::shared"),
        "{:?}",
        g["ui::panels::controls"]
    );
    for (a, bs) in g.iter_mut() {
        bs.retain(|b| !(b == "crate" || a.starts_with(&format!("{b}::"))));
    }
    if let Some(c) = circle(&g) {
        panic!("the files import in a circle {}", c.join(" → "));
    }
}
