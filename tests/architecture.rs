//! The layering of src/ as docs/architecture.md writes it: each module imports only the
//! modules below it (which also rules out every cycle). Read from the `crate::` paths of
//! the library's code; a module's unit tests (from its `#[cfg(test)]` line on, and the
//! `*_tests.rs` files) may reach higher, to drive it through the layers above.

use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

/// The crate root's own items (`crate::Error`, `crate::Result`), beneath every layer.
const ROOT_ITEMS: [&str; 2] = ["Error", "Result"];

/// The layers, lowest first, from the line of docs/architecture.md that begins
/// "Layers, lowest first:" (names between backticks, in order).
fn layers() -> Vec<String> {
    let doc = fs::read_to_string("docs/architecture.md").expect("docs/architecture.md");
    let line = doc
        .lines()
        .find(|l| l.starts_with("Layers, lowest first:"))
        .expect("docs/architecture.md states the layers");
    line.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// Every `crate::<name>` a line of code names (comments and doc comments skipped).
fn crate_paths(line: &str) -> Vec<String> {
    let code = line.trim_start();
    if code.starts_with("//") {
        return Vec::new();
    }
    let code = code.split("//").next().unwrap_or("");
    let mut out = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        let rest = &code[at + "crate::".len()..];
        let rest = rest.strip_prefix('{').unwrap_or(rest);
        // `crate::{Error, Result}` and `crate::{mesh::X, ...}`: each name of the group.
        let group: Vec<&str> = if code[at + "crate::".len()..].starts_with('{') {
            rest.split('}').next().unwrap_or("").split(',').collect()
        } else {
            vec![rest]
        };
        for item in group {
            let name: String = item
                .trim()
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.push(name);
            }
        }
    }
    out
}

/// The library's code in `path` (up to its first `#[cfg(test)]`), or nothing for a
/// test file.
fn library_lines(path: &Path) -> Vec<String> {
    if path.to_string_lossy().ends_with("_tests.rs") {
        return Vec::new();
    }
    let text = fs::read_to_string(path).expect("a source file");
    text.lines()
        .take_while(|l| l.trim() != "#[cfg(test)]")
        .map(str::to_owned)
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in fs::read_dir(dir).expect("a source folder") {
        let path = entry.expect("an entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module a file of src/ belongs to: its folder, or its own name for a file at the
/// top (`lib` for the crate root, which re-exports everything).
fn module_of(path: &Path) -> String {
    let inside = path.strip_prefix("src").expect("under src");
    let first = inside.components().next().expect("a component");
    let name = first.as_os_str().to_string_lossy();
    name.trim_end_matches(".rs").to_owned()
}

#[test]
fn every_import_runs_down_the_layers_of_docs_architecture() {
    let layers = layers();
    assert!(
        layers.len() >= 8,
        "the layers line names too few: {layers:?}"
    );
    let rank = |m: &str| layers.iter().position(|l| l == m);
    let mut files = Vec::new();
    rust_files(Path::new("src"), &mut files);
    files.sort();
    let mut modules = BTreeSet::new();
    let mut wrong = Vec::new();
    for file in &files {
        let module = module_of(file);
        if module == "lib" {
            continue;
        }
        modules.insert(module.clone());
        let Some(own) = rank(&module) else {
            wrong.push(format!(
                "{}: module `{module}` is in no layer",
                file.display()
            ));
            continue;
        };
        for (n, line) in library_lines(file).iter().enumerate() {
            for name in crate_paths(line) {
                if name == module || ROOT_ITEMS.contains(&name.as_str()) {
                    continue;
                }
                match rank(&name) {
                    Some(r) if r < own => {}
                    Some(_) => wrong.push(format!(
                        "{}:{}: `{module}` imports `{name}`, which is not below it",
                        file.display(),
                        n + 1
                    )),
                    None => wrong.push(format!(
                        "{}:{}: `crate::{name}` is no layer",
                        file.display(),
                        n + 1
                    )),
                }
            }
        }
    }
    for layer in &layers {
        assert!(
            modules.contains(layer),
            "docs/architecture.md names `{layer}`, which src/ lacks"
        );
    }
    assert!(
        wrong.is_empty(),
        "imports against the layers:\n{}",
        wrong.join("\n")
    );
}

/// The checker itself: an upward import is seen, whatever its form.
#[test]
fn the_path_reader_sees_every_form_of_import() {
    assert_eq!(crate_paths("use crate::mesh::{Mesh, VertexId};"), ["mesh"]);
    assert_eq!(
        crate_paths("use crate::{Error, Result};"),
        ["Error", "Result"]
    );
    assert_eq!(
        crate_paths("    let r = crate::sim::Simulation::new(x);"),
        ["sim"]
    );
    assert_eq!(
        crate_paths("/// see [`crate::sim::Simulation`]"),
        Vec::<String>::new()
    );
    assert_eq!(
        crate_paths("use crate::{cut::CutOptions, mesh::Mesh};"),
        ["cut", "mesh"]
    );
}

/// Inside each module's folder, the files' `super::<file>` paths run one way too: no two
/// files (nor a longer ring of them) import each other. The module's own `mod.rs` is
/// left out: it declares its files, and they use what it defines.
#[test]
fn the_files_inside_each_module_import_each_other_one_way() {
    let mut folders: Vec<std::path::PathBuf> = fs::read_dir("src")
        .expect("src")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.is_dir())
        .collect();
    folders.sort();
    let mut rings = Vec::new();
    for folder in folders {
        let mut files = Vec::new();
        rust_files(&folder, &mut files);
        let stems: Vec<String> = files
            .iter()
            .filter(|f| f.parent() == Some(folder.as_path()))
            .map(|f| {
                f.file_stem()
                    .expect("a name")
                    .to_string_lossy()
                    .into_owned()
            })
            .filter(|s| s != "mod")
            .collect();
        let uses = |stem: &str| -> BTreeSet<String> {
            let file = folder.join(format!("{stem}.rs"));
            let mut out = BTreeSet::new();
            for line in library_lines(&file) {
                let code = line.trim_start();
                if code.starts_with("//") {
                    continue;
                }
                for (at, _) in code.match_indices("super::") {
                    let name: String = code[at + "super::".len()..]
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if name != stem && stems.contains(&name) {
                        out.insert(name);
                    }
                }
            }
            out
        };
        let graph: Vec<(String, BTreeSet<String>)> =
            stems.iter().map(|s| (s.clone(), uses(s))).collect();
        // Depth-first search for a ring.
        fn visit(
            node: &str,
            graph: &[(String, BTreeSet<String>)],
            path: &mut Vec<String>,
            done: &mut BTreeSet<String>,
            rings: &mut Vec<String>,
        ) {
            if let Some(at) = path.iter().position(|p| p == node) {
                rings.push(format!("{} -> {node}", path[at..].join(" -> ")));
                return;
            }
            if done.contains(node) {
                return;
            }
            path.push(node.to_owned());
            if let Some((_, next)) = graph.iter().find(|(n, _)| n == node) {
                for m in next {
                    visit(m, graph, path, done, rings);
                }
            }
            path.pop();
            done.insert(node.to_owned());
        }
        let mut done = BTreeSet::new();
        for (node, _) in &graph {
            let mut path = Vec::new();
            let mut found = Vec::new();
            visit(node, &graph, &mut path, &mut done, &mut found);
            rings.extend(
                found
                    .into_iter()
                    .map(|r| format!("{}: {r}", folder.display())),
            );
        }
    }
    assert!(
        rings.is_empty(),
        "files importing each other:\n{}",
        rings.join("\n")
    );
}
