//! The structure of `src/` has no import circles: in the graph of files
//! (one node per `.rs` file, an edge from a file to every file whose items
//! it names through `crate::`, `super::` or `self::` paths, in `use`
//! declarations, in code and in macro bodies), no file reaches itself.
//!
//! A path in code counts when it starts with `crate`, `super`, `self` or a
//! child module of the file's module (`args::parse`). Paths are resolved to
//! the file that defines the item: a path ends in the
//! deepest module that has a file, and a name that file re-exports
//! (`pub use`) is followed to where it comes from, so a `mod.rs` that only
//! re-exports is no hub of false circles. `mod` declarations are no
//! edges. The library and each binary under `src/bin/` are separate crates.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// One crate: the directory its module paths start from, and its root file.
struct Crate {
    dir: PathBuf,
    root: PathBuf,
}

/// What a file declares: every path it names (absolute module paths, with
/// the item names after them) and its re-exports (name → absolute path).
#[derive(Default)]
struct FileUses {
    paths: Vec<Vec<String>>,
    reexports: BTreeMap<String, Vec<String>>,
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The source with comments, strings and character literals blanked.
fn code_only(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(b.len());
    let mut i = 0;
    let blank = |out: &mut String, s: &[u8]| {
        out.extend(s.iter().map(|&c| if c == b'\n' { '\n' } else { ' ' }));
    };
    while i < b.len() {
        let rest = &b[i..];
        let end = if rest.starts_with(b"//") {
            i + rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len())
        } else if rest.starts_with(b"/*") {
            let mut depth = 0;
            let mut j = i;
            loop {
                if b[j..].starts_with(b"/*") {
                    depth += 1;
                    j += 2;
                } else if b[j..].starts_with(b"*/") {
                    depth -= 1;
                    j += 2;
                    if depth == 0 {
                        break j;
                    }
                } else {
                    j += 1;
                }
            }
        } else if rest.starts_with(b"r\"") || rest.starts_with(b"r#") || rest.starts_with(b"br") {
            let start = i + rest.iter().position(|&c| c == b'r').unwrap() + 1;
            let hashes = b[start..].iter().take_while(|&&c| c == b'#').count();
            if b.get(start + hashes) != Some(&b'"') || (i > 0 && is_ident(b[i - 1])) {
                out.push(b[i] as char);
                i += 1;
                continue;
            }
            let close: Vec<u8> = std::iter::once(b'"').chain(vec![b'#'; hashes]).collect();
            let body = start + hashes + 1;
            body + find(&b[body..], &close).unwrap() + close.len()
        } else if rest[0] == b'"' {
            let mut j = i + 1;
            while b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            j + 1
        } else if rest[0] == b'\'' && char_literal_len(rest) > 0 {
            i + char_literal_len(rest)
        } else {
            out.push(b[i] as char);
            i += 1;
            continue;
        };
        blank(&mut out, &b[i..end]);
        i = end;
    }
    out
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// The length of a character literal at the start of `s`, 0 for a lifetime.
fn char_literal_len(s: &[u8]) -> usize {
    if s.get(1) == Some(&b'\\') {
        return 3 + s[3..].iter().position(|&c| c == b'\'').unwrap() + 1;
    }
    let width = (1..=4.min(s.len() - 1))
        .rev()
        .find_map(|k| std::str::from_utf8(&s[1..1 + k]).ok())
        .and_then(|t| t.chars().next())
        .map_or(1, char::len_utf8);
    if s.get(1 + width) == Some(&b'\'') {
        width + 2
    } else {
        0
    }
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Identifiers, `::` and the punctuation that shapes paths and modules.
fn tokens(code: &str) -> Vec<String> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if is_ident(b[i]) || (b[i] == b'$' && b.get(i + 1).is_some_and(|&c| is_ident(c))) {
            let start = if b[i] == b'$' { i + 1 } else { i };
            let mut j = start;
            while j < b.len() && is_ident(b[j]) {
                j += 1;
            }
            out.push(code[start..j].to_string());
            i = j;
        } else if b[i..].starts_with(b"::") {
            out.push("::".into());
            i += 2;
        } else {
            if b"{};,*()".contains(&b[i]) {
                out.push((b[i] as char).to_string());
            }
            i += 1;
        }
    }
    out
}

