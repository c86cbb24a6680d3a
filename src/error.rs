//! The command-line error type and its exit codes.
//!
//! Every failure of the tool ends as one [`CliError`]; `main` prints it as a single line
//! `error: <message>` on stderr and exits with [`CliError::exit_code`]:
//!
//! | kind                  | exit code | examples                                                  |
//! |-----------------------|-----------|-----------------------------------------------------------|
//! | [`ErrorKind::Usage`]  | 2         | unknown flag, malformed `--x`/`--set`, `--dt` ≤ 0          |
//! | [`ErrorKind::Input`]  | 2         | unknown model or parameter, unreadable/invalid params file |
//! | [`ErrorKind::Analysis`] | 1       | no operating point found, solver failure                   |
//! | [`ErrorKind::Output`] | 1         | cannot create the output directory or write a file         |

use std::fmt;
use std::path::Path;

use squeal_analysis::{Error as AnalysisError, Ref};

/// Exit code for usage and input errors (same as clap's own usage errors).
pub const EXIT_USAGE: i32 = 2;
/// Exit code for analysis and output failures.
pub const EXIT_FAILURE: i32 = 1;

/// What went wrong, which decides the exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Malformed command line: bad flag syntax or a value outside its allowed range.
    Usage,
    /// Well-formed command line naming something that does not exist or cannot be read
    /// (model, parameter, parameter file).
    Input,
    /// The analysis itself failed (no operating point, non-convergence, non-finite results).
    Analysis,
    /// Writing results failed (output directory, CSV, JSON, plot files).
    Output,
}

/// A command-line error: a kind plus a one-line, self-contained message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    pub kind: ErrorKind,
    pub message: String,
}

impl CliError {
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        CliError {
            kind,
            message: message.into(),
        }
    }
    /// A usage error (exit code 2).
    pub fn usage(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Usage, message)
    }
    /// An input error (exit code 2).
    pub fn input(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Input, message)
    }
    /// An analysis failure (exit code 1).
    pub fn analysis(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Analysis, message)
    }
    /// An output failure (exit code 1).
    pub fn output(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Output, message)
    }
    /// An output failure caused by an I/O error on `path`.
    pub fn io(what: &str, path: &Path, err: &std::io::Error) -> Self {
        Self::output(format!("{what} `{}`: {err}", path.display()))
    }

    /// Process exit code: 2 for usage/input errors, 1 for analysis/output failures.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            ErrorKind::Usage | ErrorKind::Input => EXIT_USAGE,
            ErrorKind::Analysis | ErrorKind::Output => EXIT_FAILURE,
        }
    }

    /// The message with any line breaks folded, so it prints as exactly one line.
    pub fn one_line(&self) -> String {
        fold_lines(&self.message)
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.one_line())
    }
}

impl std::error::Error for CliError {}

/// The command-line name of an analysis input: its flag (`--dt`), and for the grid axes the
/// value as given (`--x `P_net=100:3000:59``).
#[derive(Debug, Clone, Default)]
pub struct Names {
    values: Vec<(Ref, String)>,
}

impl Names {
    /// Cite `r` as `FLAG `text`` (the value as the user gave it, or the default in force).
    pub fn with(mut self, r: Ref, text: impl Into<String>) -> Names {
        self.values.push((r, text.into()));
        self
    }

    /// The name of `r` in messages.
    pub fn name(&self, r: Ref) -> String {
        let flag = flag(r);
        match self.values.iter().find(|(k, _)| *k == r) {
            Some((_, v)) => format!("{flag} `{v}`"),
            None => flag.to_string(),
        }
    }

    /// An analysis error as a command-line error, its inputs named by their flags.
    pub fn error(&self, e: AnalysisError) -> CliError {
        let kind = match &e {
            AnalysisError::Request(_) => ErrorKind::Usage,
            AnalysisError::Input(_) => ErrorKind::Input,
            AnalysisError::Output(_) => ErrorKind::Output,
            AnalysisError::NoOperatingPoint(_)
            | AnalysisError::Analysis(_)
            | AnalysisError::Cancelled => ErrorKind::Analysis,
        };
        CliError::new(kind, e.render(&|r| self.name(r)))
    }

