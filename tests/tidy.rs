//! The invariants of ARCHITECTURE.md that a grep can check, checked on every source and
//! documentation file of the repository (build output, fuzz corpora and crash inputs aside).
//! Each failure names the file and line and the invariant it breaks.

use std::path::{Path, PathBuf};

/// Directories never scanned: build output, version control, fuzz inputs (arbitrary bytes),
/// Python build and cache directories.
const SKIPPED_DIRS: &[&str] = &[
    "target",
    ".git",
    "corpus",
    "artifacts",
    "__pycache__",
    ".venv",
    ".pytest_cache",
    "node_modules",
];

/// The text files the rules read.
const TEXT_EXTENSIONS: &[&str] = &["rs", "md", "py", "pyi", "toml", "sh", "txt", "yml", "yaml"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(Result::ok).collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let path = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        let Ok(kind) = e.file_type() else { continue };
        if kind.is_dir() {
            if !SKIPPED_DIRS.contains(&name.as_str()) {
                files_under(&path, out);
            }
        } else if kind.is_file()
            && path
                .extension()
                .is_some_and(|x| TEXT_EXTENSIONS.contains(&x.to_string_lossy().as_ref()))
        {
            out.push(path);
        }
    }
}

/// Every text file under `rel` (relative to the repository), with its lines.
fn texts(rel: &str) -> Vec<(String, Vec<String>)> {
    let mut files = Vec::new();
    files_under(&root().join(rel), &mut files);
    files
        .into_iter()
        .filter_map(|p| {
            let text = std::fs::read_to_string(&p).ok()?;
            let shown = p.strip_prefix(root()).unwrap_or(&p).display().to_string();
            Some((shown, text.lines().map(str::to_owned).collect()))
        })
        .collect()
}

/// The Rust code of a file before its first `#[cfg(test)]`, comments removed, with line numbers.
fn non_test_code(lines: &[String]) -> Vec<(usize, String)> {
    lines
        .iter()
        .enumerate()
        .take_while(|(_, l)| !l.trim_start().starts_with("#[cfg(test)]"))
        .map(|(i, l)| (i + 1, l.split("//").next().unwrap_or("").to_owned()))
        .collect()
}

fn report(rule: &str, hits: Vec<String>) {
    assert!(
        hits.is_empty(),
        "{rule}:\n  {}\n({} lines)",
        hits.join("\n  "),
        hits.len()
    );
}

/// Whether `text` cites an issue by number: the word, an optional `s`, spaces or `#`, a digit.
fn cites_an_issue(text: &str) -> bool {
    let lower = text.to_ascii_lowercase();
    let bytes = lower.as_bytes();
    let mut from = 0;
    while let Some(at) = lower[from..].find("issue") {
        let mut k = from + at + "issue".len();
        if bytes.get(k) == Some(&b's') {
            k += 1;
        }
        while matches!(bytes.get(k), Some(b' ' | b'#')) {
            k += 1;
        }
        if bytes.get(k).is_some_and(u8::is_ascii_digit) && k > from + at + "issue".len() {
            return true;
        }
        from += at + 1;
    }
    false
}

/// Whether `code` uses `name` as a whole identifier.
fn uses_identifier(code: &str, name: &str) -> bool {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    code.match_indices(name).any(|(i, _)| {
        let before = code[..i].chars().next_back();
        let after = code[i + name.len()..].chars().next();
        !before.is_some_and(ident) && !after.is_some_and(ident)
    })
}

/// Whether `code` is generic over the model: a type parameter bounded by `Model` (`M: Model`,
/// `M: squeal_runtime::Model`) or the registry's generic visitor.
fn generic_over_the_model(code: &str) -> bool {
    let c = code.replace(' ', "");
    let bound = |pat: &str| {
        c.match_indices(pat).any(|(i, _)| {
            !c[..i].ends_with(':')
                && !c[i + pat.len()..]
                    .chars()
                    .next()
                    .is_some_and(|x| x.is_ascii_alphanumeric() || x == '_')
        })
    };
    bound(":Model")
        || bound(":squeal_runtime::Model")
        || uses_identifier(code, "ModelVisitor")
        || uses_identifier(code, "with_model")
}