/// Expand the use tree at `t[*i..]` (ending before `;`, `,` or `}`) under
/// `prefix` into full paths; each comes with the name it binds.
fn use_tree(
    t: &[String],
    i: &mut usize,
    prefix: Vec<String>,
    out: &mut Vec<(Vec<String>, String)>,
) {
    let mut path = prefix;
    loop {
        match t[*i].as_str() {
            "{" => {
                *i += 1;
                while t[*i] != "}" {
                    use_tree(t, i, path.clone(), out);
                    if t[*i] == "," {
                        *i += 1;
                    }
                }
                *i += 1;
                return;
            }
            "*" => {
                *i += 1;
                out.push((path, "*".into()));
                return;
            }
            "::" => *i += 1,
            name => {
                *i += 1;
                if name == "self" && !path.is_empty() {
                    let bound = path.last().unwrap().clone();
                    out.push((path, bound));
                    return;
                }
                path.push(name.to_string());
                if t[*i] == "as" {
                    let bound = t[*i + 1].clone();
                    *i += 2;
                    out.push((path, bound));
                    return;
                }
                if t[*i] != "::" {
                    let bound = name.to_string();
                    out.push((path, bound));
                    return;
                }
            }
        }
    }
}

/// A path named in module `module` made absolute; None if it is external.
fn absolute(
    module: &[String],
    path: &[String],
    file_of: &impl Fn(&[String]) -> (PathBuf, usize),
) -> Option<Vec<String>> {
    let mut base: Vec<String> = module.to_vec();
    let mut rest = path;
    match path.first()?.as_str() {
        "crate" => {
            base.clear();
            rest = &path[1..];
        }
        "self" => rest = &path[1..],
        "super" => {
            while rest.first().is_some_and(|s| s == "super") {
                base.pop()?;
                rest = &rest[1..];
            }
        }
        first => {
            // A child module of `module` (2018 uniform paths), else external.
            let mut child = module.to_vec();
            child.push(first.to_string());
            let (_, depth) = file_of(&child);
            if depth < child.len() {
                return None;
            }
        }
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

struct Graph {
    edges: BTreeMap<PathBuf, BTreeSet<PathBuf>>,
}

fn graph(src: &Path) -> Graph {
    let mut all = Vec::new();
    rust_files(src, &mut all);
    let bin = src.join("bin");
    let mut crates = vec![Crate {
        dir: src.to_path_buf(),
        root: src.join("lib.rs"),
    }];
    if bin.is_dir() {
        for entry in fs::read_dir(&bin).unwrap() {
            let dir = entry.unwrap().path();
            if dir.join("main.rs").is_file() {
                crates.push(Crate {
                    root: dir.join("main.rs"),
                    dir,
                });
            }
        }
    }
    let mut edges = BTreeMap::new();
    for krate in &crates {
        let files: Vec<&PathBuf> = all
            .iter()
            .filter(|f| f.starts_with(&krate.dir) && (krate.dir != src || !f.starts_with(&bin)))
            .collect();
        // The file of the deepest module of `path` that has one, and how
        // many segments that module takes.
        let file_of = |path: &[String]| -> (PathBuf, usize) {
            let (mut file, mut dir) = (krate.root.clone(), krate.dir.clone());
            for (k, seg) in path.iter().enumerate() {
                let (flat, nested) = (dir.join(format!("{seg}.rs")), dir.join(seg).join("mod.rs"));
                file = if flat.is_file() {
                    flat
                } else if nested.is_file() {
                    nested
                } else {
                    return (file, k);
                };
                dir = dir.join(seg);
            }
            (file, path.len())
        };
        let module_of = |f: &Path| -> Vec<String> {
            let rel = f.strip_prefix(&krate.dir).unwrap();
            let mut m: Vec<String> = rel
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            let last = m.pop().unwrap();
            if f != krate.root && last != "mod.rs" {
                m.push(last.trim_end_matches(".rs").to_string());
            }
            m
        };
        let mut uses: BTreeMap<PathBuf, FileUses> = BTreeMap::new();
        for &f in &files {
            let t = tokens(&code_only(&fs::read_to_string(f).unwrap()));
            let file_module = module_of(f);
            let mut inline: Vec<(String, usize)> = Vec::new();
            let mut depth = 0;
            let mut u = FileUses::default();
            let mut i = 0;
            while i < t.len() {
                let module: Vec<String> = file_module
                    .iter()
                    .cloned()
                    .chain(inline.iter().map(|(n, _)| n.clone()))
                    .collect();
                match t[i].as_str() {
                    "{" => depth += 1,
                    "}" => {
                        depth -= 1;
                        if inline.last().is_some_and(|(_, d)| *d == depth) {
                            inline.pop();
                        }
                    }
                    "mod" if t.get(i + 2).is_some_and(|s| s == "{") => {
                        inline.push((t[i + 1].clone(), depth));
                    }
                    "use" if t.get(i + 1).is_some_and(|s| s != "::" && s != "(") => {
                        let public = i > 0 && (t[i - 1] == "pub" || t[i - 1] == ")");
                        let mut j = i + 1;
                        let mut tree = Vec::new();
                        use_tree(&t, &mut j, Vec::new(), &mut tree);
                        for (path, bound) in tree {
                            let Some(abs) = absolute(&module, &path, &file_of) else {
                                continue;
                            };
                            if public && inline.is_empty() {
                                u.reexports.insert(bound, abs.clone());
                            }
                            u.paths.push(abs);
                        }
                        i = j;
                        continue;
                    }
                    first
                        if t.get(i + 1).is_some_and(|s| s == "::")
                            && (i == 0 || t[i - 1] != "::")
                            && first.bytes().all(is_ident) =>
                    {
                        let mut path = vec![t[i].clone()];
                        let mut j = i + 1;
                        while t.get(j).is_some_and(|s| s == "::")
                            && t.get(j + 1).is_some_and(|s| s.bytes().all(is_ident))
                        {
                            path.push(t[j + 1].clone());
                            j += 2;
                        }
                        if let Some(abs) = absolute(&module, &path, &file_of) {
                            u.paths.push(abs);
                        }
                        i = j;
                        continue;
                    }
                    _ => {}
                }
                i += 1;
            }
            uses.insert(f.clone(), u);
        }
        // The file defining the item `path` names, through re-exports.
        let target = |path: &[String]| -> PathBuf {
            let mut path = path.to_vec();
            for _ in 0..16 {
                let (file, depth) = file_of(&path);
                let Some(item) = path.get(depth) else {
                    return file;
                };
                match uses.get(&file).and_then(|u| u.reexports.get(item)) {
                    Some(from) if *from != path[..=depth] => {
                        let mut next = from.clone();
                        next.extend(path[depth + 1..].iter().cloned());
                        path = next;
                    }
                    _ => return file,
                }
            }
            panic!("re-export loop at {path:?}")
        };
        for (f, u) in &uses {
            let to: BTreeSet<PathBuf> = u
                .paths
                .iter()
                .map(|p| target(p))
                .filter(|t| t != f)
                .collect();
            edges.insert(f.clone(), to);
        }
    }
    Graph { edges }
}

/// A circle of the graph, if there is one: the files in order, the first
/// repeated at the end.
fn find_circle(edges: &BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Option<Vec<PathBuf>> {
    fn visit(
        f: &PathBuf,
        edges: &BTreeMap<PathBuf, BTreeSet<PathBuf>>,
        stack: &mut Vec<PathBuf>,
        done: &mut BTreeSet<PathBuf>,
    ) -> Option<Vec<PathBuf>> {
        if let Some(at) = stack.iter().position(|s| s == f) {
            let mut circle = stack[at..].to_vec();
            circle.push(f.clone());
            return Some(circle);
        }
        if !done.insert(f.clone()) {
            return None;
        }
        stack.push(f.clone());
        for next in edges.get(f).into_iter().flatten() {
            if let Some(c) = visit(next, edges, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        None
    }
    let mut done = BTreeSet::new();
    edges
        .keys()
        .find_map(|f| visit(f, edges, &mut Vec::new(), &mut done))
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn src_has_no_import_circles() {
    let mut g = graph(&src());
    let mut circles = Vec::new();
    while let Some(circle) = find_circle(&g.edges) {
        let names: Vec<String> = circle
            .iter()
            .map(|p| p.strip_prefix(src()).unwrap().display().to_string())
            .collect();
        circles.push(names.join(" -> "));
        // Cut the circle's last edge and look for more.
        let (from, to) = (&circle[circle.len() - 2], &circle[circle.len() - 1]);
        g.edges.get_mut(from).unwrap().remove(to);
    }
    assert!(
        circles.is_empty(),
        "import circles in src/:\n{}",
        circles.join("\n")
    );
}

#[test]
fn the_graph_sees_the_imports() {
    let g = graph(&src());
    let edge = |from: &str, to: &str| g.edges[&src().join(from)].contains(&src().join(to));
    // `use` trees, inline paths, macro bodies and re-exports.
    assert!(edge("fmi/instance.rs", "fmi/state.rs"));
    assert!(edge("fmi/fmi2/common.rs", "fmi/exports.rs"));
    assert!(edge("fmi/exports.rs", "fmi/fmu_state.rs"));
    assert!(edge("fmi/fmi2/types.rs", "fmi/logging.rs"));
    assert!(edge("bin/pcr/main.rs", "bin/pcr/args.rs"));
    assert!(edge("bin/pcr/main.rs", "bin/pcr/rigid.rs"));
    // A re-exporting `mod.rs` is passed through, `mod` declarations are no edges.
    assert!(!edge("lib.rs", "fmi/mod.rs"));
}

#[test]
fn a_circle_is_found() {
    let p = |s: &str| PathBuf::from(s);
    let mut edges = BTreeMap::new();
    edges.insert(p("a"), BTreeSet::from([p("b")]));
    edges.insert(p("b"), BTreeSet::from([p("c")]));
    edges.insert(p("c"), BTreeSet::from([p("a")]));
    assert_eq!(
        find_circle(&edges),
        Some(vec![p("a"), p("b"), p("c"), p("a")])
    );
    edges.insert(p("c"), BTreeSet::new());
    assert_eq!(find_circle(&edges), None);
}
