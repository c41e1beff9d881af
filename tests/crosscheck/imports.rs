//! The workspace's modules import one way: in every crate, the graph of
//! which module uses an item of which has no circle. A name reached through
//! a re-export (`pub use definition::Problem` in `problem/mod.rs`) counts
//! as a use of the module defining it, so a facade that only re-exports
//! its children is no part of a circle; a parent that defines an item its
//! children use and also calls into them is.
//!
//! Read with `syn`, as the compiler reads the files: `mod` items (inline
//! or in their files), `use` trees and every path that starts with
//! `crate`, `super` or `self`, in code and in macro arguments alike.
//! `#[cfg(test)]` modules are left out: a unit test's `use super::*` is not
//! a dependency of the module it tests. What a macro expands to is not
//! read either: the kernel's generated `variants` implement
//! `variant::CurveVariant` over `curve`'s buffers, which `variants`'
//! generated `MAX_DEGREE` sizes, a loop the generator closes by design.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use proc_macro2::{TokenStream, TokenTree};
use quote::ToTokens;

/// A module's path in its crate (empty for the crate root).
type ModPath = Vec<String>;

/// What one module holds: the names it defines, its child modules, and its
/// `use` paths with the name each binds.
#[derive(Default)]
struct Module {
    defines: BTreeSet<String>,
    children: BTreeSet<String>,
    uses: Vec<Use>,
    /// Paths written in its items (not in `use`), as segments.
    paths: Vec<Vec<String>>,
}

struct Use {
    /// The path as written (`super::rows::Assembler`, `crate::cone::*`).
    path: Vec<String>,
    /// The name it binds here (the last segment, or its `as` rename).
    binds: String,
}

/// Every module of the crate rooted at `root`.
fn read_crate(root: &Path) -> BTreeMap<ModPath, Module> {
    let mut modules = BTreeMap::new();
    let file = parse(root);
    let dir = root.parent().map(Path::to_path_buf).unwrap_or_default();
    read_items(&file.items, Vec::new(), &dir, &mut modules);
    modules
}

