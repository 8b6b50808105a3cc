//! The public API holds (docs/api.md): every `uavsec::` path that the users of the
//! library outside src/ name (tests/suite, benches, python/src, src/main.rs) is
//! in the allow-list docs/api-paths.txt, the Python bindings name no
//! `test_support` path, and every `pub mod` in src/ is an allowed one (the other
//! modules are `pub(crate)`; `#![warn(unreachable_pub)]` in src/lib.rs keeps
//! their items `pub(crate)`).
//!
//! Allow-list lines: `uavsec::a::**` allows every path under `a`;
//! `uavsec::a::*` allows the items `a` declares or re-exports (a path
//! `uavsec::a::x...` where `a` has no `pub mod x`). Paths are read from the
//! source text: `use uavsec::...` trees expanded, and every other
//! `uavsec::a::b` path, outside comments and string literals.

use crate::common::rust_source::{rust_files, split_top_level, strip_literals};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Expands a use tree under `prefix` (`a::{b, c::{d as e}}`) into full paths.
fn expand_use_tree(tree: &str, prefix: &str, out: &mut Vec<String>) {
    let tree = tree.trim();
    if tree.is_empty() {
        return;
    }
    if let Some(open) = tree.find('{') {
        let head = tree[..open].trim().trim_end_matches("::").trim();
        let base = if head.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}::{head}")
        };
        for part in split_top_level(&tree[open + 1..tree.rfind('}').unwrap()]) {
            expand_use_tree(part, &base, out);
        }
        return;
    }
    let path = tree.split(" as ").next().unwrap().trim();
    let full = format!("{prefix}::{path}");
    out.push(full.trim_end_matches("::self").to_string());
}

/// Every `uavsec::` path `text` names, whitespace removed.
fn uavsec_paths(text: &str) -> Vec<String> {
    let code = strip_literals(text);
    let mut out = Vec::new();
    let mut rest_text = String::new();
    let mut rest = code.as_str();
    while let Some(at) = rest.find("use uavsec::") {
        let before_ok = at == 0 || !rest.as_bytes()[at - 1].is_ascii_alphanumeric();
        let end = at + rest[at..].find(';').unwrap();
        if before_ok {
            rest_text.push_str(&rest[..at]);
            let tree: String = rest[at + "use uavsec::".len()..end]
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ");
            expand_use_tree(
                &tree.replace(":: ", "::").replace(" ::", "::"),
                "uavsec",
                &mut out,
            );
        } else {
            rest_text.push_str(&rest[..end]);
        }
        rest = &rest[end..];
    }
    rest_text.push_str(rest);
    let b = rest_text.as_bytes();
    let mut from = 0;
    while let Some(k) = rest_text[from..].find("uavsec::") {
        let at = from + k;
        let mut end = at;
        while end < b.len() && (b[end].is_ascii_alphanumeric() || b[end] == b'_' || b[end] == b':')
        {
            end += 1;
        }
        let ident_start = at == 0 || !(b[at - 1].is_ascii_alphanumeric() || b[at - 1] == b'_');
        if ident_start {
            out.push(rest_text[at..end].trim_end_matches(':').to_string());
        }
        from = end;
    }
    out.into_iter().map(|p| p.replace(' ', "")).collect()
}

/// The file of module `segs` (under src/), if it is one.
fn module_file(segs: &[&str]) -> Option<PathBuf> {
    let src = root().join("src");
    if segs.is_empty() {
        return Some(src.join("lib.rs"));
    }
    let base = src.join(segs.join("/"));
    [base.with_extension("rs"), base.join("mod.rs")]
        .into_iter()
        .find(|p| p.is_file())
}

/// Whether module `parent` declares `pub mod child;`.
fn declares_pub_mod(parent: &[&str], child: &str) -> bool {
    module_file(parent).is_some_and(|f| {
        std::fs::read_to_string(f).unwrap().lines().any(|l| {
            l.trim() == format!("pub mod {child};") || l.trim() == format!("pub mod {child} {{")
        })
    })
}

