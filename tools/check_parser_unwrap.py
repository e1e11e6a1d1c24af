#!/usr/bin/env python3
"""Grep-level check that the file parsers in crates/dynstab/src/io/ cannot panic on their input.

Outside test modules, a parser may not call `.unwrap()` or `.expect(...)`, and may index or slice
(`v[i]`, `s[a..b]`) only where an invariant makes the index valid whatever the file says. Each
such place is listed in EXCEPTIONS below (file, a regular expression matching the indexed
expression, and the invariant); anything else fails the check, and so does an exception that
no longer matches anything (the list must stay true). The fuzz targets in fuzz/ test the same
property dynamically (docs/robustness.md). Exits non-zero naming every offending line.
"""
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
IO = os.path.join(ROOT, "crates", "dynstab", "src", "io")

# Writers of results (not parsers): their indexing is over the library's own result values.
WRITERS = {"csv_out.rs", "trajectory.rs", "jsbsim.rs", "state_space.rs", "write.rs",
           "history_csv.rs"}

# Readers added after this check was written whose indexing has not been audited yet: their
# unwrap/expect calls still fail the check, their index sites are counted and printed as owed
# (docs/robustness.md), not failed. Remove a file from here once its sites are listed below.
PENDING_AUDIT = set()  # su2.rs, vspaero.rs, fluent.rs: audited (no unchecked indexing)

# (file relative to io/, regex over the indexed expression `NAME[...]`, invariant).
EXCEPTIONS = [
    ("mod.rs", r"text\[\.\.span\.start\.min\(text\.len\(\)\)\]",
     "the end is clamped to the text's length, and toml reports spans on char boundaries"),
    ("avl/mod.rs", r"line\[\.\.cut\]",
     "cut is a byte offset returned by str::find (a char boundary) or the length"),
    ("avl/mod.rs", r"names\[\.\.required\]",
     "numbers() is called with required ≤ names.len() (literal arrays at every call site)"),
    ("avl/mod.rs", r"tokens\[i\]",
     "the loop takes at most tokens.len() indices"),
    ("avl/mod.rs", r"p\[[0-2]\]", "p is a [f64; 3] (fixed-size array type)"),
    ("avl/mod.rs", r"(sym|mach|refs|xref)\[[0-2]\]",
     "Reader::numbers returns at least `required` values or an error; the index is below it"),
    ("avl/mod.rs", r"\.1\[0\]", "Reader::numbers with required = 1 returns ≥ 1 value"),
    ("avl/surface.rs", r"\.1\[0\]", "Reader::numbers with required = 1 returns ≥ 1 value"),
    ("avl/surface.rs", r"panel\[[0-3]\]",
     "Reader::numbers(required 2) returns ≥ 2 values; [2], [3] only under `panel.len() == 4`"),
    ("avl/surface.rs", r"v\[[0-6i]\]",
     "v is a Reader::numbers result indexed below its `required` count or under a length "
     "match, or the fixed [f64; 6] of read_control"),
    ("avl/surface.rs", r"toks\[(0|i \+ 1)\]",
     "read_control returns an error unless toks.len() ≥ 7; i < 6"),
    ("avl/surface.rs", r"(s\.xyz|scale|translate)\[[0-2]\]", "fixed-size [f64; 3] arrays"),
    ("avl/mass.rs", r"line\[1\.\.\]", "the first char was matched as the ASCII '*' or '+'"),
    ("avl/mass.rs", r"(item|self\.factor|self\.offset)\[k\]",
     "k < vals.len() ≤ COLUMNS (numbers() refuses more), arrays of COLUMNS"),
    ("avl/mass.rs", r"target\[\.\.vals\.len\(\)\]", "vals.len() ≤ COLUMNS = target.len()"),
    ("avl/mass.rs", r"it\[[0-9k]\]", "it is a [f64; COLUMNS] item; k in 1..4"),
    ("avl/mass.rs", r"cg\[[0-2]\]", "cg is collected from the range 1..4 (three values)"),
    ("airfoil.rs", r"v\[[01]\]", "under the guard v.len() == 2"),
    ("aircraft_toml.rs", r"shape\[depth\]",
     "walk() recurses only while depth < shape.len() (it stops at the numbers)"),
    ("table.rs", r"(columns|names)\[j\]",
     "the csv reader is not flexible (every record has the header's field count) and j < "
     "ncol in the fast reader; columns has one vector per name"),
    ("table.rs", r"names\[\.\.j\]", "j enumerates names"),
    ("table.rs", r"names\[col\]", "col is a column index recorded by the chunk parser (< ncol)"),
    ("table.rs", r"bytes\[(pos\.\.|pos\.\.end|body_start\.\.)\]",
     "pos, end and body_start are clamped to bytes.len() by find_header"),
    ("table.rs", r"chunks\[0\]", "under the guard chunks.len() == 1"),
    ("table.rs", r"body\[(end\.\.|start\.\.end)\]", "start ≤ end ≤ body.len() by construction"),
    ("table.rs", r"text\[0\]", "after the `!text.is_empty()` / `text.is_empty() ||` guard"),
    ("table.rs", r"c\[i\]", "rows holds indices below the table's row count (every column has it)"),
    ("cfd_record.rs", r"bytes\[\.\.bytes\.len\(\)\.min\(4096\)\]", "the end is clamped to the length"),
    ("avl/surface.rs", r"h\[[0-2]\]", "h is a [f64; 3] hinge vector (fixed-size array type)"),
    ("avl/surface.rs", r"t\[i \+ 1\.\.\]", "i is the byte offset of an ASCII '\"' found by str::find"),
    ("avl/surface.rs", r"rest\[\.\.j\]", "j is the byte offset of an ASCII '\"' found by str::find"),
    ("avl/surface.rs", r"names\[toks\.len\(\) - 1\]", "under the guard toks.len() == 4 || toks.len() == 5 (names has 6)"),
    ("avl/surface.rs", r"toks\[1\]", "under the guard toks.len() >= 2"),
    ("study_table.rs", r"^(table\.columns|columns|schema)\[\.\.j\]$",
     "j enumerates the same slice (j < its length)"),
    ("study_table.rs", r"^columns\[j\]$", "j is taken from 0..columns.len()"),
    ("study_table.rs", r"^v\[i\]$",
     "i comes from v.iter().position(), or is a row below table.rows() of a table whose "
     "columns check_table found all of that length (cell is called only after it)"),
    ("study_table.rs", r"^schema\[record\.len\(\)\]$", "only under record.len() < schema.len()"),
    ("study_table.rs", r"^v\[range\]$",
     "range is a row group's rows within 0..table.rows(), every column checked to that length"),
]