fn parse(path: &Path) -> syn::File {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    syn::parse_file(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn is_test_only(attrs: &[syn::Attribute]) -> bool {
    attrs
        .iter()
        .any(|a| a.path().is_ident("cfg") && a.meta.to_token_stream().to_string().contains("test"))
}

/// The items of module `path`, whose child files live in `dir`.
fn read_items(
    items: &[syn::Item],
    path: ModPath,
    dir: &Path,
    modules: &mut BTreeMap<ModPath, Module>,
) {
    let mut module = Module::default();
    for item in items {
        let name = match item {
            syn::Item::Mod(m) => {
                if is_test_only(&m.attrs) {
                    continue;
                }
                let name = m.ident.to_string();
                module.children.insert(name.clone());
                let mut child = path.clone();
                child.push(name.clone());
                let child_dir = dir.join(&name);
                match &m.content {
                    Some((_, inner)) => read_items(inner, child, &child_dir, modules),
                    None => {
                        let file = [dir.join(format!("{name}.rs")), child_dir.join("mod.rs")]
                            .into_iter()
                            .find(|f| f.is_file())
                            .unwrap_or_else(|| panic!("module {name} in {}", dir.display()));
                        read_items(&parse(&file).items, child, &child_dir, modules);
                    }
                }
                continue;
            }
            syn::Item::Use(u) => {
                flatten(&u.tree, Vec::new(), &mut module.uses);
                continue;
            }
            syn::Item::Fn(f) => Some(&f.sig.ident),
            syn::Item::Struct(s) => Some(&s.ident),
            syn::Item::Enum(e) => Some(&e.ident),
            syn::Item::Trait(t) => Some(&t.ident),
            syn::Item::Type(t) => Some(&t.ident),
            syn::Item::Const(c) => Some(&c.ident),
            syn::Item::Static(s) => Some(&s.ident),
            syn::Item::Union(u) => Some(&u.ident),
            syn::Item::Macro(m) => m.ident.as_ref(),
            _ => None,
        };
        if let Some(name) = name {
            module.defines.insert(name.to_string());
        }
        scan_paths(item.to_token_stream(), &mut module.paths);
    }
    modules.insert(path, module);
}

/// A `use` tree as flat paths.
fn flatten(tree: &syn::UseTree, prefix: Vec<String>, out: &mut Vec<Use>) {
    let with = |s: String| {
        let mut p = prefix.clone();
        p.push(s);
        p
    };
    match tree {
        syn::UseTree::Path(p) => flatten(&p.tree, with(p.ident.to_string()), out),
        syn::UseTree::Name(n) => {
            let name = n.ident.to_string();
            let (path, binds) = if name == "self" {
                let binds = prefix.last().cloned().unwrap_or_default();
                (prefix.clone(), binds)
            } else {
                (with(name.clone()), name)
            };
            out.push(Use { path, binds });
        }
        syn::UseTree::Rename(r) => out.push(Use {
            path: with(r.ident.to_string()),
            binds: r.rename.to_string(),
        }),
        syn::UseTree::Glob(_) => out.push(Use {
            path: with("*".to_string()),
            binds: "*".to_string(),
        }),
        syn::UseTree::Group(g) => {
            for t in &g.items {
                flatten(t, prefix.clone(), out);
            }
        }
    }
}

/// Every `crate::..`, `super::..` and `self::..` path in `tokens`.
fn scan_paths(tokens: TokenStream, out: &mut Vec<Vec<String>>) {
    let tokens: Vec<TokenTree> = tokens.into_iter().collect();
    let mut i = 0;
    while i < tokens.len() {
        if let TokenTree::Group(g) = &tokens[i] {
            scan_paths(g.stream(), out);
            i += 1;
            continue;
        }
        let starts = matches!(&tokens[i], TokenTree::Ident(id)
            if id == "crate" || id == "super" || id == "self");
        let preceded_by_colons =
            i > 0 && matches!(&tokens[i - 1], TokenTree::Punct(p) if p.as_char() == ':');
        if !starts || preceded_by_colons {
            i += 1;
            continue;
        }
        let mut path = Vec::new();
        let mut j = i;
        while let Some(TokenTree::Ident(id)) = tokens.get(j) {
            path.push(id.to_string());
            let colons = matches!(tokens.get(j + 1), Some(TokenTree::Punct(p)) if p.as_char() == ':')
                && matches!(tokens.get(j + 2), Some(TokenTree::Punct(p)) if p.as_char() == ':');
            if !colons {
                break;
            }
            j += 3;
        }
        if path.len() > 1 {
            out.push(path);
        }
        i = j + 1;
    }
}

/// Where `path`, written in module `at`, starts: its base module and the
/// segments after it; `None` for another crate's path.
fn anchor(
    modules: &BTreeMap<ModPath, Module>,
    at: &ModPath,
    path: &[String],
) -> Option<(ModPath, Vec<String>)> {
    let (first, rest) = path.split_first()?;
    match first.as_str() {
        "crate" => Some((Vec::new(), rest.to_vec())),
        "self" => Some((at.clone(), rest.to_vec())),
        "super" => {
            let mut base = at.clone();
            base.pop();
            let mut rest = rest;
            while rest.first().is_some_and(|s| s == "super") {
                base.pop();
                rest = &rest[1..];
            }
            Some((base, rest.to_vec()))
        }
        // A child module named by a `use child::..` of its parent.
        _ if modules.get(at).is_some_and(|m| m.children.contains(first)) => {
            Some((at.clone(), path.to_vec()))
        }
        _ => None,
    }
}

/// The module that defines the item `segments` names from `base`, through
/// child modules and re-exports.
fn resolve(
    modules: &BTreeMap<ModPath, Module>,
    base: ModPath,
    segments: &[String],
    depth: usize,
) -> ModPath {
    let mut current = base;
    for (k, segment) in segments.iter().enumerate() {
        let Some(module) = modules.get(&current) else {
            return current;
        };
        if module.children.contains(segment) {
            current.push(segment.clone());
            continue;
        }
        if segment == "*" || module.defines.contains(segment) || depth > 16 {
            return current;
        }
        // An import (a re-export, or a private `use` its descendants see):
        // follow it to where the name is defined.
        for u in &module.uses {
            let Some((b, rest)) = anchor(modules, &current, &u.path) else {
                continue;
            };
            if u.binds == *segment {
                return resolve(modules, b, &rest, depth + 1);
            }
            if u.binds == "*" {
                let glob = resolve(modules, b, &rest[..rest.len() - 1], depth + 1);
                let defined = modules
                    .get(&glob)
                    .is_some_and(|m| m.defines.contains(segment) || m.children.contains(segment));
                if defined {
                    let mut tail = vec![segment.clone()];
                    tail.extend_from_slice(&segments[k + 1..]);
                    return resolve(modules, glob, &tail, depth + 1);
                }
            }
        }
        return current;
    }
    current
}

/// Module `from` uses module `to`, and the path that says so.
type Edges = BTreeMap<ModPath, BTreeMap<ModPath, String>>;

fn edges(modules: &BTreeMap<ModPath, Module>) -> Edges {
    let mut edges = Edges::new();
    for (at, module) in modules {
        let written = module
            .uses
            .iter()
            .map(|u| u.path.clone())
            .chain(module.paths.iter().cloned());
        for path in written {
            let Some((base, rest)) = anchor(modules, at, &path) else {
                continue;
            };
            let target = resolve(modules, base, &rest, 0);
            if target != *at {
                edges
                    .entry(at.clone())
                    .or_default()
                    .entry(target)
                    .or_insert_with(|| path.join("::"));
            }
        }
    }
    edges
}

/// The circles of the graph: its strongly connected components of more
/// than one module (Tarjan's algorithm).
fn circles(modules: &BTreeMap<ModPath, Module>, edges: &Edges) -> Vec<Vec<ModPath>> {
    struct State<'a> {
        edges: &'a Edges,
        index: BTreeMap<ModPath, usize>,
        low: BTreeMap<ModPath, usize>,
        stack: Vec<ModPath>,
        found: Vec<Vec<ModPath>>,
    }
    fn visit(s: &mut State<'_>, v: &ModPath) {
        let n = s.index.len();
        s.index.insert(v.clone(), n);
        s.low.insert(v.clone(), n);
        s.stack.push(v.clone());
        let next: Vec<ModPath> = s
            .edges
            .get(v)
            .map(|e| e.keys().cloned().collect())
            .unwrap_or_default();
        for w in next {
            if !s.index.contains_key(&w) {
                visit(s, &w);
                let low = s.low[v].min(s.low[&w]);
                s.low.insert(v.clone(), low);
            } else if s.stack.contains(&w) {
                let low = s.low[v].min(s.index[&w]);
                s.low.insert(v.clone(), low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                let done = w == *v;
                component.push(w);
                if done {
                    break;
                }
            }
            if component.len() > 1 {
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        found: Vec::new(),
    };
    for m in modules.keys() {
        if !s.index.contains_key(m) {
            visit(&mut s, m);
        }
    }
    s.found
}

/// The roots of every crate in the workspace (libraries and binaries).
fn crate_roots(workspace: &Path) -> Vec<PathBuf> {
    let mut roots = Vec::new();
    let mut dirs = vec![workspace.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = entry.file_name().to_string_lossy().into_owned();
            if path.is_dir() && !name.starts_with('.') && name != "target" {
                dirs.push(path);
            } else if name == "Cargo.toml" && dir != workspace {
                for root in ["src/lib.rs", "src/main.rs", "support/lib.rs"] {
                    if dir.join(root).is_file() {
                        roots.push(dir.join(root));
                    }
                }
            }
        }
    }
    roots.sort();
    roots
}

fn name(m: &ModPath) -> String {
    if m.is_empty() {
        "crate".to_string()
    } else {
        m.join("::")
    }
}

#[test]
fn no_crate_has_a_circle_of_imports() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let roots = crate_roots(&workspace);
    assert!(roots.len() >= 10, "found only {roots:?}");
    let mut report = String::new();
    for root in &roots {
        let modules = read_crate(root);
        let edges = edges(&modules);
        for circle in circles(&modules, &edges) {
            let rel = root.strip_prefix(&workspace).unwrap_or(root);
            report += &format!("{}: a circle of {} modules\n", rel.display(), circle.len());
            for m in &circle {
                for (to, why) in edges.get(m).into_iter().flatten() {
                    if circle.contains(to) {
                        report += &format!("  {} -> {} ({why})\n", name(m), name(to));
                    }
                }
            }
        }
    }
    assert!(report.is_empty(), "{report}");
}

#[test]
fn a_circle_is_found_and_a_facade_is_not_one() {
    let dir = tempfile::tempdir().unwrap();
    let write = |path: &str, text: &str| {
        let p = dir.path().join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    };
    // `a` only re-exports its children: `b` using `super::C` uses `c`.
    write("lib.rs", "mod a;\npub use a::*;\n");
    write("a/mod.rs", "mod b;\nmod c;\npub use b::B;\npub use c::C;\n");
    write("a/b.rs", "use super::C;\npub struct B(C);\n");
    write("a/c.rs", "pub struct C;\n");
    let modules = read_crate(&dir.path().join("lib.rs"));
    let e = edges(&modules);
    assert!(circles(&modules, &e).is_empty());
    let b = vec!["a".to_string(), "b".to_string()];
    let c = vec!["a".to_string(), "c".to_string()];
    assert!(e[&b].contains_key(&c));
    // Now `c` calls into `b` as `b` uses `c`: a circle.
    write("a/c.rs", "pub struct C;\nfn f() { crate::a::b::g(); }\n");
    write("a/b.rs", "use super::C;\npub struct B(C);\npub fn g() {}\n");
    let modules = read_crate(&dir.path().join("lib.rs"));
    let found = circles(&modules, &edges(&modules));
    assert_eq!(found.len(), 1);
    assert_eq!(found[0].len(), 2);
}
