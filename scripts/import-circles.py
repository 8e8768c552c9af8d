#!/usr/bin/env python3
"""Import circles between the files of a crate's `src/`.

Usage: scripts/import-circles.py [SRC_DIR] [--target native|wasm32]

Every `crate::a::b…`, `super::…` and `self::…` path in a file (in `use` lines
and inline) is resolved to the longest module prefix that is a file
(`a/b.rs` or `a/b/mod.rs`), one level of `{…}` groups included, and so is a
path that starts with a child module's name (`runner::Runner` in `study/mod.rs`);
each gives an edge from the file to that file (`mod x;` declarations are not
edges). Files under `#[cfg(target_arch = "wasm32")]` modules are left out
with `--target native`, those under `#[cfg(not(target_arch = "wasm32"))]`
with `--target wasm32` (default: wasm32). The circles are the graph's
strongly connected components of two files or more (Tarjan).
"""
import os
import re
import sys

argv = sys.argv[1:]
target = "wasm32"
if "--target" in argv:
    i = argv.index("--target")
    target = argv[i + 1]
    del argv[i : i + 2]
src = argv[0] if argv else "crates/sosmc-app/src"

files = {}
for root, _, names in os.walk(src):
    for n in names:
        if n.endswith(".rs"):
            p = os.path.join(root, n)
            rel = os.path.relpath(p, src)[:-3].split(os.sep)
            if rel[-1] == "mod":
                rel = rel[:-1]
            if rel in (["lib"], ["main"]):
                rel = []
            files[tuple(rel)] = p
# only the library's tree (main.rs is the binary)
files[()] = os.path.join(src, "lib.rs")


def strip_comments(text):
    return re.sub(r"//[^\n]*", "", text)


def excluded():
    """Modules declared under the other target's cfg."""
    out = set()
    want_not = 'not(target_arch = "wasm32")' if target == "wasm32" else None
    for mod, p in files.items():
        text = open(p).read()
        for m in re.finditer(r"#\[cfg\(([^\]]*)\)\]\s*(?:#\[[^\]]*\]\s*)*(?:pub(?:\([^)]*\))? )?mod (\w+);", text):
            cond, name = m.group(1), m.group(2)
            other = (
                cond.strip() == 'not(target_arch = "wasm32")'
                if target == "wasm32"
                else cond.strip() == 'target_arch = "wasm32"'
            )
            if other:
                out.add(mod + (name,))
    return out


skip = excluded()
files = {m: p for m, p in files.items() if not any(m[: len(s)] == s for s in skip)}


def resolve(parts):
    for n in range(len(parts), -1, -1):
        if tuple(parts[:n]) in files:
            return tuple(parts[:n])
    return None


edges = {m: set() for m in files}
path_re = re.compile(r"\b(crate|super|self)((?:::\w+)*)(?:::\{([^{}]*)\})?")
for mod, p in files.items():
    text = strip_comments(open(p).read())
    is_dir = os.path.basename(p) in ("mod.rs", "lib.rs")
    here = list(mod) if is_dir else list(mod[:-1]) + [mod[-1]]
    for m in path_re.finditer(text):
        head, rest, group = m.group(1), m.group(2), m.group(3)
        parts = [x for x in rest.split("::") if x]
        if head == "crate":
            base = []
        elif head == "self":
            base = list(mod)
        else:  # super: the parent of this module
            base = list(mod[:-1])
        targets = []
        if group:
            for item in group.split(","):
                item = item.strip().split(" as ")[0]
                sub = [x for x in item.split("::") if x and x != "self" and x != "*"]
                targets.append(base + parts + sub)
        else:
            targets.append(base + parts)
        for t in targets:
            r = resolve(t)
            if r is not None and r != mod and r != ():
                edges[mod].add(r)

    # A child module named without `self::` (`use runner::Runner;` in a mod.rs).
    for m in re.finditer(r"(?<![\w:])([a-z_][a-z0-9_]*)::", text):
        child = mod + (m.group(1),)
        if child in files and child != mod:
            edges[mod].add(child)

# Tarjan's strongly connected components.
index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]


def visit(v):
    index[v] = low[v] = counter[0]
    counter[0] += 1
    stack.append(v)
    on.add(v)
    for w in edges[v]:
        if w not in index:
            visit(w)
            low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop()
            on.discard(w)
            comp.append(w)
            if w == v:
                break
        comps.append(comp)


sys.setrecursionlimit(10000)
for v in sorted(edges):
    if v not in index:
        visit(v)
circles = [sorted("/".join(c) or "lib" for c in comp) for comp in comps if len(comp) > 1]
print(f"{src} ({target}): {len(files)} files, {sum(len(e) for e in edges.values())} edges, {len(circles)} circle(s)")
for c in sorted(circles, key=len, reverse=True):
    print(f"  {len(c)} files: {' '.join(c)}")
