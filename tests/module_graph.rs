//! The module graph keeps the layers of `docs/architecture.md`: data flows one way, from the physics to what shows
//! it. This test reads the sources (std only: no crates, not the library) and checks three things of the graph of
//! `crate::` paths between modules:
//!
//! - no module of the library, nor the Python binding, imports a front end (`cli`, `lab`, `render`, `ui`, `viewer`);
//! - no edge points up the layers ([`LAYERS`]): a module uses only modules of its own layer or below;
//! - no cycle, neither between top-level modules nor between the files of one folder module (`model/`, `engine/`, …).
//!
//! What counts as an edge: every path to another module of the crate — `use crate::a::b`, grouped
//! `use crate::{a::x, b::{y, z}}`, inline `crate::a::f(…)` (and `$crate::a::…` in macro bodies), `super::`/`self::`
//! and child-module paths resolved to the module they name, a module imported by `use` and then used as a prefix,
//! an exported macro (`out!`) used outside its file, and in the Python binding (and any `crates/*/src`) the
//! `dorsal::a::…` paths. A path through a re-export (`pub use`, `crate::prelude::…`, `super::Name` where the
//! parent only imports `Name`) is followed to the module that defines the item. Comments, doc comments and string
//! literals are stripped first, and every item under `#[cfg(test)]` (a `mod tests { … }` block, found by brace
//! matching, or a single test-only item) is left out: test code may reach anywhere.
//!
//! Run it alone without cargo: `rustc --edition 2021 --test tests/module_graph.rs -o /tmp/mg && /tmp/mg`
//! (from the repository root). `MODULE_GRAPH_DUMP=1` prints every edge with all its sites.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Each top-level module's layer (`docs/architecture.md`, "Layers"); a module may use its own layer and those below.
///
/// Layer 0 is the base that every layer may use: `format` (number formatting) and `toml_strict` (a strict TOML
/// deserializer) depend on nothing else in the crate. The other utilities sit on the physics or the engine (`style`
/// on `model::forces`, `mesh` on `model::hull`, `input` on `engine::program`, `output` on `input`, `interrupt` on
/// `output`), so they are in the outputs' layer with their users. The analysis (trim, stability) needs the model
/// alone; the front door (`simulator`) the engine; the standard maneuvers run their companions on it, and the
/// studies run the maneuvers. The Python binding (`python`) sits with the front ends; it is not in [`FRONT_ENDS`]
/// only because nothing in the library could import it.
const LAYERS: &[(&str, u8)] = &[
    // base: used by every layer, depends on nothing in the crate
    ("format", 0),
    ("toml_strict", 0),
    ("memory", 0),
    // physics
    ("model", 1),
    ("waves", 1),
    // the model's linear analysis, and the run-time
    ("analysis", 2),
    ("engine", 2),
    // the front door, and the towing tank (the model's loads at prescribed motions, against its analysis)
    ("simulator", 3),
    ("tank", 3),
    // the standard maneuvers, and identification from trials (its zig-zag trial is the catalogue's)
    ("maneuvers", 4),
    ("ident", 4),
    // studies of many runs
    ("studies", 5),
    // outputs, and the utilities that build on the physics for them
    ("record", 6),
    ("mcap", 6),
    ("track", 6),
    ("report", 6),
    ("output", 6),
    ("input", 6),
    ("interrupt", 6),
    ("style", 6),
    ("mesh", 6),
    // the FMU (crates/fmu): the vehicle for other tools, on the front door
    ("variables", 6),
    ("instance", 6),
    ("description", 6),
    ("abi", 6),
    // front ends
    ("cli", 7),
    ("lab", 7),
    ("render", 7),
    ("ui", 7),
    ("viewer", 7),
    ("python", 7),
];

/// The workspace's crates in the order of the data flow, each with its top-level modules (a crate's modules are
/// all in layers at or above the previous crate's): the simulation core, what shows its results, the lab's logic,
/// the viewer, the command line (this package, `src/`), the Python binding.
const CRATES: &[(&str, &[&str])] = &[
    (
        "crates/core",
        &[
            "format",
            "toml_strict",
            "memory",
            "model",
            "waves",
            "analysis",
            "engine",
            "simulator",
            "tank",
            "maneuvers",
            "ident",
            "studies",
        ],
    ),
    (
        "crates/outputs",
        &[
            "record",
            "mcap",
            "track",
            "report",
            "output",
            "input",
            "interrupt",
            "style",
            "mesh",
        ],
    ),
    ("crates/fmu", &["variables", "instance", "description", "abi"]),
    ("crates/lab", &["lab"]),
    ("crates/viewer", &["render", "ui", "viewer"]),
    ("src", &["cli"]),
    ("python", &["python"]),
];

/// What the graph still has and the tests tolerate, each with why (issue 29's remaining work); a test fails when
/// one of these is gone, so that the list stays true. Front-end imports: (importer, front end).
const KNOWN_FRONT_END_IMPORTS: &[(&str, &str, &str)] = &[];

/// File-level cycles tolerated, by folder, with why.
const KNOWN_CYCLES: &[(&str, &str)] = &[];

/// The front ends: what a user drives. No other module of the library, nor the Python binding, may use them.
const FRONT_ENDS: &[&str] = &["cli", "lab", "render", "ui", "viewer"];

// ---------------------------------------------------------------------------------------------------------------
// Tokens: comments and literals stripped.

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    /// `::`
    Sep,
    Punct(char),
    /// A string literal, with its raw text (a `#[path = "…"]` needs it; nothing else looks inside).
    Str(String),
    /// Any other literal (a number, a char).
    Lit,
}

#[derive(Clone, Debug)]
struct Token {
    tok: Tok,
    line: u32,
}

fn is_ident_start(c: char) -> bool {
    c == '_' || c.is_alphabetic()
}

fn is_ident_char(c: char) -> bool {
    c == '_' || c.is_alphanumeric()
}

