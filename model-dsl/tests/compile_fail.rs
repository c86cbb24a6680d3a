//! Compile-fail tests of the model DSL: every error is reported with a span on the offending
//! token and a message that says what was expected.
//!
//! Each `tests/ui/NAME.rs` holds one `squeal_model_dsl::model! { … }` invocation; its
//! `tests/ui/NAME.stderr` is the reference: the errors as rustc prints them (message, file,
//! line:column, the source line and the `^^^` under the span). The harness runs the macro's
//! expansion (`squeal_codegen::expand`, exactly what `model!` returns to rustc) on the tokens of
//! the file, parsed with source locations, and renders every `compile_error!` of the expansion
//! at its span the way rustc does — in milliseconds, without compiling anything. Bless new or
//! changed expectations with `SQUEAL_BLESS=1 cargo test -p squeal-model-dsl --test
//! compile_fail` (then read the diff).
//!
//! What rustc itself does with an expansion is checked where rustc runs: the cases that must
//! compile and run are `tests/pass/` (the integration test `pass`), among them
//! `tests/pass/fallback_stubs.rs`, which compiles the stub items a text with errors expands to
//! beside its `compile_error!`s (so those errors are the only ones reported). Other macro
//! invocations in a case file (a component macro) are not expanded here.

use proc_macro2::{LineColumn, TokenStream, TokenTree};
use std::path::{Path, PathBuf};

/// One error of the expansion: message and span (start line 1-based, columns 0-based chars).
struct Diagnostic {
    message: String,
    start: LineColumn,
    end: LineColumn,
}

/// The file's single `squeal_model_dsl::model! { … }` invocation.
struct Invocation {
    body: TokenStream,
    /// Where rustc points an error spanned at the macro's call site: the whole invocation.
    start: LineColumn,
    end: LineColumn,
    /// proc-macro2's name of the parsed file (spans elsewhere are call-site spans).
    file: String,
}

fn model_invocation(file: TokenStream) -> Result<Invocation, String> {
    let tts: Vec<TokenTree> = file.into_iter().collect();
    let mut found = Vec::new();
    for w in tts.windows(6) {
        let is = |t: &TokenTree, s: &str| match t {
            TokenTree::Ident(i) => i == s,
            TokenTree::Punct(p) => p.as_char().to_string() == s,
            _ => false,
        };
        if is(&w[0], "squeal_model_dsl")
            && is(&w[1], ":")
            && is(&w[2], ":")
            && is(&w[3], "model")
            && is(&w[4], "!")
        {
            if let TokenTree::Group(g) = &w[5] {
                found.push(Invocation {
                    body: g.stream(),
                    start: w[0].span().start(),
                    end: g.span().end(),
                    file: w[0].span().file(),
                });
            }
        }
    }
    match found.len() {
        1 => Ok(found.pop().expect("one")),
        n => Err(format!(
            "expected exactly one top-level `squeal_model_dsl::model! {{ … }}` invocation, found {n}"
        )),
    }
}

/// Every `compile_error!{"…"}` of `ts` (recursively), in order, spanned as rustc spans the
/// invocation: from its first token (syn gives the whole path the error's start span) to the end
/// of its delimiter group (the error's end span); an error at the call site (no place in the
/// file) points at the whole `model!` invocation, as rustc does.
fn compile_errors(ts: TokenStream, inv: &Invocation, out: &mut Vec<Diagnostic>) {
    let tts: Vec<TokenTree> = ts.into_iter().collect();
    for (k, tt) in tts.iter().enumerate() {
        match tt {
            TokenTree::Ident(i) if i == "compile_error" => {
                let (Some(TokenTree::Punct(bang)), Some(TokenTree::Group(g))) =
                    (tts.get(k + 1), tts.get(k + 2))
                else {
                    continue;
                };
                if bang.as_char() != '!' {
                    continue;
                }
                let lit: syn::LitStr = syn::parse2(g.stream()).expect("compile_error! of a string");
                let in_file = i.span().file() == inv.file;
                out.push(Diagnostic {
                    message: lit.value(),
                    start: if in_file { i.span().start() } else { inv.start },
                    end: if in_file { g.span().end() } else { inv.end },
                });
            }
            TokenTree::Group(g) => compile_errors(g.stream(), inv, out),
            _ => {}
        }
    }
}

