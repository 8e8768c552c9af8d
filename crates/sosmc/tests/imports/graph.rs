//! A crate's import graph read from its sources as text, shared by the
//! core's and the lab's import tests (the lab's includes this file by path).
//!
//! Every `crate::…`, `super::…`, `self::…` path and every path that starts at
//! a child module, in `use` lines and inline, use groups expanded, comments
//! and strings left out, a `pub use` followed to what it re-exports. Every
//! `cfg` at once: a path behind `cfg(target_arch = "wasm32")` counts as much
//! as a native one, so a graph without circles here has none on any target.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A token of Rust source, as much as the paths need.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    Ident(String),
    /// `::`
    Sep,
    Open,
    Close,
    Comma,
    Semi,
    Other,
}

/// The tokens of `src`, comments, strings and character literals left out.
pub fn tokens(src: &str) -> Vec<Tok> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        let next = c.get(i + 1).copied();
        if ch == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if ch == 'r' && (next == Some('"') || (next == Some('#') && raw_string_at(&c, i))) {
            // r"…", r#"…"#: ends at a quote followed by as many hashes.
            let mut j = i + 1;
            let mut hashes = 0;
            while c[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            while j < c.len() {
                if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            i = j;
            out.push(Tok::Other);
        } else if ch == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(Tok::Other);
        } else if ch == '\'' {
            // A character literal ('x', '\n', '\u{..}'); otherwise a lifetime.
            if next == Some('\\') {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if c.get(i + 2) == Some(&'\'') {
                i += 3;
            } else {
                i += 1;
            }
            out.push(Tok::Other);
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Tok::Ident(c[start..i].iter().collect()));
        } else if ch == ':' && next == Some(':') {
            out.push(Tok::Sep);
            i += 2;
        } else if ch.is_whitespace() {
            i += 1;
        } else {
            out.push(match ch {
                '{' => Tok::Open,
                '}' => Tok::Close,
                ',' => Tok::Comma,
                ';' => Tok::Semi,
                _ => Tok::Other,
            });
            i += 1;
        }
    }
    out
}

/// Whether `r` at `i` opens a raw string `r#…"` (not an identifier such as `r#type`).
pub fn raw_string_at(c: &[char], i: usize) -> bool {
    let mut j = i + 1;
    while c.get(j) == Some(&'#') {
        j += 1;
    }
    c.get(j) == Some(&'"')
}

/// A path as written, from the module (file module and inline modules) it stands in.
pub struct Written {
    pub from: Vec<String>,
    pub path: Vec<String>,
    /// Written as `pub use`: the module re-exports the path's last item.
    pub reexport: bool,
}

/// The path's segments from `toks[i]` on: returns the paths (several with a
/// use group) and the index after them.
pub fn path_at(toks: &[Tok], mut i: usize) -> (Vec<Vec<String>>, usize) {
    let mut seg = Vec::new();
    loop {
        match toks.get(i) {
            Some(Tok::Ident(s)) => {
                seg.push(s.clone());
                i += 1;
            }
            Some(Tok::Open) => {
                let (group, j) = group_at(toks, i + 1);
                let paths = group
                    .into_iter()
                    .map(|g| seg.iter().cloned().chain(g).collect())
                    .collect();
                return (paths, j);
            }
            _ => return (vec![seg], i),
        }
        if toks.get(i) == Some(&Tok::Sep) {
            i += 1;
        } else {
            return (vec![seg], i);
        }
    }
}

/// The items of a use group after its `{`, each a path (`self` an empty one).
pub fn group_at(toks: &[Tok], mut i: usize) -> (Vec<Vec<String>>, usize) {
    let mut out = Vec::new();
    loop {
        match toks.get(i) {
            None => return (out, i),
            Some(Tok::Close) => return (out, i + 1),
            Some(Tok::Comma) => i += 1,
            Some(Tok::Ident(_)) | Some(Tok::Open) => {
                let (paths, j) = path_at(toks, i);
                for mut p in paths {
                    if p.first().map(String::as_str) == Some("self") {
                        p.remove(0);
                    }
                    out.push(p);
                }
                // `as alias`
                i = j;
                if let Some(Tok::Ident(s)) = toks.get(i)
                    && s == "as"
                {
                    i += 2;
                }
            }
            Some(_) => i += 1,
        }
    }
}

/// Whether the `mod` at `toks[i]` follows `#[cfg(test)]`.
fn after_cfg_test(toks: &[Tok], i: usize) -> bool {
    i >= 5
        && toks[i - 5] == Tok::Ident("cfg".into())
        && toks[i - 4] == Tok::Other
        && toks[i - 3] == Tok::Ident("test".into())
        && toks[i - 2] == Tok::Other
        && toks[i - 1] == Tok::Other
}

