//! Progress bars for long analyses (maps, sweeps, time integration).
//!
//! A bar is drawn on stderr only when stderr is a terminal ([`std::io::IsTerminal`]) and the
//! user did not ask for `--quiet`; piped or redirected runs (scripts, CI) get no bar and no
//! control characters. [`Progress`] is cheap to clone and safe to share between rayon workers.

use std::io::IsTerminal;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressFinish, ProgressStyle};

/// A progress counter that draws only on an interactive stderr.
#[derive(Debug, Clone)]
pub struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    /// A bar for `total` steps labelled `label`, drawn iff stderr is a terminal and `!quiet`.
    pub fn new(total: u64, label: &str, quiet: bool) -> Progress {
        Self::with_visibility(total, label, !quiet && std::io::stderr().is_terminal())
    }

    /// A bar that is never drawn (tests, library use).
    pub fn hidden() -> Progress {
        Progress { bar: None }
    }

    /// A bar that is drawn iff `visible`.
    pub fn with_visibility(total: u64, label: &str, visible: bool) -> Progress {
        if !visible {
            return Self::hidden();
        }
        // Cleared when the last clone is dropped, so an error path leaves no stale bar.
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
            .with_finish(ProgressFinish::AndClear);
        let style = ProgressStyle::with_template(
            "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} (eta {eta})",
        )
        .expect("valid progress template");
        bar.set_style(style);
        bar.set_prefix(label.to_string());
        bar.enable_steady_tick(Duration::from_millis(250));
        Progress { bar: Some(bar) }
    }

    /// Whether anything is drawn.
    pub fn is_visible(&self) -> bool {
        self.bar.is_some()
    }

    /// Advance by `n` steps.
    pub fn inc(&self, n: u64) {
        if let Some(b) = &self.bar {
            b.inc(n);
        }
    }

    /// Remove the bar from the terminal (call on success and on error).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hidden_when_not_visible_and_counting_is_harmless() {
        let p = Progress::with_visibility(10, "map", false);
        assert!(!p.is_visible());
        p.inc(3);
        p.finish();
        // Under `cargo test` stderr is captured or piped: never drawn with --quiet.
        assert!(!Progress::new(5, "x", true).is_visible());
    }
}