/// Tokens of a Rust source: comments (line, doc, block, nested) are dropped, string and char literals become one
/// token each, lifetimes are dropped.
fn tokenize(source: &str) -> Vec<Token> {
    let c: Vec<char> = source.chars().collect();
    let n = c.len();
    let at = |i: usize| if i < n { c[i] } else { '\0' };
    let mut out = Vec::new();
    let mut line = 1u32;
    let mut i = 0;
    // Skips a quoted string starting at the quote c[i] (escapes allowed), returning the index after it.
    let skip_string = |mut i: usize, line: &mut u32| -> (usize, String) {
        let start = i + 1;
        i += 1;
        while i < n && c[i] != '"' {
            if c[i] == '\\' {
                i += 1;
            }
            if i < n && c[i] == '\n' {
                *line += 1;
            }
            i += 1;
        }
        (i + 1, c[start..i.min(n)].iter().collect())
    };
    // Skips a raw string: c[i] is the first '#' or the quote; `hashes` '#'s.
    let skip_raw = |mut i: usize, line: &mut u32| -> (usize, String) {
        let mut hashes = 0;
        while at(i) == '#' {
            hashes += 1;
            i += 1;
        }
        // c[i] == '"'
        i += 1;
        let start = i;
        loop {
            if i >= n {
                return (n, String::new());
            }
            if c[i] == '"' && (0..hashes).all(|k| at(i + 1 + k) == '#') {
                let text = c[start..i].iter().collect();
                return (i + 1 + hashes, text);
            }
            if c[i] == '\n' {
                *line += 1;
            }
            i += 1;
        }
    };
    while i < n {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            while i < n && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < n {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
            }
        } else if ch == '"' {
            let l = line;
            let (next, text) = skip_string(i, &mut line);
            out.push(Token {
                tok: Tok::Str(text),
                line: l,
            });
            i = next;
        } else if ch == '\'' {
            let l = line;
            if at(i + 1) == '\\' {
                // an escaped char: '\n', '\'', '\u{…}'
                i += 3;
                while i < n && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
                out.push(Token { tok: Tok::Lit, line: l });
            } else if at(i + 2) == '\'' {
                i += 3;
                out.push(Token { tok: Tok::Lit, line: l });
            } else {
                // a lifetime or a label
                i += 1;
                while i < n && is_ident_char(c[i]) {
                    i += 1;
                }
            }
        } else if is_ident_start(ch) {
            let start = i;
            while i < n && is_ident_char(c[i]) {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            let next = at(i);
            let l = line;
            if matches!(word.as_str(), "r" | "br" | "cr")
                && (next == '"' || (next == '#' && matches!(at(i + 1), '"' | '#')))
            {
                let (after, text) = skip_raw(i, &mut line);
                out.push(Token {
                    tok: Tok::Str(text),
                    line: l,
                });
                i = after;
            } else if matches!(word.as_str(), "b" | "c") && next == '"' {
                let (after, text) = skip_string(i, &mut line);
                out.push(Token {
                    tok: Tok::Str(text),
                    line: l,
                });
                i = after;
            } else if word == "b" && next == '\'' {
                if at(i + 1) == '\\' {
                    i += 3;
                    while i < n && c[i] != '\'' {
                        i += 1;
                    }
                    i += 1;
                } else {
                    i += 3;
                }
                out.push(Token { tok: Tok::Lit, line: l });
            } else if word == "r" && next == '#' && is_ident_start(at(i + 1)) {
                // a raw identifier, r#type
                i += 1;
                let start = i;
                while i < n && is_ident_char(c[i]) {
                    i += 1;
                }
                out.push(Token {
                    tok: Tok::Ident(c[start..i].iter().collect()),
                    line: l,
                });
            } else {
                out.push(Token {
                    tok: Tok::Ident(word),
                    line: l,
                });
            }
        } else if ch.is_ascii_digit() {
            while i < n && (is_ident_char(c[i]) || (c[i] == '.' && at(i + 1).is_ascii_digit())) {
                i += 1;
            }
            out.push(Token { tok: Tok::Lit, line });
        } else if ch == ':' && at(i + 1) == ':' {
            out.push(Token { tok: Tok::Sep, line });
            i += 2;
        } else {
            out.push(Token {
                tok: Tok::Punct(ch),
                line,
            });
            i += 1;
        }
    }
    out
}

fn is_punct(t: &Token, p: char) -> bool {
    t.tok == Tok::Punct(p)
}

fn ident(t: &Token) -> Option<&str> {
    match &t.tok {
        Tok::Ident(s) => Some(s),
        _ => None,
    }
}

/// The index of the bracket that closes the one at `open` (`(`/`)`, `[`/`]`, `{`/`}`).
fn matching(toks: &[Token], open: usize) -> usize {
    let (o, c) = match toks[open].tok {
        Tok::Punct('(') => ('(', ')'),
        Tok::Punct('[') => ('[', ']'),
        _ => ('{', '}'),
    };
    let mut depth = 0;
    for (k, t) in toks.iter().enumerate().skip(open) {
        if is_punct(t, o) {
            depth += 1;
        } else if is_punct(t, c) {
            depth -= 1;
            if depth == 0 {
                return k;
            }
        }
    }
    toks.len() - 1
}

/// Whether a `cfg(…)` predicate (its tokens between the parentheses) holds only under test: `test`,
/// `all(…, test, …)`, `any(…)` of test-only predicates.
fn test_only(pred: &[Token]) -> bool {
    // split the top level at commas
    fn args(toks: &[Token]) -> Vec<&[Token]> {
        let mut out = Vec::new();
        let mut depth = 0;
        let mut start = 0;
        for (k, t) in toks.iter().enumerate() {
            match t.tok {
                Tok::Punct('(') => depth += 1,
                Tok::Punct(')') => depth -= 1,
                Tok::Punct(',') if depth == 0 => {
                    out.push(&toks[start..k]);
                    start = k + 1;
                }
                _ => {}
            }
        }
        if start < toks.len() {
            out.push(&toks[start..]);
        }
        out
    }
    match pred {
        [t] => ident(t) == Some("test"),
        [head, open, inner @ .., close] if is_punct(open, '(') && is_punct(close, ')') => match ident(head) {
            Some("all") => args(inner).iter().any(|a| test_only(a)),
            Some("any") => {
                let a = args(inner);
                !a.is_empty() && a.iter().all(|a| test_only(a))
            }
            _ => false,
        },
        _ => false,
    }
}

