//! The crate's layering, checked: every module imports only from the lines above its own in
//! [`LAYERS`], as the crate documentation says.

use std::path::Path;

/// The modules from the ground up; one line's modules do not import each other.
const LAYERS: &[&[&str]] = &[
    &["error", "pixel", "bands", "budget"],
    &["geometry"],
    &["grid"],
    &["display", "damage", "permutations"],
    &["schedule", "plan", "variant"],
    &["tiles"],
    &["target"],
    &["present"],
    &["resolve"],
    &["report", "raster"],
    &["settings"],
    &["paint"],
    &["compositor"],
    &["testing", "kittest", "window"],
];

/// The line of module `name` in [`LAYERS`].
fn line_of(name: &str) -> Option<usize> {
    LAYERS.iter().position(|line| line.contains(&name))
}

/// `source` without comments and without its `#[cfg(test)]` test module.
fn code_of(source: &str) -> String {
    let code = source
        .split("#[cfg(test)]\nmod tests")
        .next()
        .unwrap_or(source);
    code.lines()
        .map(|line| line.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The leading identifier of `text`.
fn ident(text: &str) -> &str {
    let text = text.trim_start();
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// The first path segment of each path that `tree` starts with: `a::b` gives `a`; a group
/// `{a::b, c::{d, e}}`, across lines and nested, gives `a` and `c`.
fn first_segments(tree: &str) -> Vec<&str> {
    let tree = tree.trim_start();
    let Some(group) = tree.strip_prefix('{') else {
        return vec![ident(tree)];
    };
    let (mut depth, mut start, mut out) = (0usize, 0usize, Vec::new());
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                out.push(ident(&group[start..i]));
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(ident(&group[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// The names the crate root re-exports, and the module each comes from.
fn root_names(lib: &str) -> Vec<(String, String)> {
    let code = code_of(lib);
    let mut out = Vec::new();
    for statement in code.split(';') {
        let Some(rest) = statement.trim().strip_prefix("pub use ") else {
            continue;
        };
        let rest = rest.trim_start_matches("crate::");
        let Some((module, names)) = rest.split_once("::") else {
            continue;
        };
        let names = names.rsplit("::").next().unwrap_or(names);
        for name in names.trim_matches(|c| c == '{' || c == '}').split(',') {
            out.push((name.trim().to_string(), module.trim().to_string()));
        }
    }
    out
}

/// The crate modules that `source` names, through `crate::` anywhere in its code or through
/// a `super::` chain that leaves its top module (`depth` is how deep the file's module is:
/// 1 for `src/a.rs` or `src/a/mod.rs`, 2 for `src/a/b.rs`). Comments and the test module
/// are left out.
fn imports(source: &str, depth: usize, roots: &[(String, String)]) -> Vec<String> {
    let code = code_of(source);
    let mut trees: Vec<&str> = code
        .match_indices("crate::")
        .map(|(k, _)| &code[k + "crate::".len()..])
        .collect();
    let mut at = 0;
    while let Some(k) = code[at..].find("super::") {
        let start = at + k;
        let mut rest = &code[start..];
        let mut supers = 0;
        while let Some(after) = rest.strip_prefix("super::") {
            supers += 1;
            rest = after.trim_start();
        }
        if supers >= depth {
            trees.push(rest);
        }
        at = start + supers * "super::".len();
    }
    let mut out = Vec::new();
    for tree in trees {
        for name in first_segments(tree) {
            // A name the root re-exports (a type, or a function such as
            // `on_calling_thread`) is its module's; another lowercase one is a module.
            let module = roots
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, m)| m.clone())
                .or_else(|| {
                    name.starts_with(|c: char| c.is_lowercase())
                        .then(|| name.to_string())
                });
            out.extend(module);
        }
    }
    out
}

/// The imports of module `module` (at `depth`, see [`imports`]) that break the layering: a
/// module on its own line or above. Panics on a module that is on no line.
fn violations(
    module: &str,
    depth: usize,
    source: &str,
    roots: &[(String, String)],
) -> (Vec<String>, usize) {
    let own = line_of(module).unwrap_or_else(|| panic!("{module} is on no line of LAYERS"));
    let found: Vec<String> = imports(source, depth, roots)
        .into_iter()
        .filter(|import| import != module)
        .collect();
    let bad = found
        .iter()
        .filter(|import| {
            let theirs =
                line_of(import).unwrap_or_else(|| panic!("{import} is on no line of LAYERS"));
            theirs >= own
        })
        .cloned()
        .collect();
    (bad, found.len())
}

#[test]
fn no_module_imports_from_its_own_line_or_above() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let roots = root_names(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
    let mut files = vec![src.clone()];
    let mut checked = 0;
    while let Some(path) = files.pop() {
        if path.is_dir() {
            files.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
            continue;
        }
        let rel = path.strip_prefix(&src).unwrap();
        let parts: Vec<String> = rel
            .components()
            .map(|c| {
                c.as_os_str()
                    .to_string_lossy()
                    .trim_end_matches(".rs")
                    .to_string()
            })
            .collect();
        let module = parts[0].as_str();
        if module == "lib" || module == "layers" || path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        // `a/mod.rs` is module `a`, as deep as `a.rs`.
        let depth = parts.len() - usize::from(parts.last().is_some_and(|p| p == "mod"));
        let (bad, found) = violations(
            module,
            depth,
            &std::fs::read_to_string(&path).unwrap(),
            &roots,
        );
        assert!(
            bad.is_empty(),
            "{} imports {bad:?}, not on a line below {module}'s",
            rel.display()
        );
        checked += found;
    }
    assert!(
        checked > 100,
        "only {checked} imports found: the reader is broken"
    );
}

#[test]
fn the_checker_finds_upward_imports_in_every_form() {
    let roots = vec![
        ("Compositor".to_string(), "compositor".to_string()),
        ("tick_all".to_string(), "compositor".to_string()),
    ];
    // The forms an import can take, each naming the compositor from `grid`, two lines below.
    let planted = [
        // rustfmt's multi-line group.
        "use crate::{\n    geometry::Size,\n    compositor::tick,\n};\n",
        // A nested group.
        "use crate::{geometry::{PixelRect, Size}, compositor::{self, tick}};\n",
        // A name the root re-exports: a type, and a function.
        "use crate::Compositor;\n",
        "fn f() { crate::tick_all(); }\n",
        // A path in code, not in a `use`.
        "fn f() { crate::compositor::run(); }\n",
        // `super::` from a file one module down (`grid/lattice.rs`), leaving `grid`.
        "use super::super::compositor::Compositor;\n",
    ];
    for (k, source) in planted.iter().enumerate() {
        let depth = if k == planted.len() - 1 { 2 } else { 1 };
        let (bad, _) = violations("grid", depth, source, &roots);
        assert_eq!(bad, ["compositor"], "not found in {source:?}");
    }
    // And what is allowed stays allowed: downward imports, `super::` inside the module, and
    // imports in comments or in the test module.
    let fine = "use crate::{\n    geometry::Size,\n    error::Error,\n};\nuse super::Lattice;\n\
        // use crate::compositor::Compositor;\n#[cfg(test)]\nmod tests {\n    use crate::Compositor;\n}\n";
    let (bad, found) = violations("grid", 2, fine, &roots);
    assert!(bad.is_empty(), "{bad:?}");
    assert_eq!(found, 2, "the two downward imports are read");
}
