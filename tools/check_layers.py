#!/usr/bin/env python3
"""Checks the direction of every reference between the library's top-level modules.

The rules are the table between `<!-- layers:begin -->` and `<!-- layers:end -->` in
docs/architecture.md, one row per top-level module of crates/dynstab/src:

    | layer | module | may use | note |

`may use` lists the modules it may reference (backticked names, comma-separated; `—` for none,
`*` for every module of a lower layer); `layer` orders them, and a module may use only modules
of its own layer or below (the table itself is checked for that and for cycles).

Every `crate::MODULE` path in the library's code counts: `use` and `pub use` declarations,
grouped and nested imports (`use crate::{a, b::c, d::{e, f}}`), paths in expressions and types
(`crate::io::avl::read_mass(...)`), `$crate::` in macros, names re-exported at the crate root
(`crate::Result` is `error`'s), and `super::` chains that climb out of a top-level module.
Comments, doc comments, string and character literals and `#[cfg(test)]` items are ignored.

The check fails (exit 1), naming file:line, the module, the dependency and the rule, on any
reference the table does not allow, on a module present in crates/dynstab/src with no row (a
row for a module not in src yet is fine), on a `crate::` name it cannot place, and on an import
cycle. Before checking the library it runs its own self-test on small fixture trees written to a
temporary directory; if that fails it exits 2. `--self-test` runs only the self-test.
"""
import argparse
import io as textio
import os
import re
import sys
import tempfile
from collections import defaultdict

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SRC = os.path.join(REPO, "crates", "dynstab", "src")
DOC = os.path.join(REPO, "docs", "architecture.md")
BEGIN = "<!-- layers:begin -->"
END = "<!-- layers:end -->"


# --- Rust source: comments and literals blanked, test items removed, tokens ----------------------