/// The tokens left once every item under a test-only `#[cfg(…)]` is removed (a `mod tests { … }` block to its
/// matching brace, or one item to its `;`); a test-only inner attribute `#![cfg(test)]` removes the whole file.
fn without_test_code(toks: Vec<Token>) -> Vec<Token> {
    let mut keep = vec![true; toks.len()];
    let mut i = 0;
    while i < toks.len() {
        let inner = i + 1 < toks.len() && is_punct(&toks[i + 1], '!');
        let open = if inner { i + 2 } else { i + 1 };
        if is_punct(&toks[i], '#') && open < toks.len() && is_punct(&toks[open], '[') {
            let close = matching(&toks, open);
            let attr = &toks[open + 1..close];
            let is_test = attr.len() >= 3
                && ident(&attr[0]) == Some("cfg")
                && is_punct(&attr[1], '(')
                && is_punct(&attr[attr.len() - 1], ')')
                && test_only(&attr[2..attr.len() - 1]);
            if is_test && inner {
                return Vec::new();
            }
            if is_test {
                // skip any further attributes, then the item: to its `;`, or through its `{ … }`
                let mut k = close + 1;
                while k + 1 < toks.len() && is_punct(&toks[k], '#') && is_punct(&toks[k + 1], '[') {
                    k = matching(&toks, k + 1) + 1;
                }
                let mut depth = 0i32;
                while k < toks.len() {
                    match toks[k].tok {
                        Tok::Punct('(') | Tok::Punct('[') => depth += 1,
                        Tok::Punct(')') | Tok::Punct(']') => depth -= 1,
                        Tok::Punct(';') if depth == 0 => break,
                        Tok::Punct('{') if depth == 0 => {
                            k = matching(&toks, k);
                            break;
                        }
                        _ => {}
                    }
                    k += 1;
                }
                let end = k.min(toks.len() - 1);
                keep[i..=end].iter_mut().for_each(|x| *x = false);
                i = end + 1;
                continue;
            }
            i = close + 1;
            continue;
        }
        i += 1;
    }
    toks.into_iter().zip(keep).filter(|(_, k)| *k).map(|(t, _)| t).collect()
}

// ---------------------------------------------------------------------------------------------------------------
// What one file says: its `mod` declarations, its `use` leaves, its other paths, its exported macros.

/// `mod name;` or `mod name { … }`, inside the inline modules `inline` of its file.
#[derive(Debug, Clone)]
struct ModDecl {
    inline: Vec<String>,
    name: String,
    path_attr: Option<String>,
    block: bool,
}

/// One path: a `use` leaf (with the name it binds) or a path in code.
#[derive(Debug, Clone)]
struct RawPath {
    inline: Vec<String>,
    segs: Vec<String>,
    line: u32,
    /// For a `use` leaf: the name it binds (None for a glob or `as _`).
    binds: Option<String>,
    is_use: bool,
}

#[derive(Debug, Default)]
struct Parsed {
    mods: Vec<ModDecl>,
    paths: Vec<RawPath>,
    /// `#[macro_export] macro_rules! name`
    exported_macros: Vec<String>,
    /// `name!` invocations, with their line and inline module
    macro_calls: Vec<(String, u32)>,
    /// Whether the braces balance (a check of the tokenizer: a literal misread would unbalance them).
    balanced: bool,
}

