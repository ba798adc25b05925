//! The crate's layering, checked: every module imports only from the lines above its own in
//! [`LAYERS`], as the crate documentation says.

/// The modules from the ground up; one line's modules do not import each other.
const LAYERS: &[&[&str]] = &[
    &["error", "pixel", "bands"],
    &["geometry"],
    &["grid"],
    &["display", "damage", "permutations"],
    &["schedule", "plan", "variant"],
    &["tiles"],
    &["target"],
    &["present"],
    &["resolve"],
    &["raster"],
    &["settings"],
    &["paint"],
    &["compositor"],
    &["testing", "kittest", "window"],
];

/// The line of module `name` in [`LAYERS`].
fn line_of(name: &str) -> Option<usize> {
    LAYERS.iter().position(|line| line.contains(&name))
}

/// The names the crate root re-exports, and the module each comes from.
fn root_names(lib: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for line in lib.lines().map(str::trim) {
        let Some(rest) = line.strip_prefix("pub use ") else {
            continue;
        };
        let rest = rest.trim_start_matches("crate::").trim_end_matches(';');
        let Some((module, names)) = rest.split_once("::") else {
            continue;
        };
        let names = names.rsplit("::").next().unwrap_or(names);
        for name in names.trim_matches(|c| c == '{' || c == '}').split(',') {
            out.push((name.trim().to_string(), module.to_string()));
        }
    }
    out
}

/// The crate modules that `source` names through `crate::` (comments and `#[cfg(test)]`
/// modules left out).
fn imports(source: &str, roots: &[(String, String)]) -> Vec<String> {
    let code = source
        .split("#[cfg(test)]\nmod tests")
        .next()
        .unwrap_or(source);
    let mut out = Vec::new();
    for line in code.lines() {
        let line = line.split("//").next().unwrap_or("");
        for (k, _) in line.match_indices("crate::") {
            let after = &line[k + "crate::".len()..];
            let names: Vec<&str> = match after.strip_prefix('{') {
                Some(group) => group.split('}').next().unwrap_or("").split(',').collect(),
                None => vec![after],
            };
            for name in names {
                let name: String = name
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                let module = match name.chars().next() {
                    Some(c) if c.is_lowercase() => Some(name.clone()),
                    Some(_) => roots
                        .iter()
                        .find(|(n, _)| *n == name)
                        .map(|(_, m)| m.clone()),
                    None => None,
                };
                out.extend(module);
            }
        }
    }
    out
}

#[test]
fn no_module_imports_from_its_own_line_or_above() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let roots = root_names(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
    let mut files = vec![src.clone()];
    let mut checked = 0;
    while let Some(path) = files.pop() {
        if path.is_dir() {
            files.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
            continue;
        }
        let rel = path.strip_prefix(&src).unwrap();
        let module = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if module == "lib" || module == "layers" || path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let own =
            line_of(&module).unwrap_or_else(|| panic!("{} is on no line of LAYERS", rel.display()));
        for import in imports(&std::fs::read_to_string(&path).unwrap(), &roots) {
            if import == module {
                continue;
            }
            let theirs =
                line_of(&import).unwrap_or_else(|| panic!("{import} is on no line of LAYERS"));
            assert!(
                theirs < own,
                "{} imports {import}, which is not on a line below {module}'s",
                rel.display()
            );
            checked += 1;
        }
    }
    assert!(
        checked > 100,
        "only {checked} imports found: the reader is broken"
    );
}
