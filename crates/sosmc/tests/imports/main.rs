//! The core's top modules (`scenario`, `sim`, `actuation`, `mixer`,
//! `sensing`, `batch`, …) import one way: no circle among them, read from
//! `src/**/*.rs` by [`graph`] (both targets and every `cfg` at once). The
//! crate root is left out as an importer: it declares and re-exports them all.

mod graph;

use graph::{absolute, assert_no_top_circle, circle, file_graph, tokens, top_graph, written};
use std::collections::{BTreeMap, BTreeSet};

#[test]
fn the_top_modules_import_one_way() {
    let (g, why) = top_graph(&file_graph(false));
    // The reading must see the imports it is there to judge, a re-export
    // followed (`crate::Scenario` is `scenario`'s) among them.
    for (a, b) in [
        ("sim", "scenario"),
        ("actuation", "mixer"),
        ("actuation", "scenario"),
        ("sensing", "scenario"),
        ("scenario", "loop_config"),
        ("mixer", "loop_config"),
    ] {
        assert!(g[a].contains(b), "{a} → {b} not seen: {g:?}");
    }
    assert_no_top_circle(&g, &why);
}

#[test]
fn a_circle_is_found_where_there_is_one() {
    let g: BTreeMap<String, BTreeSet<String>> = [
        ("a", vec!["b"]),
        ("b", vec!["c"]),
        ("c", vec!["a", "d"]),
        ("d", vec![]),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v.into_iter().map(String::from).collect()))
    .collect();
    assert_eq!(
        circle(&g),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
    let mut one_way = g.clone();
    one_way.get_mut("c").expect("c").remove("a");
    assert_eq!(circle(&one_way), None);
}

#[test]
fn paths_are_read_as_rust_reads_them() {
    let src = r#"
        // use crate::ignored::x;
        use crate::model::{lab::Side, files::{self, FileAction as F}};
        use super::sibling::f;
        fn g() { let s = "crate::in_a_string::x"; crate::study::runner::go(s); child::h(); }
        mod tests { use super::*; }
    "#;
    let module = vec!["ui".to_string(), "panels".to_string(), "here".to_string()];
    let children = |from: &[String], name: &str| from == module.as_slice() && name == "child";
    let ws = written(&module, &tokens(src), &children, true);
    let got: BTreeSet<Vec<String>> = ws
        .iter()
        .filter_map(|w| absolute(&w.from, &w.path, &children))
        .collect();
    let want: BTreeSet<Vec<String>> = [
        "model::lab::Side",
        "model::files",
        "model::files::FileAction",
        "ui::panels::sibling::f",
        "study::runner::go",
        "ui::panels::here::child::h",
        // `use super::*` in `mod tests`: the file's own module.
        "ui::panels::here",
    ]
    .iter()
    .map(|s| s.split("::").map(String::from).collect())
    .collect();
    assert_eq!(got, want);
}

/// The core's own unit tests run whole flights (`crate::run`) to check a
/// part: they stand above the library as the tests in `tests/` do, so their
/// imports are left out of the core's graph (the lab's test counts them).
#[test]
fn a_test_module_is_left_out_only_when_asked() {
    let src = "use crate::state::State;\n#[cfg(test)]\nmod tests { use crate::sim::run; }\n";
    let module = vec!["metrics".to_string()];
    let none = |_: &[String], _: &str| false;
    let read = |with_tests| -> BTreeSet<Vec<String>> {
        written(&module, &tokens(src), &none, with_tests)
            .iter()
            .filter_map(|w| absolute(&w.from, &w.path, &none))
            .collect()
    };
    let path = |s: &str| -> Vec<String> { s.split("::").map(String::from).collect() };
    assert_eq!(read(false), BTreeSet::from([path("state::State")]));
    assert_eq!(
        read(true),
        BTreeSet::from([path("state::State"), path("sim::run")])
    );
}