INDEX = re.compile(r"((?:[A-Za-z_][A-Za-z0-9_]*|\))(?:\??\.[A-Za-z_0-9]+)*\??)\[([^\]\[]*)\]")
UNWRAP = re.compile(r"\.(unwrap|expect)\(")


def code_lines(path):
    """(number, code) for each line before the first `#[cfg(test)]`, comments and string
    literals blanked (so `format!("a[{i}]")` and doc text are not code)."""
    out = []
    for no, line in enumerate(open(path, encoding="utf-8"), 1):
        if line.strip().startswith("#[cfg(test)]"):
            break
        code = re.sub(r'"(\\.|[^"\\])*"', '""', line)
        code = code.split("//")[0]
        if code.strip().startswith("#["):
            continue
        out.append((no, code))
    return out


def main():
    failures = []
    pending = {}
    used = set()
    for dirpath, _, files in os.walk(IO):
        for f in sorted(files):
            if not f.endswith(".rs") or f in WRITERS:
                continue
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, IO).replace(os.sep, "/")
            for no, code in code_lines(path):
                if UNWRAP.search(code):
                    failures.append(f"{rel}:{no}: unwrap/expect in a parser: {code.strip()}")
                for m in INDEX.finditer(code):
                    expr = m.group(0)
                    # Types and literals: `[f64; 3]`, `vec![..]`, `&[&str]`, `[0.0; N]`.
                    if ";" in m.group(2) or m.group(1) in ("vec", "Vec"):
                        continue
                    hit = [i for i, (ef, rx, _) in enumerate(EXCEPTIONS)
                           if ef == rel and re.search(rx, expr)]
                    if hit:
                        used.update(hit)
                    elif f in PENDING_AUDIT:
                        pending[rel] = pending.get(rel, 0) + 1
                    else:
                        failures.append(f"{rel}:{no}: indexing without a listed invariant: "
                                        f"{expr}  ({code.strip()})")
    for i, (ef, rx, why) in enumerate(EXCEPTIONS):
        if i not in used:
            failures.append(f"exception no longer used (remove it): {ef} {rx} — {why}")
    for rel, count in sorted(pending.items()):
        print(f"not yet audited (owed, docs/robustness.md): {rel}: {count} index sites")
    if failures:
        print("\n".join(failures))
        print(f"{len(failures)} problem(s); see tools/check_parser_unwrap.py")
        return 1
    print(f"parsers in crates/dynstab/src/io: no unwrap/expect, "
          f"{len(used)} documented indexing invariants")
    return 0


if __name__ == "__main__":
    sys.exit(main())
