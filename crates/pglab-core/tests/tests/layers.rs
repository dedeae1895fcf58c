//! The core and the binding have no import cycle among their modules: each module's
//! `crate::m` references (comments left out) are the edges, and a cycle is a strongly
//! connected set of two or more modules (Tarjan's algorithm). The core's modules also keep
//! the layering the README draws: a module may use only modules of its own layer or below.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Every file of the crate at `src` but `lib.rs` and `main.rs`: its module path (`world`,
/// `world::code`; a `mod.rs` is its directory's module) and its code without comments (doc
/// links among them are not uses), and without its unit tests (at its end) unless `tests`.
fn sources(src: &Path, tests: bool) -> Vec<(Vec<String>, String)> {
    let mut out = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = path.strip_prefix(src).unwrap().with_extension("");
            let mut parts: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_str().unwrap().to_string())
                .collect();
            if parts.last().map(String::as_str) == Some("mod") {
                parts.pop();
            }
            if parts == ["lib"] || parts == ["main"] {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let text = if tests {
                text.as_str()
            } else {
                // A file's unit tests are not its uses: their `super` is the file.
                text.split("#[cfg(test)]").next().unwrap_or("")
            };
            let text: String = text
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            out.push((parts, text));
        }
    }
    out
}

/// Each top-level module of the crate at `src` (a file `m.rs`, with `m/*.rs` folded in) and
/// the other modules its code names as `crate::m`.
fn edges(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut code: BTreeMap<String, String> = BTreeMap::new();
    for (parts, text) in sources(src, true) {
        code.entry(parts[0].clone()).or_default().push_str(&text);
    }
    let names: BTreeSet<String> = code.keys().cloned().collect();
    code.iter()
        .map(|(m, text)| {
            let mut uses = BTreeSet::new();
            for (i, _) in text.match_indices("crate::") {
                let rest = &text[i + "crate::".len()..];
                let rest = rest.trim_start_matches('{').trim_start();
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if names.contains(&name) && name != *m {
                    uses.insert(name);
                }
            }
            // `use crate::{a::x, b::y}`: every module named at the head of a path inside.
            for (i, _) in text.match_indices("use crate::{") {
                let group = &text[i..];
                let group = &group[..group.find(';').unwrap_or(group.len())];
                for part in group["use crate::{".len()..].split([',', '{', '}']) {
                    let name = part.trim().split("::").next().unwrap_or("").trim();
                    if names.contains(name) && name != m {
                        uses.insert(name.to_string());
                    }
                }
            }
            (m.clone(), uses)
        })
        .collect()
}

/// Every module of the crate at `src` down to its files (`world`, `world::code`; a `mod.rs`
/// is its directory's module) and the other modules its code names: `crate::a::b` is the
/// longest module path it starts with, `super::x` the sibling `x` (or the parent).
fn file_edges(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let files: Vec<(String, String)> = sources(src, false)
        .into_iter()
        .map(|(parts, text)| (parts.join("::"), text))
        .collect();
    let names: BTreeSet<String> = files.iter().map(|(m, _)| m.clone()).collect();
    let path_at = |text: &str| -> Vec<String> {
        let mut segs = Vec::new();
        let mut rest = text;
        loop {
            let seg: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if seg.is_empty() {
                break;
            }
            rest = &rest[seg.len()..];
            segs.push(seg);
            match rest.strip_prefix("::") {
                Some(r) => rest = r,
                None => break,
            }
        }
        segs
    };
    let longest = |segs: &[String]| {
        (1..=segs.len())
            .rev()
            .map(|n| segs[..n].join("::"))
            .find(|m| names.contains(m))
    };
    files
        .iter()
        .map(|(m, text)| {
            let parent: Vec<String> = m.split("::").map(String::from).collect();
            let parent = &parent[..parent.len() - 1];
            let mut uses = BTreeSet::new();
            for (i, _) in text.match_indices("crate::") {
                if let Some(u) = longest(&path_at(&text[i + "crate::".len()..])) {
                    uses.insert(u);
                }
            }
            for (i, _) in text.match_indices("super::") {
                let mut segs = parent.to_vec();
                segs.extend(path_at(&text[i + "super::".len()..]));
                if let Some(u) = longest(&segs) {
                    uses.insert(u);
                }
            }
            uses.remove(m);
            (m.clone(), uses)
        })
        .collect()
}

