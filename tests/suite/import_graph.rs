//! The module graph of src/: no import circle between files, and the layer rule of
//! src/lib.rs (model <- scenario <- solver <- sim <- study/sweep <- io <- cli).
//!
//! The graph is read from the source text: every `use` tree and every
//! `crate::`/`super::`/`self::` path outside `#[cfg(test)]` items is an edge from
//! its file to the file of the module it names (the longest prefix that is a
//! module). A name re-exported by a `pub use` / `pub(crate) use` is followed to
//! the file it comes from; the re-export itself is a module's interface, not an
//! edge (a `mod.rs` that re-exports its children does not depend on them).
//! A private child (`mod x;`, not `pub mod`) is its parent split for length: its
//! imports of the parent's file are not edges (its parent's of it are). Files of
//! `#[cfg(test)] mod x;` are not read.

use crate::common::rust_source::{rust_files, split_top_level, strip_literals};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type ModPath = Vec<String>;

struct Module {
    file: String,
    /// The parent module, when this file is a private child of it.
    private_parent: Option<ModPath>,
    /// Names this module re-exports: name -> absolute path of what it names.
    reexports: BTreeMap<String, ModPath>,
    /// Absolute paths this module uses.
    uses: Vec<ModPath>,
}

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// src/a/b.rs and src/a/b/mod.rs -> [a, b]; src/lib.rs -> [].
fn module_path(rel: &Path) -> ModPath {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// Drops each item that follows `#[cfg(test)]` (up to its matching `}` or `;`);
/// also returns the names of the dropped `mod x;` declarations.
fn strip_cfg_test(text: &str) -> (String, Vec<String>) {
    let mut out = String::new();
    let mut test_mods = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let item = &rest[at..];
        let mut depth = 0usize;
        let mut end = item.len();
        for (k, c) in item.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = k + 1;
                        break;
                    }
                }
                ';' if depth == 0 => {
                    end = k + 1;
                    break;
                }
                _ => {}
            }
        }
        let dropped = item[..end].trim_start_matches("#[cfg(test)]").trim();
        if let Some(name) = dropped
            .strip_prefix("mod ")
            .and_then(|m| m.strip_suffix(';'))
        {
            test_mods.push(name.trim().to_string());
        }
        rest = &item[end..];
    }
    out.push_str(rest);
    (out, test_mods)
}

/// The names of the private child modules (`mod x;`) declared in `code`.
fn private_children(code: &str) -> Vec<String> {
    code.lines()
        .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';'))
        .map(|n| n.trim().to_string())
        .collect()
}

/// Expands a use tree (`a::{b, c::{d as e, *}}`) into (path, bound name) pairs.
fn expand_use_tree(tree: &str, prefix: &[String], out: &mut Vec<(ModPath, String)>) {
    let tree = tree.trim();
    if tree.is_empty() {
        return;
    }
    if let Some(open) = tree.find('{') {
        let head: ModPath = split_path(tree[..open].trim_end_matches("::"));
        let mut base = prefix.to_vec();
        base.extend(head);
        let inner = &tree[open + 1..tree.rfind('}').unwrap()];
        for part in split_top_level(inner) {
            expand_use_tree(part, &base, out);
        }
        return;
    }
    let (path, alias) = match tree.split_once(" as ") {
        Some((p, a)) => (p.trim(), Some(a.trim().to_string())),
        None => (tree, None),
    };
    let mut full = prefix.to_vec();
    full.extend(split_path(path));
    let last = full.last().cloned().unwrap_or_default();
    if last == "self" {
        full.pop();
    }
    let name = alias.unwrap_or_else(|| full.last().cloned().unwrap_or_default());
    out.push((full, name));
}

fn split_path(p: &str) -> ModPath {
    p.split("::")
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect()
}