fn allow_list() -> Vec<String> {
    std::fs::read_to_string(root().join("docs/api-paths.txt"))
        .unwrap()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(String::from)
        .collect()
}

/// Whether `path` (uavsec::...) is allowed by `entry`.
fn allowed_by(path: &str, entry: &str) -> bool {
    let segs: Vec<&str> = path.split("::").collect();
    let (prefix, kind) = entry.rsplit_once("::").unwrap();
    let pre: Vec<&str> = prefix.split("::").collect();
    if segs.len() <= pre.len() || segs[..pre.len()] != pre[..] {
        return false;
    }
    match kind {
        "**" => true,
        "*" => !declares_pub_mod(&pre[1..], segs[pre.len()]),
        _ => panic!("docs/api-paths.txt: {entry} ends in neither ::* nor ::**"),
    }
}

fn users() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["tests/suite", "benches", "python/src", "src/main.rs"] {
        rust_files(&root().join(dir), &mut files);
    }
    files
}

#[test]
fn users_outside_src_name_only_api_and_test_support_paths() {
    let allow = allow_list();
    let mut outside = Vec::new();
    let mut count = 0;
    for file in users() {
        let rel = file.strip_prefix(root()).unwrap().display().to_string();
        for path in uavsec_paths(&std::fs::read_to_string(&file).unwrap()) {
            count += 1;
            if !allow.iter().any(|e| allowed_by(&path, e)) {
                outside.push(format!("{rel}: {path}"));
            }
            if rel.starts_with("python/") && path.starts_with("uavsec::test_support") {
                outside.push(format!("{rel}: {path} (the bindings use the API only)"));
            }
        }
    }
    assert!(
        count > 300,
        "only {count} uavsec:: paths read: the reader is broken"
    );
    assert!(
        outside.is_empty(),
        "paths outside docs/api-paths.txt (make them API there and in docs/api.md, \
         or re-export them from src/test_support.rs with the reason):\n{}",
        outside.join("\n")
    );
}

#[test]
fn every_pub_mod_in_src_is_an_allowed_module() {
    let allow = allow_list();
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    let mut extra = Vec::new();
    for file in files {
        let rel = file.strip_prefix(root().join("src")).unwrap().to_path_buf();
        if rel == Path::new("test_support.rs") || rel == Path::new("main.rs") {
            continue;
        }
        let mut segs: Vec<String> = rel
            .iter()
            .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
            .collect();
        if matches!(segs.last().map(String::as_str), Some("mod" | "lib")) {
            segs.pop();
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for line in text.lines() {
            let Some(name) = line.trim().strip_prefix("pub mod ") else {
                continue;
            };
            let name = name.trim_end_matches(';').trim_end_matches('{').trim();
            let path = ["uavsec".to_string()]
                .into_iter()
                .chain(segs.iter().cloned())
                .chain([name.to_string(), "x".to_string()])
                .collect::<Vec<_>>()
                .join("::");
            if !allow.iter().any(|e| allowed_by(&path, e)) {
                extra.push(format!("src/{}: pub mod {name}", rel.display()));
            }
        }
    }
    assert!(
        extra.is_empty(),
        "modules public but not in docs/api-paths.txt (make them pub(crate), or API in docs/api.md):\n{}",
        extra.join("\n")
    );
}

#[test]
fn the_path_reader_expands_use_trees() {
    let text = "use uavsec::a::{b, c::{d as e, self}};\n// uavsec::x::y\nlet _ = \"uavsec::s\"; uavsec::f::g(); myuavsec::h;";
    assert_eq!(
        uavsec_paths(text),
        [
            "uavsec::a::b",
            "uavsec::a::c::d",
            "uavsec::a::c",
            "uavsec::f::g"
        ]
    );
}
