#!/usr/bin/env bash
# Counts the crate's visibility (issue 18): `pub` and `pub(crate)` items and
# fields in src/, and the `uavsec::` paths the library's users outside src/
# (tests/suite, benches, python/src, src/main.rs) name, split into API (the
# allow-list docs/api-paths.txt, see docs/api.md), test_support, and other
# internal paths (0 once tests/suite/api_surface.rs passes).
#
#   scripts/visibility_report.sh          # the working tree
#   scripts/visibility_report.sh 36ae819  # a commit (read with git archive; the allow-list of the working tree)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tree="$root"
if [[ $# -ge 1 ]]; then
    tree="$(mktemp -d)"
    trap 'rm -rf "$tree"' EXIT
    git -C "$root" archive "$1" src tests/suite benches python/src | tar -x -C "$tree"
fi
python3 - "$tree" "$root/docs/api-paths.txt" <<'EOF'
import os, re, sys

tree, allow_file = sys.argv[1], sys.argv[2]

def rust_files(path):
    path = os.path.join(tree, path)
    if os.path.isfile(path):
        yield path
        return
    for d, _, fs in os.walk(path):
        for f in sorted(fs):
            if f.endswith(".rs"):
                yield os.path.join(d, f)

def strip(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"'\"'", "", text)
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    return re.sub(r"//[^\n]*", "", text)

def split_top(s):
    parts, depth, cur = [], 0, ""
    for ch in s:
        depth += (ch == "{") - (ch == "}")
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    return parts + [cur]

def expand(prefix, tree_):
    tree_ = tree_.strip()
    if not tree_:
        return []
    if "{" in tree_:
        open_ = tree_.index("{")
        head = tree_[:open_].strip().rstrip(":").strip()
        base = prefix + "::" + head if head else prefix
        return [p for part in split_top(tree_[open_ + 1 : tree_.rindex("}")]) for p in expand(base, part)]
    full = prefix + "::" + re.split(r"\s+as\s+", tree_)[0].strip()
    return [re.sub(r"::self$", "", full)]

def paths(text):
    text = strip(text)
    out = []
    for m in re.finditer(r"(?<![A-Za-z0-9_])use\s+uavsec\s*::([^;]*);", text, re.S):
        out += expand("uavsec", re.sub(r"\s+", " ", m.group(1)).replace(":: ", "::").replace(" ::", "::"))
    text = re.sub(r"(?<![A-Za-z0-9_])use\s+uavsec\s*::[^;]*;", "", text, flags=re.S)
    out += re.findall(r"(?<![A-Za-z0-9_])uavsec(?:::[A-Za-z_][A-Za-z0-9_]*)+", text)
    return [p.replace(" ", "") for p in out]

def item_path(p):
    """The path up to its item: a method, variant or associated const is its type's."""
    segs = p.split("::")
    for k, s in enumerate(segs[1:], 1):
        if s[:1].isupper() and not s.isupper():
            return "::".join(segs[: k + 1])
    return p

def declares_pub_mod(parent, child):
    base = os.path.join(tree, "src", *parent)
    for f in ([os.path.join(tree, "src", "lib.rs")] if not parent else [base + ".rs", os.path.join(base, "mod.rs")]):
        if os.path.isfile(f):
            lines = [l.strip() for l in open(f)]
            return f"pub mod {child};" in lines or f"pub mod {child} {{" in lines
    return False

allow = [l.strip() for l in open(allow_file) if l.strip() and not l.startswith("#")]

def allowed(p):
    segs = p.split("::")
    for e in allow:
        prefix, kind = e.rsplit("::", 1)
        pre = prefix.split("::")
        if len(segs) <= len(pre) or segs[: len(pre)] != pre:
            continue
        if kind == "**" or (kind == "*" and not declares_pub_mod(pre[1:], segs[len(pre)])):
            return True
    return False

src = "".join(strip(open(f).read()) for f in rust_files("src") if not f.endswith("/main.rs"))
item = r"^\s*{}\s+(?:(?:const|unsafe|async|extern\s+\"C\")\s+)*(?:fn|struct|enum|trait|type|const|static|mod|use|union)\b"
field = r"^\s*{}\s+(?:r#)?[a-z_][a-z0-9_]*\s*:(?!:)"
for vis, pat in [("pub", r"pub"), ("pub(crate)", r"pub\(crate\)"), ("pub(super)", r"pub\(super\)")]:
    n_items = len(re.findall(item.format(pat), src, re.M))
    n_fields = len(re.findall(field.format(pat), src, re.M))
    print(f"{vis:<11} items {n_items:5}  fields {n_fields:5}")

used = {}
for d in ["tests/suite", "benches", "python/src", "src/main.rs"]:
    for f in rust_files(d):
        for p in paths(open(f).read()):
            used.setdefault(item_path(p), set()).add(d)
ts = sorted(p for p in used if p.startswith("uavsec::test_support::"))
internal = sorted(p for p in used if not allowed(p))
api = sorted(p for p in used if allowed(p) and p not in ts)
print(f"uavsec:: item paths named outside src/: {len(used)} (API {len(api)}, test_support {len(ts)}, other internal {len(internal)})")
for d in ["tests/suite", "benches", "python/src", "src/main.rs"]:
    mine = [p for p in used if d in used[p]]
    print(f"  {d:<12} {len(mine):4} paths, {sum(1 for p in mine if p in internal):3} internal, {sum(1 for p in mine if p in ts):3} via test_support")
for p in internal:
    print("  internal:", p, "(" + ", ".join(sorted(used[p])) + ")")
EOF