/// Makes a path absolute from the module `here` (crate::, super::, self::, or a child module).
fn absolute(path: &[String], here: &[String], children: &BTreeSet<ModPath>) -> Option<ModPath> {
    let first = path.first()?;
    let mut base: ModPath = here.to_vec();
    let mut rest = path;
    match first.as_str() {
        "crate" => {
            base.clear();
            rest = &path[1..];
        }
        "self" => rest = &path[1..],
        "super" => {
            while rest.first().is_some_and(|s| s == "super") {
                base.pop();
                rest = &rest[1..];
            }
        }
        _ => {
            let mut child = here.to_vec();
            child.push(first.clone());
            if !children.contains(&child) {
                return None; // std, a dependency, or a local name
            }
        }
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

fn read_modules() -> BTreeMap<ModPath, Module> {
    let src = src_dir();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut texts = BTreeMap::new();
    let (mut test_only, mut private) = (BTreeSet::new(), BTreeSet::new());
    for f in files {
        let rel = f.strip_prefix(&src).unwrap().to_path_buf();
        if rel == Path::new("main.rs") {
            continue; // the binary: it sees the library from outside
        }
        let raw = std::fs::read_to_string(&f).unwrap();
        let (text, test_mods) = strip_cfg_test(&strip_literals(&raw));
        let here = module_path(&rel);
        let child = |n: &String| [here.clone(), vec![n.clone()]].concat();
        test_only.extend(test_mods.iter().map(child));
        private.extend(private_children(&text).iter().map(child));
        texts.insert(here, (rel.display().to_string(), text));
    }
    texts.retain(|k, _| !test_only.contains(k));
    let known: BTreeSet<ModPath> = texts.keys().cloned().collect();
    let mut modules = BTreeMap::new();
    for (here, (file, text)) in &texts {
        let private_parent = private
            .contains(here)
            .then(|| here[..here.len() - 1].to_vec());
        let mut m = Module {
            file: file.clone(),
            private_parent,
            reexports: BTreeMap::new(),
            uses: Vec::new(),
        };
        let mut code = text.clone();
        for (start, end, public) in use_statements(text) {
            let mut pairs = Vec::new();
            expand_use_tree(&text[start..end], &[], &mut pairs);
            for (path, name) in pairs {
                let Some(abs) = absolute(&path, here, &known) else {
                    continue;
                };
                if public {
                    if name != "*" {
                        m.reexports.insert(name, abs);
                    }
                } else {
                    m.uses.push(abs);
                }
            }
            code.replace_range(start..end, &" ".repeat(end - start));
        }
        for path in inline_paths(&code) {
            if let Some(abs) = absolute(&path, here, &known) {
                m.uses.push(abs);
            }
        }
        modules.insert(here.clone(), m);
    }
    modules
}

/// (start, end, is_reexport) of each use tree's text (after `use`, before `;`).
fn use_statements(text: &str) -> Vec<(usize, usize, bool)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(at) = text[from..].find("use ") {
        let at = from + at;
        from = at + 4;
        let before = &text[..at];
        let boundary = before
            .chars()
            .last()
            .is_none_or(|c| !c.is_alphanumeric() && c != '_');
        if !boundary {
            continue;
        }
        let head = before.trim_end();
        let public =
            head.ends_with("pub") || head.ends_with("pub(crate)") || head.ends_with("pub(super)");
        let Some(semi) = text[from..].find(';') else {
            break;
        };
        out.push((from, from + semi, public));
        from += semi;
    }
    out
}

/// Paths in code that start with `crate`, `super` or `self` followed by `::`.
fn inline_paths(code: &str) -> Vec<ModPath> {
    let mut out = Vec::new();
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    let chars: Vec<(usize, char)> = code.char_indices().collect();
    let mut k = 0;
    while k < chars.len() {
        let (pos, c) = chars[k];
        let prev_ident = k > 0 && (is_ident(chars[k - 1].1) || chars[k - 1].1 == ':');
        if !prev_ident && (c == 'c' || c == 's') {
            let rest = &code[pos..];
            if ["crate::", "super::", "self::"]
                .iter()
                .any(|p| rest.starts_with(p))
            {
                let len = rest
                    .find(|ch: char| !is_ident(ch) && ch != ':')
                    .unwrap_or(rest.len());
                out.push(split_path(&rest[..len]));
                k += rest[..len].chars().count();
                continue;
            }
        }
        k += 1;
    }
    out
}

/// The file a path's item lives in: the longest module prefix, following re-exports.
fn resolve(path: &[String], modules: &BTreeMap<ModPath, Module>, depth: usize) -> Option<ModPath> {
    let mut n = path.len();
    while n > 0 && !modules.contains_key(&path[..n]) {
        n -= 1;
    }
    let module = &path[..n];
    if depth < 8
        && let Some(name) = path.get(n)
        && let Some(target) = modules.get(module)?.reexports.get(name)
    {
        let mut next = target.clone();
        next.extend(path[n + 1..].iter().cloned());
        return resolve(&next, modules, depth + 1);
    }
    Some(module.to_vec())
}

fn edges() -> (
    BTreeMap<String, BTreeSet<String>>,
    BTreeMap<ModPath, Module>,
) {
    let modules = read_modules();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for m in modules.values() {
        let out = graph.entry(m.file.clone()).or_default();
        for u in &m.uses {
            if let Some(target) = resolve(u, &modules, 0)
                && let Some(t) = modules.get(&target)
                && t.file != m.file
                && !target.is_empty()
                && m.private_parent.as_ref() != Some(&target)
            {
                out.insert(t.file.clone());
            }
        }
    }
    (graph, modules)
}

/// Strongly connected components of more than one file (Tarjan).
fn cycles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'a> {
        g: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a str) {
        let i = s.index.len();
        s.index.insert(v, i);
        s.low.insert(v, i);
        s.stack.push(v);
        s.on.insert(v);
        for w in s.g.get(v).into_iter().flatten() {
            if !s.index.contains_key(w.as_str()) {
                visit(s, w);
                let lw = s.low[w.as_str()];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on.contains(w.as_str()) {
                let iw = s.index[w.as_str()];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on.remove(w);
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        g: graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The layer of a file by its top-level module (src/lib.rs's list; error is below all).
fn layer(file: &str) -> usize {
    let top = file.split(['/', '.']).next().unwrap_or("");
    match top {
        "error" => 0,
        "model" | "coding" => 1,
        "scenario" => 2,
        "solver" => 3,
        "sim" => 4,
        "study" | "sweep" => 5,
        "io" => 6,
        "cli" => 7,
        other => panic!(
            "src/{file}: top-level module {other} has no layer; add it to src/lib.rs's list and here"
        ),
    }
}

/// Circles known and left this round, each with its reason; the test fails if one
/// is gone (then delete its line) as well as on any other circle.
const KNOWN_CIRCLES: &[(&[&str], &str)] = &[(
    &["solver/fbl_surrogate.rs", "solver/trajectory_surrogate.rs"],
    "FblTerms <-> SlotSurrogate: solver internals, under rework on another branch (issue 18, H11)",
)];

#[test]
fn no_import_circle_between_src_files() {
    let (graph, _) = edges();
    let mut found = cycles(&graph);
    for (files, why) in KNOWN_CIRCLES {
        let at = found
            .iter()
            .position(|c| c.iter().map(String::as_str).eq(files.iter().copied()));
        assert!(
            at.is_some(),
            "the known circle {files:?} ({why}) is gone: delete it from KNOWN_CIRCLES"
        );
        found.remove(at.unwrap());
    }
    let text: Vec<String> = found
        .iter()
        .map(|comp| {
            let inner: Vec<String> = comp
                .iter()
                .flat_map(|a| {
                    graph[a]
                        .iter()
                        .filter(|b| comp.contains(b))
                        .map(move |b| format!("    {a} -> {b}"))
                })
                .collect();
            format!("circle of {} files:\n{}", comp.len(), inner.join("\n"))
        })
        .collect();
    assert!(
        found.is_empty(),
        "import circles in src/:\n{}",
        text.join("\n")
    );
}

#[test]
fn imports_follow_the_layers_of_lib_rs() {
    let (graph, _) = edges();
    let upward: Vec<String> = graph
        .iter()
        .flat_map(|(a, outs)| {
            outs.iter()
                .filter(|b| layer(b) > layer(a))
                .map(move |b| format!("  {a} -> {b}"))
        })
        .collect();
    assert!(
        upward.is_empty(),
        "imports against the layers (model <- scenario <- solver <- sim <- study/sweep <- io <- cli):\n{}",
        upward.join("\n")
    );
}

#[test]
fn the_graph_reader_sees_known_edges() {
    let (graph, _) = edges();
    // a sanity check of the reader itself: these imports exist today and are legal
    assert!(
        graph["solver/bcd.rs"]
            .iter()
            .any(|f| f.starts_with("model/")),
        "{:?}",
        graph["solver/bcd.rs"]
    );
    assert!(
        graph["cli/solve.rs"]
            .iter()
            .any(|f| f.starts_with("study/") || f.starts_with("solver/"))
    );
    let n: usize = graph.values().map(BTreeSet::len).sum();
    assert!(n > 300, "only {n} edges read: the reader is broken");
}