/// Every path `module` writes that may name a module of the crate; with
/// `with_tests` false, not those in a `#[cfg(test)]` module.
pub fn written(
    module: &[String],
    toks: &[Tok],
    children: &dyn Fn(&[String], &str) -> bool,
    with_tests: bool,
) -> Vec<Written> {
    let mut out = Vec::new();
    // Inline modules (`mod tests { … }`): their names and the depth they close at.
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    let here = |inline: &[(String, usize)]| -> Vec<String> {
        module
            .iter()
            .cloned()
            .chain(inline.iter().map(|(n, _)| n.clone()))
            .collect()
    };
    while i < toks.len() {
        let t = &toks[i];
        let after_sep = i > 0 && toks[i - 1] == Tok::Sep;
        match t {
            Tok::Open => {
                depth += 1;
                i += 1;
            }
            Tok::Close => {
                if inline.last().map(|(_, d)| *d) == Some(depth) {
                    inline.pop();
                }
                depth = depth.saturating_sub(1);
                i += 1;
            }
            Tok::Ident(s) if s == "mod" && !with_tests && after_cfg_test(toks, i) => {
                // `#[cfg(test)] mod tests { … }`: skipped to its closing brace.
                let mut open = 0usize;
                i += 1;
                while i < toks.len() {
                    match toks[i] {
                        Tok::Open => open += 1,
                        Tok::Close => {
                            open -= 1;
                            if open == 0 {
                                i += 1;
                                break;
                            }
                        }
                        Tok::Semi if open == 0 => {
                            i += 1;
                            break;
                        }
                        _ => {}
                    }
                    i += 1;
                }
            }
            Tok::Ident(s) if s == "mod" => {
                if let (Some(Tok::Ident(name)), Some(Tok::Open)) =
                    (toks.get(i + 1), toks.get(i + 2))
                {
                    depth += 1;
                    inline.push((name.clone(), depth));
                    i += 3;
                } else {
                    i += 1;
                }
            }
            Tok::Ident(s) if s == "use" => {
                let reexport = i > 0 && toks[i - 1] == Tok::Ident("pub".into());
                let (paths, j) = path_at(toks, i + 1);
                let from = here(&inline);
                for path in paths {
                    out.push(Written {
                        from: from.clone(),
                        path,
                        reexport,
                    });
                }
                i = j;
            }
            Tok::Ident(s) if !after_sep && toks.get(i + 1) == Some(&Tok::Sep) => {
                let from = here(&inline);
                let starts = matches!(s.as_str(), "crate" | "super" | "self") || children(&from, s);
                let (paths, j) = path_at(toks, i);
                if starts {
                    for path in paths {
                        out.push(Written {
                            from: from.clone(),
                            path,
                            reexport: false,
                        });
                    }
                }
                i = j.max(i + 1);
            }
            _ => i += 1,
        }
    }
    out
}

/// The crate's modules, one a file, by path (`[]` the crate root), and their sources.
pub fn sources() -> BTreeMap<Vec<String>, String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = BTreeMap::new();
    let mut dirs = vec![src.clone()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).expect("the crate's src folder") {
            let p = e.expect("a file of src").path();
            if p.is_dir() {
                dirs.push(p);
                continue;
            }
            let rel = p.strip_prefix(&src).expect("under src");
            let Some(stem) = rel.to_str().and_then(|s| s.strip_suffix(".rs")) else {
                continue;
            };
            if stem == "main" {
                continue; // the native binary: its own crate
            }
            let mut m: Vec<String> = stem.split('/').map(String::from).collect();
            if m.last().map(String::as_str) == Some("mod") || stem == "lib" {
                m.pop();
            }
            out.insert(m, std::fs::read_to_string(&p).expect("a source file"));
        }
    }
    out
}

