//! The crate's architecture, held by reading its sources: the layering rules of `src/lib.rs`
//! (`foundation <- {seed, verification} <- report <- pipeline <- cli`; the seed and verification
//! halves never import each other) and no import circle between the second-level modules
//! (`verification::manoeuvre`, `verification::metrics`, ...); the library names no command-line
//! flag; no source file is over 600 lines; the simulation step names no concrete tyre or road type;
//! validators take no path and no origin is invented (the loader names the file).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(sources(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// The module path of a source file below `src/`: `src/verification/metrics/iso7401.rs` ->
/// `["verification", "metrics", "iso7401"]`.
fn module_of(file: &Path) -> Vec<String> {
    let rel = file.strip_prefix("src").unwrap();
    let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().to_string()).collect();
    let last = parts.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// Every `crate::a::b...` path a file names (in code, not in comments), as its segments.
fn crate_paths(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            let tail = &rest[i + "crate::".len()..];
            let path: String = tail.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
            out.push(path.split("::").filter(|s| !s.is_empty()).map(str::to_string).collect());
            rest = &tail[path.len()..];
        }
    }
    out
}

/// Which top-level layers a layer may import.
fn allowed(layer: &str) -> &'static [&'static str] {
    match layer {
        "foundation" => &["foundation"],
        "seed" => &["foundation", "seed"],
        "verification" => &["foundation", "verification"],
        "report" => &["foundation", "seed", "verification", "report"],
        "pipeline" => &["foundation", "seed", "verification", "report", "pipeline"],
        _ => &[],
    }
}

#[test]
fn layers_import_only_downwards_and_the_halves_never_meet() {
    let mut violations = Vec::new();
    for file in sources(Path::new("src")) {
        let module = module_of(&file);
        let Some(layer) = module.first() else { continue };
        if layer == "cli" || layer == "main" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for path in crate_paths(&text) {
            let Some(target) = path.first() else { continue };
            if target == "Error" || target == "Result" {
                continue;
            }
            if !allowed(layer).contains(&target.as_str()) {
                violations.push(format!("{}: crate::{}", file.display(), path.join("::")));
            }
        }
    }
    assert!(violations.is_empty(), "imports against the layering:\n{}", violations.join("\n"));
}

#[test]
fn the_binary_reaches_the_library_only_through_its_public_api() {
    // The command line parses, calls the library and prints: it names no private module path.
    for file in sources(Path::new("src/cli")).into_iter().chain([PathBuf::from("src/main.rs")]) {
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(crate_paths(&text).is_empty(), "{} uses crate:: paths", file.display());
    }
}