/// The attributes just before token `k` (walking back over `pub`, `pub(crate)`, …): their tokens.
fn attributes_before(toks: &[Token], mut k: usize) -> Vec<Vec<Token>> {
    let mut attrs = Vec::new();
    while k > 0 {
        let t = &toks[k - 1];
        if matches!(ident(t), Some("pub" | "crate" | "super" | "self" | "in")) || is_punct(t, '(') || is_punct(t, ')') {
            k -= 1;
        } else if is_punct(t, ']') {
            // find the opening '['
            let mut depth = 0;
            let mut j = k - 1;
            loop {
                if is_punct(&toks[j], ']') {
                    depth += 1;
                } else if is_punct(&toks[j], '[') {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                if j == 0 {
                    return attrs;
                }
                j -= 1;
            }
            attrs.push(toks[j + 1..k - 1].to_vec());
            k = j;
            if k > 0 && is_punct(&toks[k - 1], '!') {
                k -= 1;
            }
            if k > 0 && is_punct(&toks[k - 1], '#') {
                k -= 1;
            }
        } else {
            break;
        }
    }
    attrs
}

/// The leaves of a use tree starting at `*i`, each with the prefix it is under.
fn use_tree(toks: &[Token], i: &mut usize, prefix: Vec<String>, out: &mut Vec<(Vec<String>, Option<String>, u32)>) {
    let mut segs = prefix;
    if *i < toks.len() && toks[*i].tok == Tok::Sep {
        *i += 1;
    }
    while *i < toks.len() {
        let t = &toks[*i];
        match &t.tok {
            Tok::Ident(s) => {
                segs.push(s.clone());
                let line = t.line;
                *i += 1;
                if *i < toks.len() && toks[*i].tok == Tok::Sep {
                    *i += 1;
                    continue;
                }
                if segs.len() > 1 && segs.last().map(String::as_str) == Some("self") {
                    segs.pop();
                }
                let mut binds = segs.last().cloned();
                if *i + 1 < toks.len() && ident(&toks[*i]) == Some("as") {
                    binds = ident(&toks[*i + 1]).filter(|a| *a != "_").map(str::to_string);
                    *i += 2;
                }
                out.push((segs, binds, line));
                return;
            }
            Tok::Punct('{') => {
                *i += 1;
                while *i < toks.len() && !is_punct(&toks[*i], '}') {
                    use_tree(toks, i, segs.clone(), out);
                    if *i < toks.len() && is_punct(&toks[*i], ',') {
                        *i += 1;
                    } else if *i < toks.len() && !is_punct(&toks[*i], '}') {
                        *i += 1; // malformed: step on
                    }
                }
                *i += 1;
                return;
            }
            Tok::Punct('*') => {
                *i += 1;
                segs.push("*".to_string());
                out.push((segs, None, t.line));
                return;
            }
            _ => return,
        }
    }
}

fn parse(source: &str) -> Parsed {
    let toks = without_test_code(tokenize(source));
    let mut p = Parsed::default();
    // the inline modules open at this point: (name, brace depth inside it)
    let mut inline: Vec<(String, i32)> = Vec::new();
    let mut depth = 0i32;
    let mut pending_inline: Option<String> = None;
    let names = |inline: &Vec<(String, i32)>| inline.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    let mut i = 0;
    while i < toks.len() {
        let t = &toks[i];
        match &t.tok {
            Tok::Punct('{') => {
                depth += 1;
                if let Some(name) = pending_inline.take() {
                    inline.push((name, depth));
                }
            }
            Tok::Punct('}') => {
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
                depth -= 1;
            }
            Tok::Ident(w) if w == "mod" && i + 2 < toks.len() => {
                if let Some(name) = ident(&toks[i + 1]) {
                    let block = is_punct(&toks[i + 2], '{');
                    let path_attr = attributes_before(&toks, i)
                        .into_iter()
                        .find_map(|a| match a.as_slice() {
                            [k, eq, Token { tok: Tok::Str(s), .. }]
                                if ident(k) == Some("path") && is_punct(eq, '=') =>
                            {
                                Some(s.clone())
                            }
                            _ => None,
                        });
                    p.mods.push(ModDecl {
                        inline: names(&inline),
                        name: name.to_string(),
                        path_attr,
                        block,
                    });
                    if block {
                        pending_inline = Some(name.to_string());
                    }
                    i += 2;
                    continue;
                }
            }
            Tok::Ident(w) if w == "use" => {
                let mut k = i + 1;
                let mut leaves = Vec::new();
                use_tree(&toks, &mut k, Vec::new(), &mut leaves);
                for (segs, binds, line) in leaves {
                    p.paths.push(RawPath {
                        inline: names(&inline),
                        segs,
                        line,
                        binds,
                        is_use: true,
                    });
                }
                // on to the `;`
                while k < toks.len() && !is_punct(&toks[k], ';') {
                    k += 1;
                }
                i = k + 1;
                continue;
            }
            Tok::Ident(w) if w == "macro_rules" && i + 2 < toks.len() && is_punct(&toks[i + 1], '!') => {
                if let Some(name) = ident(&toks[i + 2]) {
                    let exported = attributes_before(&toks, i)
                        .iter()
                        .any(|a| a.len() == 1 && ident(&a[0]) == Some("macro_export"));
                    if exported {
                        p.exported_macros.push(name.to_string());
                    }
                }
                i += 3;
                continue;
            }
            Tok::Ident(w) => {
                let after_sep = i > 0 && toks[i - 1].tok == Tok::Sep;
                let after_dot = i > 0 && is_punct(&toks[i - 1], '.');
                if !after_sep && !after_dot {
                    // a path: w (:: ident)*
                    let mut segs = vec![w.clone()];
                    let mut k = i + 1;
                    while k + 1 < toks.len() && toks[k].tok == Tok::Sep {
                        match ident(&toks[k + 1]) {
                            Some(s) => segs.push(s.to_string()),
                            None => break,
                        }
                        k += 2;
                    }
                    if segs.len() > 1 {
                        p.paths.push(RawPath {
                            inline: names(&inline),
                            segs,
                            line: t.line,
                            binds: None,
                            is_use: false,
                        });
                        i = k;
                        continue;
                    } else if k < toks.len() && is_punct(&toks[k], '!') {
                        p.macro_calls.push((w.clone(), t.line));
                    }
                }
            }
            _ => {}
        }
        i += 1;
    }
    p.balanced = depth == 0 && inline.is_empty();
    p
}

// ---------------------------------------------------------------------------------------------------------------
// The crate: files → modules → resolved edges.

/// One edge site: a path in `from` (a file, relative to the repository) at `line` that names `item` of `to`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Site {
    from: String,
    line: u32,
    to: String,
    item: String,
}

#[derive(Debug, Default)]
struct Graph {
    /// Every file's top-level node (`model`, `python`, …); the crate roots have none.
    node_of: BTreeMap<String, String>,
    sites: Vec<Site>,
    /// Files that no `mod` declaration reaches (neither compiled nor checked).
    unreached: Vec<String>,
    /// Files whose braces do not balance once tokenized (the scan misread them).
    unbalanced: Vec<String>,
    /// The real path of each file of a member crate ([`workspace_files`]).
    real: BTreeMap<String, String>,
}

/// The top-level module a file of the crate belongs to: `src/model/vehicle.rs` → `model`; `src/lib.rs`,
/// `src/main.rs` and `src/bin/…` are roots (None).
fn top_level(file: &str) -> Option<String> {
    let rest = file.strip_prefix("src/")?;
    if rest == "lib.rs" || rest == "main.rs" || rest.starts_with("bin/") {
        return None;
    }
    Some(rest.split('/').next()?.trim_end_matches(".rs").to_string())
}

/// A crate beside the library that uses it by name: `python/src/…` → `python`, `crates/x/src/…` → `crates/x`.
fn satellite(file: &str) -> Option<String> {
    if file.starts_with("python/src/") {
        return Some("python".to_string());
    }
    let rest = file.strip_prefix("crates/")?;
    let (name, tail) = rest.split_once('/')?;
    tail.starts_with("src/").then(|| format!("crates/{name}"))
}

fn dir_of(file: &str) -> String {
    file.rsplit_once('/').map_or(String::new(), |(d, _)| d.to_string())
}