/// Module → the modules it imports, by file; `#[cfg(test)]` modules' imports
/// counted only `with_tests`.
pub fn file_graph(with_tests: bool) -> BTreeMap<String, BTreeSet<String>> {
    let src = sources();
    let modules: BTreeSet<Vec<String>> = src.keys().cloned().collect();
    let children = |from: &[String], name: &str| {
        let mut m = from.to_vec();
        m.push(name.to_string());
        modules.contains(&m)
    };
    let all: Vec<(Vec<String>, Vec<Written>)> = src
        .iter()
        .map(|(m, s)| (m.clone(), written(m, &tokens(s), &children, with_tests)))
        .collect();
    // `pub use` items: (module, name) → the full path they stand for.
    let mut reexports: BTreeMap<(Vec<String>, String), Vec<String>> = BTreeMap::new();
    for (m, ws) in &all {
        for w in ws.iter().filter(|w| w.reexport) {
            if let (Some(full), Some(last)) = (absolute(&w.from, &w.path, &children), w.path.last())
            {
                reexports.insert((m.clone(), last.clone()), full);
            }
        }
    }
    let resolve = |full: Vec<String>| -> Option<Vec<String>> {
        let mut full = full;
        for _ in 0..8 {
            let n = (0..=full.len())
                .rev()
                .find(|&n| modules.contains(&full[..n]))?;
            match full
                .get(n)
                .and_then(|name| reexports.get(&(full[..n].to_vec(), name.clone())))
            {
                Some(target) => {
                    let mut f = target.clone();
                    f.extend(full[n + 1..].iter().cloned());
                    full = f;
                }
                None => return Some(full[..n].to_vec()),
            }
        }
        None
    };
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, ws) in &all {
        let name = display(m);
        g.entry(name.clone()).or_default();
        for w in ws {
            if let Some(to) = absolute(&w.from, &w.path, &children).and_then(&resolve)
                && &to != m
            {
                g.get_mut(&name).expect("inserted").insert(display(&to));
            }
        }
    }
    g
}

/// The path from the crate root that `path`, written in module `from`, stands for
/// (None for another crate's).
pub fn absolute(
    from: &[String],
    path: &[String],
    children: &dyn Fn(&[String], &str) -> bool,
) -> Option<Vec<String>> {
    let first = path.first()?;
    let mut base: Vec<String> = match first.as_str() {
        "crate" => Vec::new(),
        "super" | "self" => from.to_vec(),
        name if children(from, name) => from.to_vec(),
        _ => return None,
    };
    let mut rest = path;
    if first == "crate" {
        rest = &path[1..];
    }
    while let Some(s) = rest.first() {
        match s.as_str() {
            "super" => {
                base.pop();
            }
            "self" => {}
            _ => break,
        }
        rest = &rest[1..];
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

pub fn display(m: &[String]) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

/// A circle of `g`, if it has one, as the nodes around it (the first again at the end).
pub fn circle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // 0 unvisited, 1 on the current path, 2 done.
    fn visit<'a>(
        v: &'a str,
        g: &'a BTreeMap<String, BTreeSet<String>>,
        mark: &mut BTreeMap<&'a str, u8>,
        path: &mut Vec<&'a str>,
    ) -> Option<Vec<String>> {
        mark.insert(v, 1);
        path.push(v);
        for w in g.get(v).into_iter().flatten() {
            match mark.get(w.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = path.iter().position(|p| *p == w).expect("on the path");
                    let mut c: Vec<String> = path[at..].iter().map(|s| s.to_string()).collect();
                    c.push(w.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(w, g, mark, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        mark.insert(v, 2);
        None
    }
    let mut mark = BTreeMap::new();
    for v in g.keys() {
        if mark.get(v.as_str()).copied().unwrap_or(0) == 0
            && let Some(c) = visit(v, g, &mut mark, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

pub fn top(m: &str) -> String {
    m.split("::").next().unwrap_or(m).to_string()
}

/// The graph between top modules that `files` (a [`file_graph`]) makes, the
/// crate root left out as an importer (it declares and re-exports them all),
/// and for each edge one file's import that makes it.
#[allow(clippy::type_complexity)]
pub fn top_graph(
    files: &BTreeMap<String, BTreeSet<String>>,
) -> (
    BTreeMap<String, BTreeSet<String>>,
    BTreeMap<(String, String), String>,
) {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut why: BTreeMap<(String, String), String> = BTreeMap::new();
    for (a, bs) in files {
        g.entry(top(a)).or_default();
        for b in bs {
            let (ta, tb) = (top(a), top(b));
            if ta != tb && ta != "crate" {
                g.get_mut(&ta).expect("inserted").insert(tb.clone());
                why.entry((ta, tb)).or_insert(format!("{a} uses {b}"));
            }
        }
    }
    (g, why)
}

/// Fails naming the circle, with the import that makes each of its edges,
/// when the top-module graph of [`top_graph`] has one.
pub fn assert_no_top_circle(
    g: &BTreeMap<String, BTreeSet<String>>,
    why: &BTreeMap<(String, String), String>,
) {
    if let Some(c) = circle(g) {
        let steps: Vec<&String> = c
            .windows(2)
            .map(|w| &why[&(w[0].clone(), w[1].clone())])
            .collect();
        panic!(
            "the top modules import in a circle {}: {steps:?}",
            c.join(" → ")
        );
    }
}