def blank_comments_and_literals(text):
    """`text` with every comment and the contents of every string/char literal replaced by
    spaces (newlines kept, so line numbers stay right)."""
    out = list(text)
    n = len(text)

    def blank(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    i = 0
    while i < n:
        c = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if c == "/" and nxt == "/":
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
        elif c == "/" and nxt == "*":
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            blank(i, j)
            i = j
        elif c == '"' or (c in "bc" and nxt == '"' and not _ident_before(text, i)):
            start = i + 1 if c == '"' else i + 2
            j = start
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            blank(start, min(j, n))
            i = j + 1
        elif c in "rbc" and not _ident_before(text, i) and _raw_string_at(text, i):
            j = i + (2 if text[i] in "bc" else 1)
            hashes = 0
            while text[j] == "#":
                hashes, j = hashes + 1, j + 1
            close = '"' + "#" * hashes
            end = text.find(close, j + 1)
            end = n if end < 0 else end
            blank(j + 1, end)
            i = end + len(close)
        elif c == "'":
            # A char literal ('x', '\n', '\u{..}', '"') or a lifetime / label ('a).
            if nxt == "\\":
                j = i + 1
                while j < n and text[j] != "'":
                    j += 2 if text[j] == "\\" else 1
                blank(i + 1, min(j, n))
                i = j + 1
            elif i + 2 < n and text[i + 2] == "'":
                blank(i + 1, i + 2)
                i += 3
            else:
                i += 1
        elif c.isalnum() or c == "_":
            j = i
            while j < n and (text[j].isalnum() or text[j] == "_"):
                j += 1
            i = j
        else:
            i += 1
    return "".join(out)


def _ident_before(text, i):
    return i > 0 and (text[i - 1].isalnum() or text[i - 1] == "_")


def _raw_string_at(text, i):
    """r"…", r#"…"#, br"…", cr#"…"# start at i (and not a raw identifier r#name)."""
    j = i + 1 if text[i] == "r" else (i + 2 if text[i + 1: i + 2] == "r" else -1)
    if j < 0:
        return False
    while j < len(text) and text[j] == "#":
        j += 1
    return j < len(text) and text[j] == '"'


TEST_ATTR = re.compile(r"#\s*(!?)\s*\[\s*cfg\s*\(\s*(?:test|all\s*\(\s*test\b[^\]]*\))\s*\)\s*\]")


def remove_test_items(code):
    """`code` (already blanked) with every `#[cfg(test)]` item blanked; returns it and the
    names of `#[cfg(test)] mod NAME;` files, and whether the whole file is `#![cfg(test)]`."""
    out = list(code)
    test_files = []
    whole_file = False
    for m in reversed(list(TEST_ATTR.finditer(code))):
        if m.group(1):
            whole_file = True
            continue
        end = _item_end(code, m.end())
        head = re.match(r"(?:\s*#\s*\[[^\]]*\])*\s*(?:pub(?:\s*\([^)]*\))?\s+)?mod\s+(\w+)\s*;",
                        code[m.end():end])
        if head:
            test_files.append(head.group(1))
        for k in range(m.start(), end):
            if out[k] != "\n":
                out[k] = " "
    return "".join(out), test_files, whole_file


def _item_end(code, i):
    """End of the item that starts at i (after an attribute): past its `;` or its `{ … }`,
    skipping further attributes."""
    depth, n = 0, len(code)
    while i < n:
        c = code[i]
        if c in "([":
            depth += 1
        elif c in ")]":
            depth -= 1
        elif depth == 0 and c == ";":
            return i + 1
        elif depth == 0 and c == "{":
            braces = 0
            while i < n:
                if code[i] == "{":
                    braces += 1
                elif code[i] == "}":
                    braces -= 1
                    if braces == 0:
                        return i + 1
                i += 1
            return n
        i += 1
    return n


TOKEN = re.compile(r"r#[A-Za-z_]\w*|[A-Za-z_]\w*|[0-9][\w.]*|::|\$|\S")


def tokens(code):
    """(text, line) of every token of `code`."""
    result, line, last = [], 1, 0
    for m in TOKEN.finditer(code):
        line += code.count("\n", last, m.start())
        last = m.start()
        text = m.group(0)
        result.append((text[2:] if text.startswith("r#") else text, line))
    return result


def crate_paths(code, depth):
    """Every reference to a crate-root name in `code`: (first segment, line, path text).
    `depth` is how deep the file's module is below the crate root (`trim.rs` 1, `aero/mod.rs`
    1, `aero/vlm/rows.rs` 3), for `super::` chains."""
    toks = tokens(code)
    found = []
    mods = []  # brace depth at which each inline `mod NAME {` opened
    braces = 0
    i = 0
    while i < len(toks):
        t = toks[i][0]
        prev = toks[i - 1][0] if i else ""
        if t == "{":
            braces += 1
            if i >= 2 and toks[i - 2][0] == "mod":
                mods.append(braces)
        elif t == "}":
            if mods and mods[-1] == braces:
                mods.pop()
            braces -= 1
        elif prev != "::" and _at(toks, i + 1, "::"):
            start = None
            if t == "crate":
                start = i + 2
            elif t in ("super", "self"):
                j, ups = i, 0
                while j < len(toks) and toks[j][0] in ("super", "self") and _at(toks, j + 1, "::"):
                    ups += toks[j][0] == "super"
                    j += 2
                if ups and ups >= depth + len(mods):
                    start = j
                i = j - 1
            if start is not None:
                found.extend(_path_tree(toks, start))
        i += 1
    return found


def _at(toks, i, text):
    return i < len(toks) and toks[i][0] == text


def _path_tree(toks, i):
    """The first segments of the path (tree) at toks[i] (just after `crate::`)."""
    if _at(toks, i, "{"):
        result, depth, j, expect = [], 0, i, True
        while j < len(toks):
            t = toks[j][0]
            if t == "{":
                depth += 1
                expect = depth == 1
            elif t == "}":
                depth -= 1
                if depth == 0:
                    break
            elif t == "," and depth == 1:
                expect = True
            elif expect and depth == 1:
                if t not in ("self",):
                    result.append((t, toks[j][1], "crate::" + _path_text(toks, j)))
                expect = False
            j += 1
        return result
    if i < len(toks):
        return [(toks[i][0], toks[i][1], "crate::" + _path_text(toks, i))]
    return []


def _path_text(toks, i):
    parts = [toks[i][0]]
    j = i + 1
    while _at(toks, j, "::") and j + 1 < len(toks):
        nxt = toks[j + 1][0]
        if nxt == "{":
            parts.append("{…}")
            break
        if not (nxt == "*" or re.fullmatch(r"\w+", nxt)):
            break
        parts.append(nxt)
        j += 2
    return "::".join(parts)


# --- the library's tree ---------------------------------------------------------------------------

def top_level_modules(src):
    """Names of the top-level modules of `src`: `NAME.rs` files and folders holding .rs files."""
    names = set()
    for entry in os.listdir(src):
        path = os.path.join(src, entry)
        if entry.endswith(".rs") and entry not in ("lib.rs", "main.rs") and os.path.isfile(path):
            names.add(entry[:-3])
        elif os.path.isdir(path) and any(f.endswith(".rs") for _, _, fs in os.walk(path) for f in fs):
            names.add(entry)
    return sorted(names)


def module_files(src, name):
    files = []
    single = os.path.join(src, name + ".rs")
    if os.path.isfile(single):
        files.append(single)
    for d, _, fs in os.walk(os.path.join(src, name)):
        files.extend(os.path.join(d, f) for f in fs if f.endswith(".rs"))
    return sorted(files)


def module_depth(src, path):
    parts = os.path.relpath(path, src).split(os.sep)
    return len(parts) - (1 if parts[-1] == "mod.rs" else 0)


def child_files(path, name):
    """Where `mod NAME;` in the file `path` lives."""
    base = os.path.dirname(path)
    if os.path.basename(path) not in ("mod.rs", "lib.rs", "main.rs"):
        base = os.path.join(base, os.path.basename(path)[:-3])
    return [os.path.join(base, name + ".rs"), os.path.join(base, name, "mod.rs")]


def root_reexports(src, modules):
    """Names that lib.rs re-exports from a module (`pub use error::{Error, Result}`)."""
    lib = os.path.join(src, "lib.rs")
    if not os.path.isfile(lib):
        return {}
    code, _, _ = remove_test_items(blank_comments_and_literals(open(lib, encoding="utf-8").read()))
    names = {}
    for m in re.finditer(r"\bpub\s+use\s+(?:crate\s*::\s*)?(\w+)\s*::\s*([^;]*);", code):
        module = m.group(1)
        if module not in modules:
            continue
        for leaf in re.findall(r"(\w+)\s*(?:\bas\s+(\w+))?\s*(?=[,}]|$)", m.group(2)):
            names[leaf[1] or leaf[0]] = module
    return names


def references(src, modules, planned=()):
    """(module, dependency or None, file, line, path text) for every crate-root reference
    outside test items; dependency None when the name cannot be placed. `planned` are module
    names that have a row in the table but no source yet (a reference to one is placed)."""
    known = set(modules) | set(planned)
    reexports = root_reexports(src, known)
    code_of, test_only = {}, set()
    for m in modules:
        for path in module_files(src, m):
            code = blank_comments_and_literals(open(path, encoding="utf-8").read())
            code, test_mods, whole_file = remove_test_items(code)
            code_of[path] = (m, code)
            if whole_file:
                test_only.add(path)
            for name in test_mods:
                test_only.update(child_files(path, name))
    # A test-only file's own submodules are test-only too.
    prefixes = tuple(p[:-len("mod.rs")] if p.endswith("mod.rs") else p[:-3] + os.sep
                     for p in test_only)
    refs = []
    for path, (m, code) in sorted(code_of.items()):
        if path in test_only or path.startswith(prefixes):
            continue
        for first, line, text in crate_paths(code, module_depth(src, path)):
            dep = first if first in known else reexports.get(first)
            refs.append((m, dep, path, line, text))
    return refs


# --- the table ------------------------------------------------------------------------------------

class TableError(Exception):
    pass


def read_table(doc):
    """{module: (layer or None, allowed set or '*', note)} from the marked table in `doc`."""
    try:
        text = open(doc, encoding="utf-8").read()
    except OSError as e:
        raise TableError(f"cannot read {doc}: {e}")
    if BEGIN not in text or END not in text:
        raise TableError(f"{doc}: no table between {BEGIN} and {END}")
    offset = text.index(BEGIN)
    first_line = text.count("\n", 0, offset) + 1
    body = text[offset + len(BEGIN): text.index(END)]
    rows = []
    for k, raw in enumerate(body.split("\n")):
        line = raw.strip()
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            rows.append((first_line + k, cells))
    if len(rows) < 2:
        raise TableError(f"{doc}:{first_line}: the layer table has no rows")
    header = [re.sub(r"\W+", " ", c).strip().lower() for c in rows[0][1]]
    if "module" not in header or "may use" not in header:
        raise TableError(f"{doc}:{rows[0][0]}: the layer table needs columns 'module' and 'may use'")
    col = {name: header.index(name) for name in header}
    table = {}
    for lineno, cells in rows[1:]:
        if all(re.fullmatch(r":?-+:?", c) for c in cells):
            continue
        if len(cells) != len(header):
            raise TableError(f"{doc}:{lineno}: {len(cells)} cells, the header has {len(header)}")
        module = cells[col["module"]].strip("` ")
        if not re.fullmatch(r"[a-z_][a-z0-9_]*", module):
            raise TableError(f"{doc}:{lineno}: '{module}' is not a module name")
        if module in table:
            raise TableError(f"{doc}:{lineno}: module '{module}' has two rows")
        layer = None
        if "layer" in col:
            try:
                layer = int(cells[col["layer"]])
            except ValueError:
                raise TableError(f"{doc}:{lineno}: layer '{cells[col['layer']]}' is not a number")
        uses = cells[col["may use"]]
        if uses.strip("` ") == "*":
            allowed = "*"
        else:
            allowed = {u.strip("` ") for u in uses.split(",")} - {"", "—", "-", "–"}
        note = cells[col["note"]] if "note" in col else ""
        table[module] = (layer, allowed, note.replace("`", ""), lineno)
    for module, (layer, allowed, _, lineno) in table.items():
        if allowed == "*":
            if layer is None:
                raise TableError(f"{doc}:{lineno}: '*' needs a layer column")
            continue
        for dep in sorted(allowed):
            if dep not in table:
                raise TableError(f"{doc}:{lineno}: {module} may use '{dep}', which has no row")
            if dep == module:
                raise TableError(f"{doc}:{lineno}: {module} lists itself")
            if layer is not None and table[dep][0] > layer:
                raise TableError(f"{doc}:{lineno}: {module} (layer {layer}) may not use {dep} "
                                 f"(layer {table[dep][0]}): lower layers never use higher ones")
    resolved = {m: allowed_set(table, m) for m in table}
    loops = cycles(resolved)
    if loops:
        raise TableError(f"{doc}: the table allows an import cycle: {loops[0]}")
    return table


def allowed_set(table, module):
    layer, allowed, _, _ = table[module]
    if allowed == "*":
        return {m for m, row in table.items() if row[0] < layer}
    return set(allowed)


def rule_text(table, module, doc):
    """The row of `module` as a sentence, with where it is (`docs/architecture.md:64`)."""
    layer, allowed, note, lineno = table[module]
    uses = ", ".join(sorted(allowed_set(table, module))) or "no other module"
    where = f" (layer {layer})" if layer is not None else ""
    return f"{doc}:{lineno}: {module}{where} may use {uses}" + (f"; {note}" if note else "")


def cycles(deps):
    def path_back(start, goal, seen):
        for d in sorted(deps.get(start, ())):
            if d == goal:
                return [d]
            if d not in seen:
                seen.add(d)
                rest = path_back(d, goal, seen)
                if rest:
                    return [d] + rest
        return None

    found = []
    for m in sorted(deps):
        loop = path_back(m, m, set())
        if loop:
            found.append(" → ".join([m] + loop))
    return found


# --- the check ------------------------------------------------------------------------------------

def check(src, doc, out, root):
    """Checks the tree `src` against the table in `doc`, writing to `out` (paths relative to
    `root`); returns 0 if every reference is allowed, 1 otherwise."""
    rel = lambda p: os.path.relpath(p, root)
    try:
        table = read_table(doc)
    except TableError as e:
        print(f"layer table: {e}", file=out)
        return 1
    modules = top_level_modules(src)
    refs = references(src, modules, planned=table)
    deps = defaultdict(set)
    bad = []
    for m, dep, path, line, text in refs:
        if dep is None:
            bad.append((m, "?", f"{rel(path)}:{line}: {m}: cannot tell which module {text} "
                                f"belongs to (not a top-level module nor re-exported in lib.rs)"))
            continue
        if dep == m:
            continue
        deps[m].add(dep)
        if m in table and dep not in allowed_set(table, m):
            bad.append((m, dep, f"{rel(path)}:{line}: {m} uses {dep} ({text}), which the rule "
                                f"does not allow — {rule_text(table, m, rel(doc))}"))
    missing = [m for m in modules if m not in table]
    forbidden = {(m, d) for m, d, _ in bad}
    for m in modules:
        marks = [d + ("!" if (m, d) in forbidden else "") for d in sorted(deps[m])]
        print(f"{m:17} uses {', '.join(marks) or '-'}", file=out)
    failed = False
    for m in missing:
        print(f"{rel(src)}/{m}: module {m} has no row in the layer table of {rel(doc)} "
              f"(add it with its layer and what it may use)", file=out)
        failed = True
    if bad:
        print(f"forbidden references ({len(bad)}; '!' above):", file=out)
        for _, _, message in bad:
            print("  " + message, file=out)
        by_edge = defaultdict(list)
        for m, d, message in bad:
            by_edge[(m, d)].append(message.split(":")[0])
        print("by dependency:", file=out)
        for (m, d), files in sorted(by_edge.items()):
            names = ", ".join(sorted(set(files)))
            print(f"  {m} → {d}: {len(files)} reference(s) in {names}", file=out)
        failed = True
    loops = cycles(deps)
    if loops:
        print("import cycles:\n  " + "\n  ".join(loops), file=out)
        failed = True
    else:
        print("no import cycles", file=out)
    if failed:
        return 1
    print(f"every reference follows the layer table of {rel(doc)}", file=out)
    return 0


# --- self-test ------------------------------------------------------------------------------------

FIXTURE_DOC = f"""# Architecture

Prose that mentions `crate::io` is not the table.

{BEGIN}
| layer | module | may use | note |
|---|---|---|---|
| 0 | `error` | — | |
| 1 | `geometry` | `error` | |
| 2 | `aero` | `error`, `geometry` | never propulsion |
| 3 | `propulsion` | `error` | |
| 4 | `report` | `aero`, `error`, `geometry` | presentation only: never io or commands |
| 5 | `io` | `aero`, `error`, `geometry`, `propulsion` | used only by commands |
| 6 | `commands` | * | nothing uses it |
{END}
"""

FIXTURE = {
    "src/lib.rs": """pub mod aero;
pub mod error;
pub mod geometry;
pub mod io;
pub mod propulsion;
pub mod report;
pub use error::{Error, Result};
""",
    "src/error.rs": """//! Errors. `use crate::io;` in a doc comment is not code.
pub struct Error;
pub type Result<T> = std::result::Result<T, Error>;
""",
    "src/geometry/mod.rs": """//! Geometry.
use crate::{Error, Result};
// use crate::io::avl;
/// See [`crate::io::avl`].
/* a block comment: use crate::io; /* nested: crate::report */ still a comment crate::io */
pub mod lattice;
pub fn name() -> &'static str {
    let quote = ('"', '\\'', '\\"', "crate::io::avl", b'"', b"crate::io");
    let _ = quote;
    let _ = "crate::io::avl \\" crate::report";
    r#"one " quote, then crate::io::avl"#
}
pub fn first<'a>(x: &'a str) -> Result<&'a str> {
    let _: Option<Error> = None;
    Ok(x)
}
#[cfg(test)]
mod tests {
    use crate::io::avl;
    fn inner() { mod deep { fn f() { crate::report::draw(); } } }
}
#[cfg(test)]
mod fixtures;
""",
    "src/geometry/fixtures.rs": "use crate::io::avl; // only compiled in tests\n",
    "src/geometry/lattice.rs": """use super::name;
use super::super::error::Result;
pub fn build() -> Result<()> { let _ = name(); Ok(()) } mod inner { use super::super::name; }
""",
    "src/aero/mod.rs": """use crate::geometry::{self, lattice};
use crate::{error::Result, geometry::lattice::build};
pub use crate::geometry::name;
pub mod vlm;
pub fn run() -> Result<()> { crate::geometry::lattice::build() }
macro_rules! fail { () => { $crate::error::Error } }
""",
    "src/aero/vlm.rs": "use super::run;\nuse crate::aero::run as again;\n",
    "src/propulsion.rs": "use crate::error::Result;\npub struct Thrust;\n",
    "src/report/mod.rs": """use crate::aero;
pub fn draw() -> crate::Result<()> { crate::aero::run() }
""",
    "src/io/mod.rs": """use crate::{
    aero,
    geometry::{self, lattice::{build}},
    propulsion::Thrust,
};
pub mod avl;
""",
    "src/io/avl.rs": "use super::super::aero::run;\npub fn read() -> crate::error::Result<()> { Ok(()) }\n",
}

# (name, {file: text to append or, for the table, the whole doc}, expected exit code,
#  strings the output must contain, strings it must not contain)
SELF_TESTS = [
    ("a clean tree passes (comments, doc comments, strings, char literals, lifetimes, "
     "#[cfg(test)] items and super:: are ignored; `commands` has a row but no source)",
     {}, 0,
     ["aero              uses error, geometry\n", "io                uses aero, error, geometry, propulsion\n",
      "report            uses aero, error\n", "no import cycles"],
     ["forbidden", "io!", "report!"]),
    ("a grouped import of io in geometry fails",
     {"src/geometry/lattice.rs": "use crate::{error::Result, io::avl};\n"}, 1,
     ["src/geometry/lattice.rs:4: geometry uses io (crate::io::avl)",
      "geometry (layer 1) may use error"],
     ["geometry uses error ("]),
    ("a nested group naming propulsion in aero fails (aero using itself does not)",
     {"src/aero/vlm.rs": "use crate::{aero::{vlm, f16}, propulsion::Thrust};\n"}, 1,
     ["src/aero/vlm.rs:3: aero uses propulsion (crate::propulsion::Thrust)", "never propulsion"],
     ["aero uses aero"]),
    ("an expression path into commands in report fails",
     {"src/report/mod.rs": "pub fn go() {\n    let _ = crate::commands::modes::run(&[]);\n}\n"},
     1, ["src/report/mod.rs:4: report uses commands (crate::commands::modes::run)"], []),
    ("a commented-out forbidden import does not fail",
     {"src/geometry/lattice.rs": "// use crate::{error::Result, io::avl};\n/// crate::io::avl\n"
                                 "//! crate::io\n/* use crate::io::avl; */\n"},
     0, ["no import cycles"], ["forbidden"]),
    ("pub use of io in a domain module fails",
     {"src/propulsion.rs": "pub use crate::io::avl::read;\n"}, 1,
     ["src/propulsion.rs:3: propulsion uses io (crate::io::avl::read)"], []),
    ("a multi-line group is reported at the forbidden segment's line",
     {"src/geometry/mod.rs": "use crate::{\n    error::Error as E,\n    report::draw,\n};\n"}, 1,
     ["src/geometry/mod.rs:26: geometry uses report (crate::report::draw)"], []),
    ("super:: climbing out of a top-level module to a forbidden one fails",
     {"src/geometry/lattice.rs": "use super::super::io::avl;\n"}, 1,
     ["src/geometry/lattice.rs:4: geometry uses io (crate::io::avl)"], []),
    ("$crate:: in a macro counts",
     {"src/aero/mod.rs": "macro_rules! thrust { () => { $crate::propulsion::Thrust } }\n"}, 1,
     ["src/aero/mod.rs:7: aero uses propulsion"], []),
    ("a crate-root re-export counts as its module",
     {"src/lib.rs": "pub use propulsion::Thrust;\n",
      "src/aero/vlm.rs": "use crate::Thrust;\n"}, 1,
     ["src/aero/vlm.rs:3: aero uses propulsion (crate::Thrust)"], []),
    ("a module with no row in the table fails",
     {"src/extra.rs": "use crate::error::Result;\n"}, 1,
     ["module extra has no row"], []),
    ("an import cycle is reported",
     {"src/geometry/lattice.rs": "use crate::aero::run;\n"}, 1,
     ["geometry uses aero", "import cycles:\n  aero → geometry → aero"], []),
    ("a table that lets a lower layer use a higher one is refused",
     {"docs/architecture.md": FIXTURE_DOC.replace("| 1 | `geometry` | `error` |",
                                                  "| 1 | `geometry` | `error`, `io` |")}, 1,
     ["geometry (layer 1) may not use io (layer 5)"], []),
    ("a table that allows a cycle within a layer is refused",
     {"docs/architecture.md": FIXTURE_DOC.replace("| 1 | `geometry` | `error` |",
                                                  "| 1 | `geometry` | `error`, `aero` |")
                                         .replace("| 2 | `aero` |", "| 1 | `aero` |")}, 1,
     ["the table allows an import cycle: aero → geometry → aero"], []),
]


def write_tree(root, changes):
    files = dict(FIXTURE)
    files["docs/architecture.md"] = FIXTURE_DOC
    for name, text in changes.items():
        if name == "docs/architecture.md" or name not in files:
            files[name] = text
        else:
            files[name] += text
    for name, text in files.items():
        path = os.path.join(root, *name.split("/"))
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)