fn scan(files: &[(String, String)]) -> Graph {
    let parsed: BTreeMap<&str, Parsed> = files.iter().map(|(f, s)| (f.as_str(), parse(s))).collect();
    let exists = |f: &str| parsed.contains_key(f);

    // modules of the library: path → file; inline modules map to their file
    let mut module_file: HashMap<Vec<String>, String> = HashMap::new();
    let mut file_module: HashMap<String, Vec<String>> = HashMap::new();
    let mut alternates: HashMap<String, Vec<String>> = HashMap::new();
    if exists("src/lib.rs") {
        // (file, module path, the folder its `mod x;` children are in)
        let mut queue = vec![("src/lib.rs".to_string(), Vec::<String>::new(), "src".to_string())];
        while let Some((file, module, child_dir)) = queue.pop() {
            if file_module.contains_key(&file) {
                continue;
            }
            file_module.insert(file.clone(), module.clone());
            module_file.entry(module.clone()).or_insert_with(|| file.clone());
            for decl in &parsed[file.as_str()].mods {
                let mut path = module.clone();
                path.extend(decl.inline.iter().cloned());
                path.push(decl.name.clone());
                let mut dir = child_dir.clone();
                for m in &decl.inline {
                    dir = format!("{dir}/{m}");
                }
                if decl.block {
                    module_file.entry(path).or_insert_with(|| file.clone());
                    continue;
                }
                let candidates = match &decl.path_attr {
                    Some(p) => vec![format!(
                        "{}/{p}",
                        if decl.inline.is_empty() {
                            dir_of(&file)
                        } else {
                            dir.clone()
                        }
                    )],
                    None => vec![format!("{dir}/{}.rs", decl.name), format!("{dir}/{}/mod.rs", decl.name)],
                };
                if let Some(child) = candidates.into_iter().find(|c| exists(c)) {
                    let sub = if child.ends_with("/mod.rs") {
                        dir_of(&child)
                    } else {
                        child.trim_end_matches(".rs").to_string()
                    };
                    // one module, several files (`#[cfg(…)] #[path = "native.rs"] mod platform;` and its `web.rs`)
                    match module_file.get(&path) {
                        Some(first) if *first != child => {
                            alternates.entry(first.clone()).or_default().push(child.clone())
                        }
                        Some(_) => {}
                        None => {
                            module_file.insert(path.clone(), child.clone());
                        }
                    }
                    queue.push((child, path, sub));
                }
            }
        }
    }

    // every module's names bound by `use`, absolute: (module, name) → path
    let satellite_ctx = |file: &str| satellite(file).map(|s| vec![format!("<{s}>")]);
    let context = |file: &str, inline: &[String]| -> Option<Vec<String>> {
        let mut m = satellite_ctx(file).or_else(|| file_module.get(file).cloned())?;
        m.extend(inline.iter().cloned());
        Some(m)
    };
    let mut binds: HashMap<(Vec<String>, String), Vec<String>> = HashMap::new();
    let absolute = |segs: &[String],
                    ctx: &[String],
                    binds: &HashMap<(Vec<String>, String), Vec<String>>,
                    modules_only: bool|
     -> Option<Vec<String>> {
        let foreign = ctx.first().is_some_and(|c| c.starts_with('<'));
        let first = segs[0].as_str();
        let mut out: Vec<String>;
        match first {
            "crate" if !foreign => out = segs[1..].to_vec(),
            "dorsal" if foreign => out = segs[1..].to_vec(),
            c if WORKSPACE_CRATES.contains(&c) => out = segs[1..].to_vec(),
            "self" if !foreign => {
                out = ctx.to_vec();
                out.extend(segs[1..].iter().cloned());
            }
            "super" if !foreign => {
                out = ctx.to_vec();
                let mut k = 0;
                while k < segs.len() && segs[k] == "super" {
                    out.pop()?;
                    k += 1;
                }
                out.extend(segs[k..].iter().cloned());
            }
            _ => {
                let mut child = ctx.to_vec();
                child.push(first.to_string());
                if !foreign && module_file.contains_key(&child) {
                    out = ctx.to_vec();
                    out.extend(segs.iter().cloned());
                } else if let Some(target) = binds.get(&(ctx.to_vec(), first.to_string())) {
                    if modules_only && !module_file.contains_key(target) {
                        return None;
                    }
                    out = target.clone();
                    out.extend(segs[1..].iter().cloned());
                } else {
                    return None;
                }
            }
        }
        Some(out)
    };
    // two rounds, so that a `use` of a name another `use` bound resolves too
    for _ in 0..2 {
        for (file, p) in &parsed {
            for raw in p.paths.iter().filter(|r| r.is_use) {
                let (Some(ctx), Some(name)) = (context(file, &raw.inline), &raw.binds) else {
                    continue;
                };
                if let Some(abs) = absolute(&raw.segs, &ctx, &binds, false) {
                    binds.insert((ctx, name.clone()), abs);
                }
            }
        }
    }
    let macros: HashMap<&str, &str> = parsed
        .iter()
        .filter(|(f, _)| file_module.contains_key(**f))
        .flat_map(|(f, p)| p.exported_macros.iter().map(move |m| (m.as_str(), *f)))
        .collect();

    // a path, absolute, to the file that defines what it names, following re-exports
    let resolve = |segs: &[String]| -> Option<(String, String)> {
        let mut segs = segs.to_vec();
        for _ in 0..16 {
            let mut p = segs.len();
            while p > 0 && !module_file.contains_key(&segs[..p]) {
                p -= 1;
            }
            let module = segs[..p].to_vec();
            let rest = &segs[p..];
            if let Some(first) = rest.first() {
                if first == "*" {
                    // a glob names the module
                } else if let Some(target) = binds.get(&(module.clone(), first.clone())) {
                    let mut next = target.clone();
                    next.extend(rest[1..].iter().cloned());
                    if next != segs {
                        segs = next;
                        continue;
                    }
                } else if module.is_empty() {
                    if let Some(f) = macros.get(first.as_str()) {
                        return Some((f.to_string(), format!("{first}!")));
                    }
                }
            }
            let file = module_file.get(&module)?.clone();
            return Some((file, segs.join("::")));
        }
        None
    };

    let mut graph = Graph::default();
    for (file, p) in &parsed {
        let node = top_level(file)
            .filter(|_| file_module.contains_key(*file))
            .or_else(|| satellite(file));
        let in_crate = file_module.contains_key(*file) || satellite(file).is_some();
        if !in_crate {
            if top_level(file).is_some() {
                graph.unreached.push(file.to_string());
            }
            continue;
        }
        if let Some(n) = &node {
            graph.node_of.insert(file.to_string(), n.clone());
        }
        if !p.balanced {
            graph.unbalanced.push(file.to_string());
        }
        let mut seen = BTreeSet::new();
        for raw in &p.paths {
            let Some(ctx) = context(file, &raw.inline) else {
                continue;
            };
            let Some(abs) = absolute(&raw.segs, &ctx, &binds, !raw.is_use) else {
                continue;
            };
            let Some((to, item)) = resolve(&abs) else { continue };
            if to == "src/lib.rs" || to == *file {
                continue;
            }
            let others = alternates.get(&to).cloned().unwrap_or_default();
            for to in std::iter::once(to).chain(others) {
                if to != *file && seen.insert((raw.line, to.clone(), item.clone())) {
                    graph.sites.push(Site {
                        from: file.to_string(),
                        line: raw.line,
                        to,
                        item: item.clone(),
                    });
                }
            }
        }
        for (name, line) in &p.macro_calls {
            if let Some(def) = macros.get(name.as_str()) {
                if def != file && seen.insert((*line, def.to_string(), format!("{name}!"))) {
                    graph.sites.push(Site {
                        from: file.to_string(),
                        line: *line,
                        to: def.to_string(),
                        item: format!("{name}!"),
                    });
                }
            }
        }
    }
    graph.sites.sort();
    graph
}