#[test]
fn the_rules_see_what_they_look_for() {
    // built from parts, so that this file does not cite an issue itself
    let word = "issue";
    assert!(cites_an_issue(&format!("// {word} 9: a panic")));
    assert!(cites_an_issue(&format!("({} #12)", "Issue")));
    assert!(cites_an_issue(&format!("see {word}s 3 and 4")));
    assert!(!cites_an_issue("a known issue with 2 cores"));
    assert!(!cites_an_issue("issue9"));
    assert!(uses_identifier("p.P_net = 1.0", "P_net"));
    assert!(!uses_identifier("p.P_net2 = 1.0", "P_net"));
    assert!(
        non_test_code(&["a // P_net".into(), "#[cfg(test)]".into(), "P_net".into()])
            .iter()
            .all(|(_, c)| !uses_identifier(c, "P_net"))
    );
    assert!(generic_over_the_model(
        "pub fn run<M: Model>(global: &GlobalArgs)"
    ));
    assert!(generic_over_the_model(
        "fn f<M>() where M: squeal_runtime::Model {"
    ));
    assert!(generic_over_the_model("impl ModelVisitor for Open<'_> {"));
    assert!(!generic_over_the_model(
        "<squeal_models::NegativeDamping as Model>::default_toml()"
    ));
    assert!(!generic_over_the_model(
        "<NegativeDamping as squeal_runtime::Model>::NAME"
    ));
    assert!(!generic_over_the_model(
        "fn run(model: &dyn AnyStudy, name: ModelName)"
    ));
}

/// Comments and docs cite the repository's docs and the paper, never an issue number: an issue
/// number leads nowhere in the repository.
#[test]
fn no_text_cites_an_issue_number() {
    let mut hits = Vec::new();
    for (file, lines) in texts(".") {
        if file.ends_with("tests/tidy.rs") {
            continue;
        }
        for (i, l) in lines.iter().enumerate() {
            if cites_an_issue(l) {
                hits.push(format!("{file}:{}: {}", i + 1, l.trim()));
            }
        }
    }
    report(
        "an issue number cited (cite docs/ or the paper instead)",
        hits,
    );
}

/// The repository stands on its own: no file refers to inputs outside it.
#[test]
fn no_text_refers_outside_the_repository() {
    let mut hits = Vec::new();
    for (file, lines) in texts(".") {
        if file.ends_with("tests/tidy.rs") {
            continue;
        }
        for (i, l) in lines.iter().enumerate() {
            // the inputs the project was started from, named from parts (this file is scanned)
            if l.contains(concat!("..", "/", "shared")) || l.contains(concat!("/", "work", "/")) {
                hits.push(format!("{file}:{}: {}", i + 1, l.trim()));
            }
        }
    }
    report("a path outside the repository", hits);
}

/// The runtime reads no files: parameter input is `squeal-input`'s.
#[test]
fn the_runtime_reads_no_files() {
    let mut hits = Vec::new();
    for (file, lines) in texts("runtime/src") {
        for (n, code) in non_test_code(&lines) {
            if code.contains("std::fs") || code.contains("File::open") || code.contains("fs::read")
            {
                hits.push(format!("{file}:{n}: {}", code.trim()));
            }
        }
    }
    report("file access in the runtime", hits);
}

/// Front ends decide nothing: a stability verdict is the library's (`Verdict`, `Growth`), never
/// a sign test on an eigenvalue in the CLI or the Python package.
#[test]
fn front_ends_take_verdicts_from_the_library() {
    let mut hits = Vec::new();
    for dir in ["src", "python"] {
        for (file, lines) in texts(dir) {
            for (i, l) in lines.iter().enumerate() {
                let l = l.replace(' ', "");
                if l.contains("re>0.0") || l.contains(".re>0") || l.contains("real>0") {
                    hits.push(format!("{file}:{}", i + 1));
                }
            }
        }
    }
    report("a stability decision in a front end", hits);
}

/// The front ends are not generic over the model: the CLI and the Python binding hold the model
/// as a trait object opened by the registry (`squeal_registry::open`), the one crate that names
/// every model type and instantiates the analyses for it (ARCHITECTURE.md, "Invariants").
#[test]
fn front_ends_are_not_generic_over_the_model() {
    let mut hits = Vec::new();
    for dir in ["src", "python/rust"] {
        for (file, lines) in texts(dir) {
            if !file.ends_with(".rs") {
                continue;
            }
            for (n, code) in non_test_code(&lines) {
                if generic_over_the_model(&code) {
                    hits.push(format!("{file}:{n}: {}", code.trim()));
                }
            }
        }
    }
    report("a front end generic over the model", hits);
}