    /// A message of the analyses (e.g. a warning) with its inputs named by their flags.
    pub fn message(&self, m: &squeal_analysis::Message) -> String {
        m.render(&|r| self.name(r))
    }
}

/// The flag (or command) an analysis input comes from on the command line.
pub fn flag(r: Ref) -> &'static str {
    match r {
        Ref::Set => "--set",
        Ref::Params => "--params",
        Ref::X => "--x",
        Ref::Y => "--y",
        Ref::Param => "--param",
        Ref::Ensemble => "--ensemble",
        Ref::TEnd => "--t-end",
        Ref::Dt => "--dt",
        Ref::Method => "--method",
        Ref::Rtol => "--rtol",
        Ref::Atol => "--atol",
        Ref::Every => "--every",
        Ref::Perturb => "--perturb",
        Ref::ModeAmplitude => "--mode-amplitude",
        Ref::FitWindow => "--fit-window",
        Ref::Output => "--output",
        Ref::Modes => "--modes",
        Ref::ParamList => "`squeal params`",
        Ref::Segments => "--segments",
        Ref::StepsPerPeriod => "--steps-per-period",
        Ref::MaxStepsPerPeriod => "--max-steps-per-period",
        Ref::MaxPoints => "--max-points",
        Ref::Amplitude => "--amplitude",
        Ref::CycleStart => "--start",
    }
}

impl From<AnalysisError> for CliError {
    fn from(e: AnalysisError) -> Self {
        Names::default().error(e)
    }
}

impl From<crate::spec::SpecError> for CliError {
    fn from(e: crate::spec::SpecError) -> Self {
        CliError::usage(e.to_string())
    }
}

impl From<crate::plot::PlotError> for CliError {
    fn from(e: crate::plot::PlotError) -> Self {
        CliError::output(e.to_string())
    }
}

pub use squeal_analysis::error::fold_lines;

/// Turn a clap parse error into a one-line [`CliError`] (usage, exit code 2).
///
/// clap renders `error: ...`, a blank line, optional `tip:` lines and a usage block; we keep the
/// first line and the tips and drop the usage block (`--help` shows it).
pub fn from_clap(err: &clap::Error) -> CliError {
    let rendered = err.render().to_string();
    let mut parts = Vec::new();
    for line in rendered.lines() {
        let l = line.trim();
        if l.is_empty() {
            continue;
        }
        if l.starts_with("Usage:") || l.starts_with("For more information") {
            break;
        }
        parts.push(l.strip_prefix("error: ").unwrap_or(l).to_string());
    }
    let mut msg = parts.join("; ");
    msg.push_str(" (see `squeal --help`)");
    CliError::usage(msg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_by_kind() {
        assert_eq!(CliError::usage("x").exit_code(), 2);
        assert_eq!(CliError::input("x").exit_code(), 2);
        assert_eq!(CliError::analysis("x").exit_code(), 1);
        assert_eq!(CliError::output("x").exit_code(), 1);
    }

    #[test]
    fn analysis_errors_name_the_flags() {
        let e = AnalysisError::request(squeal_analysis::msg![
            Ref::Dt,
            " `2` is longer than ",
            Ref::TEnd,
            " `1`"
        ]);
        let c = CliError::from(e);
        assert_eq!(c.to_string(), "--dt `2` is longer than --t-end `1`");
        assert_eq!(c.exit_code(), 2);
        let e = AnalysisError::input(squeal_analysis::msg![Ref::X, ": no parameter `P_nt`"]);
        let c = Names::default().with(Ref::X, "P_nt=1:2:3").error(e);
        assert_eq!(c.to_string(), "--x `P_nt=1:2:3`: no parameter `P_nt`");
        let e = AnalysisError::NoOperatingPoint("m: no operating point".into());
        assert_eq!(CliError::from(e).exit_code(), 1);
    }

    #[test]
    fn messages_fold_to_one_line() {
        let e = CliError::analysis("first\n\n  second  \nthird");
        assert_eq!(e.to_string(), "first; second; third");
    }
}