def self_test():
    """Runs the checker on the fixture trees; returns the failures (empty if all passed)."""
    failures = []
    for name, changes, code, wanted, unwanted in SELF_TESTS:
        with tempfile.TemporaryDirectory(prefix="check_layers-") as root:
            write_tree(root, changes)
            out = textio.StringIO()
            got = check(os.path.join(root, "src"), os.path.join(root, "docs", "architecture.md"),
                        out, root)
        text = out.getvalue()
        flat = re.sub(r" +", " ", text)
        problems = [f"exit {got}, expected {code}"] if got != code else []
        problems += [f"output lacks {w!r}" for w in wanted if re.sub(r" +", " ", w) not in flat]
        problems += [f"output has {u!r}" for u in unwanted if re.sub(r" +", " ", u) in flat]
        if problems:
            failures.append(f"{name}: " + "; ".join(problems) + "\n    output:\n      "
                            + text.rstrip().replace("\n", "\n      "))
    return failures


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--self-test", action="store_true",
                        help="only run the checker's self-test on its fixture trees")
    args = parser.parse_args(argv)
    failures = self_test()
    if failures:
        print("check_layers.py self-test FAILED (the checker itself is wrong; the library was "
              "not checked):\n  " + "\n  ".join(failures))
        return 2
    print(f"check_layers.py self-test: {len(SELF_TESTS)} cases passed")
    if args.self_test:
        return 0
    return check(SRC, DOC, sys.stdout, REPO)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