/// Tests that visit every registered model (`with_model`, `ModelVisitor`) instantiate the
/// runtime's and the analyses' code for all of them: they share one test binary,
/// `analysis/tests/every_model/`, which compiles those instantiations once and needs neither the
/// registry nor the command line built first.
#[test]
fn tests_over_every_model_share_one_binary() {
    const HOME: &str = "analysis/tests/every_model/";
    let mut hits = Vec::new();
    for dir in [
        "tests",
        "analysis/tests",
        "runtime/tests",
        "input/tests",
        "registry/tests",
    ] {
        for (file, lines) in texts(dir) {
            if !file.ends_with(".rs") || file.starts_with(HOME) || file.ends_with("tests/tidy.rs") {
                continue;
            }
            for (i, line) in lines.iter().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                if uses_identifier(code, "with_model") || uses_identifier(code, "ModelVisitor") {
                    hits.push(format!("{file}:{}: {}", i + 1, code.trim()));
                }
            }
        }
    }
    report(
        "a test over every model outside analysis/tests/every_model/",
        hits,
    );
}

/// The model compiler's crates are built for the host. A proc-macro crate's dev-dependencies
/// share features with its host dependencies, so a dev-dependency of `squeal-model-dsl` on a
/// crate the compiler uses with other features (squeal-input with `runtime`) changes the
/// compiler in `cargo test --workspace` only, and every build of another selection (the Python
/// wheel of tests/python_package.rs) compiles everything below it, the registry included, again.
#[test]
fn the_model_compilers_host_crates_resolve_alike_in_every_build() {
    let manifest = std::fs::read_to_string(root().join("model-dsl/Cargo.toml")).unwrap();
    let dev = manifest
        .split("[dev-dependencies]")
        .nth(1)
        .map(|d| d.split("\n[").next().unwrap_or(d))
        .unwrap_or("");
    let hits: Vec<String> = dev
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .filter(|l| l.trim_start().starts_with("squeal-input"))
        .map(|l| format!("model-dsl/Cargo.toml: {}", l.trim()))
        .collect();
    report(
        "a dev-dependency of the proc-macro crate on a crate of the compiler",
        hits,
    );
}

/// One PRNG in tests and benchmarks: `squeal_testkit::Rng`. A second generator is recognised
/// by splitmix64's or the golden-ratio increment's constants. The one other home of those
/// constants is the Monte Carlo study's sampler, a counter-based hash of (seed, index,
/// dimension) in the library (docs/montecarlo.md), which a test kit cannot provide.
#[test]
fn one_prng() {
    const HOMES: &[&str] = &[
        "testkit/src/rng.rs",
        "analysis/src/montecarlo/sequence.rs",
        "tests/tidy.rs",
    ];
    let mut hits = Vec::new();
    for (file, lines) in texts(".") {
        if HOMES.iter().any(|h| file.ends_with(h)) {
            continue;
        }
        for (i, l) in lines.iter().enumerate() {
            let l = l.replace('_', "").to_ascii_lowercase();
            if l.contains("bf58476d1ce4e5b9") || l.contains("9e3779b97f4a7c15") {
                hits.push(format!("{file}:{}", i + 1));
            }
        }
    }
    report("a PRNG besides squeal_testkit::Rng", hits);
}

/// The numerics know no brake: the paper's quantities name parameters and outputs of model
/// texts; the runtime and the analyses learn what they need from what a model declares.
#[test]
fn the_numerics_know_no_paper_quantity() {
    const QUANTITIES: &[&str] = &[
        "P_net", "mu_brk", "F_rod", "F_n", "M_b", "F_app", "K_rod", "d_e", "mu_grd",
    ];
    // (file, why): the exceptions, each a contract rather than a decision
    const ALLOWED: &[(&str, &str)] = &[(
        "analysis/src/simulate/result.rs",
        "ROD_LOAD_SIGNAL: simulate.json's `rod_load_amplitude` key is written where the \
         model's declared signal is the rod load (README.md)",
    )];
    let mut hits = Vec::new();
    for dir in ["runtime/src", "analysis/src"] {
        for (file, lines) in texts(dir) {
            if ALLOWED.iter().any(|(f, _)| file.ends_with(f)) {
                continue;
            }
            for (n, code) in non_test_code(&lines) {
                if let Some(q) = QUANTITIES.iter().find(|q| uses_identifier(&code, q)) {
                    hits.push(format!("{file}:{n}: `{q}` in {}", code.trim()));
                }
            }
        }
    }
    report("a paper quantity in the numerics", hits);
}