#[test]
fn no_import_circle_between_second_level_modules() {
    // Nodes: `layer::module` (e.g. `verification::metrics`); edges: a file of one naming a path
    // into another.
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in sources(Path::new("src")) {
        let module = module_of(&file);
        if module.is_empty() || module[0] == "cli" || module[0] == "main" {
            continue;
        }
        let from = module.iter().take(2).cloned().collect::<Vec<_>>().join("::");
        let text = std::fs::read_to_string(&file).unwrap();
        for path in crate_paths(&text) {
            if path.len() < 2 || path[0] == "Error" || path[0] == "Result" {
                continue;
            }
            let to = path[..2].join("::");
            if to != from {
                edges.entry(from.clone()).or_default().insert(to);
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        n: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(n) {
            Some(2) => return None,
            Some(1) => {
                let i = stack.iter().position(|x| x == n).unwrap();
                let mut cycle = stack[i..].to_vec();
                cycle.push(n.to_string());
                return Some(cycle);
            }
            _ => {}
        }
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in edges.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, edges, state, stack) {
                return Some(c);
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in edges.keys() {
        let cycle = visit(n, &edges, &mut state, &mut Vec::new());
        assert!(cycle.is_none(), "import circle: {}", cycle.unwrap().join(" -> "));
    }
    // The rule is not empty: the verification half's modules do depend on each other.
    assert!(edges["verification::procedure"].contains("verification::manoeuvre"));
}

/// Every `"--flag"` string literal in the code (not the comments) of `text`, with its line number.
fn flag_literals(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("\"--") {
            let tail = &rest[i + 1..];
            let flag: String = tail.chars().take_while(|c| c.is_alphanumeric() || *c == '-').collect();
            if flag.len() > 2 && flag.as_bytes()[2].is_ascii_alphabetic() {
                out.push((n + 1, flag.clone()));
            }
            rest = &tail[flag.len()..];
        }
    }
    out
}

#[test]
fn the_library_never_names_a_flag() {
    // The library names a command-line value by its key (`Error::argument`); the command line maps
    // keys to flags in one place (`cli::name_flag`).
    let mut violations = Vec::new();
    for file in sources(Path::new("src")) {
        let module = module_of(&file);
        if module.first().is_some_and(|m| m == "cli" || m == "main") {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (line, flag) in flag_literals(&text) {
            violations.push(format!("{}:{line}: \"{flag}\"", file.display()));
        }
    }
    assert!(violations.is_empty(), "flags named outside src/cli/:\n{}", violations.join("\n"));
    // The rule sees a flag where there is one, and not in a comment.
    assert_eq!(flag_literals("Error::input(\"--n\", \"n\", r) // \"--not-this\""), vec![(1, "--n".to_string())]);
}

/// Most lines of a source file: a longer one holds more than one concern and is split.
const MAX_LINES: usize = 600;

/// Files allowed over [`MAX_LINES`] while they are being split; an entry is removed with its split
/// (the test fails on an entry that is no longer over). Empty: every file is under.
const LONG_WHILE_SPLIT: &[&str] = &[];

#[test]
fn no_source_file_is_over_600_lines() {
    let mut long = Vec::new();
    for file in sources(Path::new("src")) {
        let lines = std::fs::read_to_string(&file).unwrap().lines().count();
        let allowed = LONG_WHILE_SPLIT.iter().any(|a| Path::new(a) == file);
        if lines > MAX_LINES && !allowed {
            long.push(format!("{}: {lines} lines", file.display()));
        }
        if lines <= MAX_LINES && allowed {
            long.push(format!("{}: {lines} lines, no longer over: remove it from LONG_WHILE_SPLIT", file.display()));
        }
    }
    assert!(long.is_empty(), "files over {MAX_LINES} lines (split them by concern):\n{}", long.join("\n"));
}

/// The identifiers a file's code names (comments cut), for the seam checks.
fn identifiers(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        for word in code.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
            if !word.is_empty() {
                out.insert(word.to_string());
            }
        }
    }
    out
}

/// The concrete tyre and road types the simulation step must not name: it sees the tyre through
/// `verification::tyre::TyreModel` and the road through `foundation::road::Terrain` only.
const CONCRETE_TYRES_AND_ROADS: [&str; 4] = ["MagicFormula", "LinearTyre", "RoadSurface", "Profile"];

/// The files of `dir` that name one of `forbidden`, with the names.
fn naming(dir: &Path, forbidden: &[&str]) -> Vec<String> {
    let mut violations = Vec::new();
    for file in sources(dir) {
        let words = identifiers(&std::fs::read_to_string(&file).unwrap());
        for name in forbidden {
            if words.contains(*name) {
                violations.push(format!("{}: {name}", file.display()));
            }
        }
    }
    violations
}

#[test]
fn the_simulation_step_names_no_concrete_tyre_or_road() {
    let violations = naming(Path::new("src/verification/sim"), &CONCRETE_TYRES_AND_ROADS);
    assert!(violations.is_empty(), "the simulation names a concrete tyre or road:\n{}", violations.join("\n"));
    // The check sees a violation where there is one: the tyre module names its Magic Formula and
    // the road module its height field.
    assert!(!naming(Path::new("src/verification/tyre"), &CONCRETE_TYRES_AND_ROADS).is_empty());
    assert!(!naming(Path::new("src/foundation/road"), &["RoadSurface"]).is_empty());
}

/// The functions of `text` whose name starts with one of `prefixes` and whose parameter list
/// names a path (`Path`, `PathBuf`, `AsRef<Path>`), as `name(parameters)`.
fn path_taking_fns(text: &str, prefixes: &[&str]) -> Vec<String> {
    let code: String = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
    let mut out = Vec::new();
    let mut rest = code.as_str();
    while let Some(i) = rest.find("fn ") {
        let tail = &rest[i + 3..];
        let name: String = tail.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        rest = &tail[name.len()..];
        if name.is_empty() || !prefixes.iter().any(|p| name.starts_with(p)) {
            continue;
        }
        let Some(open) = rest.find('(') else { break };
        let (mut depth, mut end) = (0usize, open);
        for (k, c) in rest[open..].char_indices() {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                _ => {}
            }
            if depth == 0 {
                end = open + k;
                break;
            }
        }
        let params = &rest[open + 1..end];
        let names_a_path = params
            .split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .any(|w| w == "Path" || w == "PathBuf" || w == "FsPath");
        if names_a_path {
            out.push(format!("{name}({})", params.split_whitespace().collect::<Vec<_>>().join(" ")));
        }
        rest = &rest[end..];
    }
    out
}

/// The calls of `text` that invent an origin: `Error::input` with a string literal for its file,
/// or a `Path::new("<...>")` standing for a file that does not exist.
fn invented_origins(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        for pattern in ["Error::input(\"", "Path::new(\"<"] {
            if code.contains(pattern) {
                out.push((n + 1, code.trim().to_string()));
            }
        }
    }
    out
}

#[test]
fn validators_take_no_path_and_no_origin_is_invented() {
    // A validator (`check_*`, `validate*`) knows the key and the reason; the loader that read the
    // file adds it once (`Error::in_file`). Outside the command line nothing stands for a file
    // that is not one (`"<straight ride>"`, `"transfer map"`).
    let mut violations = Vec::new();
    for file in sources(Path::new("src")) {
        let module = module_of(&file);
        if module.first().is_some_and(|m| m == "cli" || m == "main") {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        if module.first().is_some_and(|m| ["foundation", "seed", "verification"].contains(&m.as_str())) {
            for f in path_taking_fns(&text, &["check", "validate"]) {
                violations.push(format!("{}: fn {f} takes a path", file.display()));
            }
        }
        for (line, code) in invented_origins(&text) {
            violations.push(format!("{}:{line}: {code}", file.display()));
        }
    }
    assert!(violations.is_empty(), "validators naming the file, or invented origins:\n{}", violations.join("\n"));
    // The rules see a violation where there is one, and not in a comment or another name.
    let old = "pub fn check_range(file: &Path, key: &str, value: f64) -> Result<f64> {\n    Ok(value)\n}\n\
               fn validate_road(&self,\n    f: &FsPath) -> Result<()> { x }\nfn load(path: &Path) {}\n\
               // fn check(p: &Path)\nfn checked_sum(a: f64) {}";
    assert_eq!(
        path_taking_fns(old, &["check", "validate"]),
        vec![
            "check_range(file: &Path, key: &str, value: f64)".to_string(),
            "validate_road(&self, f: &FsPath)".to_string()
        ]
    );
    assert_eq!(invented_origins("Error::input(\"transfer map\", \"n\", r) // Error::input(\"x\"").len(), 1);
    assert_eq!(invented_origins("let o = Path::new(\"<straight ride>\");").len(), 1);
    assert!(invented_origins("Error::input(path, \"n\", r)").is_empty());
}