/// The strongly connected sets of two or more modules.
fn cycles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct Walk<'a> {
        edges: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(w: &mut Walk<'a>, v: &'a str) {
        let i = w.index.len();
        w.index.insert(v, i);
        w.low.insert(v, i);
        w.stack.push(v);
        for u in &w.edges[v] {
            let u = u.as_str();
            if !w.index.contains_key(u) {
                visit(w, u);
                let l = w.low[u].min(w.low[v]);
                w.low.insert(v, l);
            } else if w.stack.contains(&u) {
                let l = w.index[u].min(w.low[v]);
                w.low.insert(v, l);
            }
        }
        if w.low[v] == w.index[v] {
            let mut set = Vec::new();
            loop {
                let u = w.stack.pop().unwrap();
                set.push(u.to_string());
                if u == v {
                    break;
                }
            }
            if set.len() > 1 {
                set.sort();
                w.out.push(set);
            }
        }
    }
    let mut w = Walk {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !w.index.contains_key(v.as_str()) {
            visit(&mut w, v);
        }
    }
    w.out
}

fn crate_src(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
        .join("src")
}

#[test]
fn the_cycle_finder_finds_a_planted_cycle() {
    let mut e: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d"), ("d", "e")] {
        e.entry(a.into()).or_default().insert(b.into());
        e.entry(b.into()).or_default();
    }
    assert_eq!(
        cycles(&e),
        vec![vec!["a".to_string(), "b".into(), "c".into()]]
    );
}

#[test]
fn the_core_and_the_binding_have_no_import_cycle() {
    for name in ["pglab-core", "pglab-wasm", "pglab-cli"] {
        let e = edges(&crate_src(name));
        assert!(e.len() >= 4, "{name}: only {} modules found", e.len());
        assert_eq!(
            cycles(&e),
            Vec::<Vec<String>>::new(),
            "{name}: import cycles"
        );
    }
}

#[test]
fn no_file_of_the_core_or_the_binding_is_in_an_import_cycle() {
    for name in ["pglab-core", "pglab-wasm", "pglab-cli"] {
        let e = file_edges(&crate_src(name));
        assert!(e.len() >= 4, "{name}: only {} modules found", e.len());
        assert_eq!(
            cycles(&e),
            Vec::<Vec<String>>::new(),
            "{name}: import cycles among files"
        );
    }
    // The directories' files are seen, and their uses: the timeline is a part of the run.
    let core = file_edges(&crate_src("pglab-core"));
    assert!(
        core["simulation::timeline"].contains("settings"),
        "{core:?}"
    );
    assert!(
        core["simulation"].contains("simulation::recipe"),
        "{core:?}"
    );
}

/// The core's layers, lowest first: a module uses only its own layer's modules and below.
const LAYERS: [&[&str]; 8] = [
    &["error", "text", "rng", "linalg", "history"],
    &["world"],
    &["policy"],
    &["exact"],
    &["estimators"],
    &["settings"],
    &["simulation"],
    &["instruments"],
];

#[test]
fn the_core_keeps_its_layers() {
    let e = edges(&crate_src("pglab-core"));
    let layer = |m: &str| LAYERS.iter().position(|l| l.contains(&m));
    for (m, uses) in &e {
        let lm = layer(m).unwrap_or_else(|| panic!("module {m} is in no layer of LAYERS"));
        for u in uses {
            let lu = layer(u).unwrap_or_else(|| panic!("module {u} is in no layer"));
            assert!(lu <= lm, "{m} (layer {lm}) uses {u} (layer {lu}), above it");
        }
    }
}