// ---------------------------------------------------------------------------------------------------------------
// Graphs: edges with their sites, Tarjan's strongly connected components.

/// Edges between nodes, each with its sites.
type Edges = BTreeMap<(String, String), Vec<Site>>;

/// The top-level graph: edges between top-level modules (and the satellites).
fn top_level_edges(g: &Graph) -> Edges {
    let mut edges = Edges::new();
    for s in &g.sites {
        let (Some(a), Some(b)) = (g.node_of.get(&s.from), g.node_of.get(&s.to)) else {
            continue;
        };
        if a != b {
            edges.entry((a.clone(), b.clone())).or_default().push(s.clone());
        }
    }
    edges
}

/// The file graph inside each top-level module that is a folder: folder → edges between its files.
fn folder_edges(g: &Graph) -> BTreeMap<String, Edges> {
    let mut out: BTreeMap<String, Edges> = BTreeMap::new();
    for s in &g.sites {
        let (Some(a), Some(b)) = (g.node_of.get(&s.from), g.node_of.get(&s.to)) else {
            continue;
        };
        let folder = format!("src/{a}/");
        if a == b && s.from.starts_with(&folder) && s.from != s.to {
            let short = |f: &str| f.trim_start_matches("src/").to_string();
            out.entry(a.clone())
                .or_default()
                .entry((short(&s.from), short(&s.to)))
                .or_default()
                .push(s.clone());
        }
    }
    out
}

/// Tarjan's strongly connected components with more than one node, each sorted.
fn cycles(edges: &Edges) -> Vec<Vec<String>> {
    let mut nodes: BTreeSet<&str> = BTreeSet::new();
    let mut adj: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (a, b) in edges.keys() {
        nodes.insert(a);
        nodes.insert(b);
        adj.entry(a).or_default().push(b);
    }
    struct T<'a> {
        adj: &'a BTreeMap<&'a str, Vec<&'a str>>,
        index: HashMap<&'a str, usize>,
        low: HashMap<&'a str, usize>,
        on: BTreeSet<&'a str>,
        stack: Vec<&'a str>,
        next: usize,
        out: Vec<Vec<String>>,
    }
    fn connect<'a>(t: &mut T<'a>, v: &'a str) {
        t.index.insert(v, t.next);
        t.low.insert(v, t.next);
        t.next += 1;
        t.stack.push(v);
        t.on.insert(v);
        for &w in t.adj.get(v).map(Vec::as_slice).unwrap_or(&[]) {
            if !t.index.contains_key(w) {
                connect(t, w);
                let l = t.low[v].min(t.low[w]);
                t.low.insert(v, l);
            } else if t.on.contains(w) {
                let l = t.low[v].min(t.index[w]);
                t.low.insert(v, l);
            }
        }
        if t.low[v] == t.index[v] {
            let mut scc = Vec::new();
            loop {
                let w = t.stack.pop().unwrap();
                t.on.remove(w);
                scc.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if scc.len() > 1 {
                scc.sort();
                t.out.push(scc);
            }
        }
    }
    let mut t = T {
        adj: &adj,
        index: HashMap::new(),
        low: HashMap::new(),
        on: BTreeSet::new(),
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in nodes {
        if !t.index.contains_key(v) {
            connect(&mut t, v);
        }
    }
    t.out.sort();
    t.out
}

/// The real paths of the member crates' files, for messages ([`Graph::real`]).
static REAL_PATHS: std::sync::OnceLock<BTreeMap<String, String>> = std::sync::OnceLock::new();

fn site_text(s: &Site) -> String {
    let real = REAL_PATHS.get().and_then(|r| r.get(&s.from));
    let shown = real.map_or_else(|| s.from.trim_start_matches("src/"), String::as_str);
    format!("{}:{} uses {}", shown, s.line, s.item)
}