/// The errors of one case, rendered as rustc renders `error: …` diagnostics.
fn render(src: &str, rel: &str, manifest_dir: &Path) -> Result<String, String> {
    let file: TokenStream = src
        .parse()
        .map_err(|e| format!("the case is not a valid token stream: {e}"))?;
    let inv = model_invocation(file)?;
    let expansion = squeal_codegen::expand(inv.body.clone());
    let mut diags = Vec::new();
    compile_errors(expansion, &inv, &mut diags);
    if diags.is_empty() {
        return Err(
            "the model compiled without errors (a passing case belongs in tests/pass/)".into(),
        );
    }
    let lines: Vec<&str> = src.lines().collect();
    let dir = manifest_dir.display().to_string();
    let blocks: Vec<String> = diags
        .iter()
        .map(|d| {
            rustc_block(
                &d.message.replace(&dir, "$DIR"),
                d.start,
                d.end,
                &lines,
                rel,
            )
        })
        .collect();
    Ok(blocks.join("\n\n"))
}

/// One diagnostic in rustc's human-readable format (a single-line span underlined with `^`, a
/// multi-line span drawn from its start to its end with rustc's `_` and `|` guides).
fn rustc_block(msg: &str, start: LineColumn, end: LineColumn, lines: &[&str], rel: &str) -> String {
    let w = end.line.to_string().len();
    let gutter = " ".repeat(w);
    let src_line = |n: usize| lines.get(n - 1).copied().unwrap_or("").trim_end();
    let mut out = vec![
        format!("error: {msg}"),
        format!("{gutter}--> {rel}:{}:{}", start.line, start.column + 1),
        format!("{gutter} |"),
    ];
    if start.line == end.line {
        out.push(format!("{:>w$} | {}", start.line, src_line(start.line)));
        let len = end.column.saturating_sub(start.column).max(1);
        out.push(format!(
            "{gutter} | {}{}",
            " ".repeat(start.column),
            "^".repeat(len)
        ));
    } else {
        let text = src_line(start.line);
        let indent = text.len() - text.trim_start().len();
        if start.column <= indent {
            out.push(format!("{:>w$} | / {text}", start.line));
        } else {
            out.push(format!("{:>w$} |   {text}", start.line));
            out.push(format!("{gutter} |  {}^", "_".repeat(start.column + 1)));
        }
        // rustc shows the first four lines and the last two of a long span, `...` between
        let (first, last) = (start.line, end.line);
        let mut shown: Vec<usize> = (first + 1..=(first + 3).min(last)).collect();
        if (first + 4).min(last) < last - 1 {
            shown.push(last - 1);
        }
        shown.push(last);
        shown.dedup();
        let mut prev = first;
        for n in shown {
            match n - prev {
                1 => {}
                2 => out.push(format!("{:>w$} | | {}", n - 1, src_line(n - 1))),
                _ => out.push(format!("{:<width$}|", "...", width = w + 3)),
            }
            out.push(format!("{n:>w$} | | {}", src_line(n)));
            prev = n;
        }
        out.push(format!("{gutter} | |{}^", "_".repeat(end.column)));
    }
    out.iter()
        .map(|l| l.trim_end().to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

fn normalize(s: &str) -> String {
    s.replace("\r\n", "\n").trim_end().to_string()
}

#[test]
fn ui() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = manifest.join("tests/ui");
    let bless = std::env::var_os("SQUEAL_BLESS").is_some_and(|v| v != "0");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/ui")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rs"))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "no cases in {}", dir.display());
    let mut failures = Vec::new();
    for case in &cases {
        let name = case.file_name().unwrap().to_string_lossy().into_owned();
        let rel = format!("tests/ui/{name}");
        let src = std::fs::read_to_string(case).expect("case text");
        let actual = match render(&src, &rel, manifest) {
            Ok(a) => a,
            Err(e) => {
                failures.push(format!("{rel}: {e}"));
                continue;
            }
        };
        let expected_path = case.with_extension("stderr");
        let expected = std::fs::read_to_string(&expected_path).ok();
        if expected.as_deref().map(normalize) == Some(normalize(&actual)) {
            continue;
        }
        if bless {
            std::fs::write(&expected_path, format!("{actual}\n")).expect("write .stderr");
            eprintln!("blessed {}", expected_path.display());
            continue;
        }
        failures.push(match expected {
            None => format!(
                "{rel}: no {name}stderr yet; the errors are:\n{actual}\n",
                name = name.trim_end_matches("rs")
            ),
            Some(e) => format!(
                "{rel}: the errors differ from the .stderr file.\n--- expected\n{}\n--- actual\n{actual}\n",
                normalize(&e)
            ),
        });
    }
    // an expectation without its case is a leftover of a renamed or deleted case
    for e in std::fs::read_dir(&dir).expect("tests/ui") {
        let p = e.expect("dir entry").path();
        if p.extension().is_some_and(|e| e == "stderr") && !p.with_extension("rs").exists() {
            failures.push(format!("{}: no .rs case for this .stderr", p.display()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} ui cases failed (bless intended changes with SQUEAL_BLESS=1 cargo test -p squeal-model-dsl --test compile_fail):\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