/// Each cycle: its members and every edge between them with one example site.
fn describe_cycles(edges: &Edges, label: &str) -> Vec<String> {
    cycles(edges)
        .into_iter()
        .map(|scc| {
            let mut text = format!("{label}cycle {{{}}}:", scc.join(", "));
            for ((a, b), sites) in edges {
                if scc.contains(a) && scc.contains(b) {
                    let _ = write!(
                        text,
                        "\n    {a} -> {b}: {} ({} site(s))",
                        site_text(&sites[0]),
                        sites.len()
                    );
                }
            }
            text
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------------------------
// The crate on disk.

fn repository_root() -> PathBuf {
    if let Some(dir) = option_env!("CARGO_MANIFEST_DIR") {
        return PathBuf::from(dir);
    }
    let mut dir = std::env::current_dir().unwrap();
    while !(dir.join("Cargo.toml").is_file() && dir.join("src/lib.rs").is_file()) {
        assert!(
            dir.pop(),
            "run from inside the repository (no Cargo.toml with src/lib.rs above the current folder)"
        );
    }
    dir
}

fn rust_files(root: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut paths: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
    paths.sort();
    for path in paths {
        if path.is_dir() {
            rust_files(root, &path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let rel = path.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
            out.push((rel, std::fs::read_to_string(&path).unwrap()));
        }
    }
}

/// The workspace's library crates as their sources name them (`dorsal_core::model::…`): a path through one is a
/// path to that module of the one library the crates make together.
const WORKSPACE_CRATES: &[&str] = &["dorsal_core", "dorsal_outputs", "dorsal_lab", "dorsal_viewer"];

/// The workspace's files in one view, as the modules of one library: each member crate's `src/…` under `src/`
/// (the crates' roots joined into one `src/lib.rs`), the Python binding beside it. Returns the files and, for each
/// file of a member crate, its real path (`src/model/vehicle.rs` → `crates/core/src/model/vehicle.rs`).
fn workspace_files(root: &Path) -> (Vec<(String, String)>, BTreeMap<String, String>) {
    let mut files = Vec::new();
    let mut real = BTreeMap::new();
    rust_files(root, &root.join("src"), &mut files);
    let mut roots = String::new();
    if let Ok(entries) = std::fs::read_dir(root.join("crates")) {
        let mut crates: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
        crates.sort();
        for c in crates {
            let mut member = Vec::new();
            rust_files(root, &c.join("src"), &mut member);
            let prefix = c.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
            for (path, text) in member {
                let inner = format!("src/{}", path.strip_prefix(&format!("{prefix}/src/")).unwrap());
                if inner == "src/lib.rs" {
                    roots.push_str(&text);
                    roots.push('\n');
                    continue;
                }
                assert!(!real.contains_key(&inner), "{inner} is in two crates");
                real.insert(inner.clone(), path);
                files.push((inner, text));
            }
        }
    }
    if let Some((_, lib)) = files.iter_mut().find(|(f, _)| f == "src/lib.rs") {
        lib.push('\n');
        lib.push_str(&roots);
    }
    rust_files(root, &root.join("python/src"), &mut files);
    (files, real)
}

fn crate_graph() -> Graph {
    let root = repository_root();
    let (files, real) = workspace_files(&root);
    let mut graph = scan(&files);
    REAL_PATHS.get_or_init(|| real.clone());
    graph.real = real;
    for f in &graph.unreached {
        eprintln!("note: {f} is reached by no `mod` declaration (not compiled): left out");
    }
    if std::env::var_os("MODULE_GRAPH_DUMP").is_some() {
        dump(&graph);
    }
    graph
}

/// Every edge with all its sites, top level and then the folders' files.
fn dump(g: &Graph) {
    let mut text = String::from("== top level\n");
    for ((a, b), sites) in top_level_edges(g) {
        let _ = writeln!(text, "{a} -> {b}");
        for s in sites {
            let _ = writeln!(text, "    {}", site_text(&s));
        }
    }
    for (folder, edges) in folder_edges(g) {
        let _ = writeln!(text, "== {folder}/");
        for ((a, b), sites) in edges {
            let _ = writeln!(text, "{a} -> {b}");
            for s in sites {
                let _ = writeln!(text, "    {}", site_text(&s));
            }
        }
    }
    println!("{text}");
}

fn layer(module: &str) -> Option<u8> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|(_, l)| *l)
}

// ---------------------------------------------------------------------------------------------------------------
// The checks.

#[test]
fn the_scan_sees_the_crate() {
    let g = crate_graph();
    let edges = top_level_edges(&g);
    for (a, b) in [
        ("engine", "model"),
        ("maneuvers", "engine"),
        ("simulator", "model"),
        ("cli", "simulator"),
    ] {
        assert!(
            edges.contains_key(&(a.to_string(), b.to_string())),
            "the scan misses the edge {a} -> {b}: {:?}",
            edges.keys()
        );
    }
    let folders = folder_edges(&g);
    assert!(
        folders.get("model").is_some_and(|e| !e.is_empty()),
        "the scan sees no edge between model's files"
    );
    assert!(
        g.unbalanced.is_empty(),
        "the tokenizer misread these files (their braces do not balance): {:?}",
        g.unbalanced
    );
}

#[test]
fn every_module_has_a_layer() {
    let g = crate_graph();
    let missing: BTreeSet<&String> = g.node_of.values().filter(|m| layer(m).is_none()).collect();
    assert!(
        missing.is_empty(),
        "give these modules a layer in LAYERS (docs/architecture.md): {missing:?}"
    );
}

#[test]
fn every_module_is_in_its_crate_and_the_crates_follow_the_layers() {
    let g = crate_graph();
    let mut misplaced = BTreeSet::new();
    for (file, module) in &g.node_of {
        let path = g.real.get(file).unwrap_or(file);
        let Some((dir, _)) = CRATES.iter().find(|(_, modules)| modules.contains(&module.as_str())) else {
            misplaced.insert(format!("{module}: in no crate of CRATES"));
            continue;
        };
        if !path.starts_with(&format!("{dir}/")) {
            misplaced.insert(format!("{module} ({path}) belongs in {dir}"));
        }
    }
    assert!(misplaced.is_empty(), "modules out of their crate: {misplaced:?}");
    for pair in CRATES.windows(2) {
        let top = pair[0].1.iter().filter_map(|m| layer(m)).max().unwrap();
        let bottom = pair[1].1.iter().filter_map(|m| layer(m)).min().unwrap();
        assert!(
            top <= bottom,
            "{} (up to layer {top}) is above {} (from layer {bottom})",
            pair[0].0,
            pair[1].0
        );
    }
}

#[test]
fn no_front_end_is_imported_by_the_library() {
    let g = crate_graph();
    let mut offenders = Vec::new();
    let mut known = Vec::new();
    for ((a, b), sites) in top_level_edges(&g) {
        if FRONT_ENDS.contains(&b.as_str()) && !FRONT_ENDS.contains(&a.as_str()) {
            if KNOWN_FRONT_END_IMPORTS.iter().any(|(x, y, _)| *x == a && *y == b) {
                known.push((a.clone(), b.clone()));
                continue;
            }
            let all: Vec<String> = sites.iter().map(site_text).collect();
            offenders.push(format!("{a} -> {b} (front end):\n    {}", all.join("\n    ")));
        }
    }
    assert!(
        offenders.is_empty(),
        "the library imports a front end:\n{}",
        offenders.join("\n")
    );
    for (a, b, why) in KNOWN_FRONT_END_IMPORTS {
        assert!(
            known.iter().any(|(x, y)| x == a && y == b),
            "{a} -> {b} is gone: take it out of KNOWN_FRONT_END_IMPORTS ({why})"
        );
    }
}

#[test]
fn no_edge_points_up_the_layers() {
    let g = crate_graph();
    let mut offenders = Vec::new();
    for ((a, b), sites) in top_level_edges(&g) {
        let (Some(la), Some(lb)) = (layer(&a), layer(&b)) else {
            continue;
        };
        if la < lb {
            let all: Vec<String> = sites.iter().map(site_text).collect();
            offenders.push(format!(
                "{a} (layer {la}) -> {b} (layer {lb}):\n    {}",
                all.join("\n    ")
            ));
        }
    }
    assert!(
        offenders.is_empty(),
        "edges that point up the layers:\n{}",
        offenders.join("\n")
    );
}

#[test]
fn no_module_cycle() {
    let g = crate_graph();
    let mut found = describe_cycles(&top_level_edges(&g), "top-level ");
    for (folder, edges) in folder_edges(&g) {
        let cycles = describe_cycles(&edges, &format!("{folder}/: "));
        let tolerated = KNOWN_CYCLES.iter().any(|(f, _)| *f == folder);
        assert!(
            !tolerated || !cycles.is_empty(),
            "{folder}/ has no cycle any more: take it out of KNOWN_CYCLES"
        );
        if !tolerated {
            found.extend(cycles);
        }
    }
    assert!(
        found.is_empty(),
        "{} module cycle(s):\n{}",
        found.len(),
        found.join("\n")
    );
}

// ---------------------------------------------------------------------------------------------------------------
// The scanner itself, on files in memory.

fn synthetic() -> Graph {
    let files = [
        (
            "src/lib.rs",
            "pub mod a;\npub mod b;\npub mod c;\npub mod d;\npub use d::Exported;\n",
        ),
        (
            "src/a.rs",
            "use crate::{b::X, d::{e::E, f}};\n\
             // crate::c::commented\n\
             /// doc: [`crate::c::Doc`]\n\
             /* block crate::c::Block /* nested */ crate::c::StillBlock */\n\
             const S: &str = \"crate::c::Quoted\";\n\
             const R: &str = r#\"crate::c::Raw\"#;\n\
             fn g() -> char { let _l: &'static str = \"\"; 'c' }\n",
        ),
        (
            "src/b.rs",
            "pub struct X;\npub fn h() { crate::a::g(); out!(\"x\"); }\n",
        ),
        (
            "src/c.rs",
            "pub fn c() {}\n\
             #[cfg(test)]\nmod tests {\n    use crate::a::g;\n    fn t() { if true { crate::b::h() } }\n}\n\
             #[cfg(all(test, feature = \"x\"))]\nuse crate::a::Also;\n\
             #[macro_export]\nmacro_rules! out { ($($t:tt)*) => { $crate::c::c() }; }\n",
        ),
        (
            "src/d/mod.rs",
            "pub mod e;\npub mod f;\npub use f::Exported;\n\
             #[cfg(unix)]\n#[path = \"p_unix.rs\"]\nmod p;\n#[cfg(not(unix))]\n#[path = \"p_other.rs\"]\nmod p;\n",
        ),
        (
            "src/d/e.rs",
            "pub struct E;\nuse super::f::{self, F};\nfn q() { super::p::go() }\n",
        ),
        ("src/d/p_unix.rs", "pub fn go() {}\n"),
        ("src/d/p_other.rs", "pub fn go() {}\n"),
        (
            "src/d/f.rs",
            "pub struct F;\npub struct Exported;\nfn k() { super::e::E; crate::Exported; }\n",
        ),
        ("src/orphan.rs", "use crate::a::g;\n"),
    ];
    let files: Vec<(String, String)> = files.iter().map(|(f, s)| (f.to_string(), s.to_string())).collect();
    scan(&files)
}

#[test]
fn the_scanner_finds_a_cycle_and_ignores_comments_strings_and_tests() {
    let g = synthetic();
    let top = top_level_edges(&g);
    let keys: Vec<(String, String)> = top.keys().cloned().collect();
    let pair = |a: &str, b: &str| (a.to_string(), b.to_string());
    // a -> b (use), b -> a (inline path), a -> d (grouped use), b -> c (an exported macro)
    assert_eq!(
        keys,
        vec![pair("a", "b"), pair("a", "d"), pair("b", "a"), pair("b", "c")],
        "{top:#?}"
    );
    // nothing from comments, strings or the test module; the test-only `use` is left out
    assert!(
        g.sites.iter().all(|s| !s.item.contains("ommented")
            && !s.item.contains("Doc")
            && !s.item.contains("Block")
            && !s.item.contains("Quoted")
            && !s.item.contains("Raw")
            && !s.item.contains("Also")),
        "{:#?}",
        g.sites
    );
    assert!(
        !g.sites.iter().any(|s| s.from == "src/c.rs"),
        "test code made an edge: {:#?}",
        g.sites
    );
    assert_eq!(g.unreached, vec!["src/orphan.rs".to_string()]);
    assert_eq!(cycles(&top), vec![vec!["a".to_string(), "b".to_string()]]);
    let described = describe_cycles(&top, "");
    assert!(
        described[0].contains("a -> b: a.rs:1 uses b::X") && described[0].contains("b -> a: b.rs:2 uses a::g"),
        "{described:?}"
    );

    // inside the folder d: e -> f (super:: in a grouped use), f -> e (super:: inline), `crate::Exported`
    // resolved through two re-exports to f itself (no edge), and e -> both files of the `#[path]` module p
    let folders = folder_edges(&g);
    let d = &folders["d"];
    let dkeys: Vec<(String, String)> = d.keys().cloned().collect();
    let expected = [
        ("d/e.rs", "d/f.rs"),
        ("d/e.rs", "d/p_other.rs"),
        ("d/e.rs", "d/p_unix.rs"),
        ("d/f.rs", "d/e.rs"),
        ("d/mod.rs", "d/f.rs"),
    ];
    assert_eq!(dkeys, expected.map(|(a, b)| pair(a, b)).to_vec(), "{d:#?}");
    assert_eq!(cycles(d), vec![vec!["d/e.rs".to_string(), "d/f.rs".to_string()]]);
    // a's grouped `d::{e::E, f}` reaches the files
    let a_d: Vec<&str> = top[&pair("a", "d")].iter().map(|s| s.to.as_str()).collect();
    assert_eq!(a_d, vec!["src/d/e.rs", "src/d/f.rs"]);
}

#[test]
fn the_cycle_search_sees_a_long_cycle_and_no_false_one() {
    let mut edges = Edges::new();
    for (a, b) in [("p", "q"), ("q", "r"), ("r", "p"), ("r", "s"), ("s", "t")] {
        edges.insert((a.to_string(), b.to_string()), Vec::new());
    }
    assert_eq!(
        cycles(&edges),
        vec![vec!["p".to_string(), "q".to_string(), "r".to_string()]]
    );
    edges.remove(&("r".to_string(), "p".to_string()));
    assert!(cycles(&edges).is_empty());
}
