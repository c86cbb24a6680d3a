//! Progress bars for long analyses (maps, sweeps, time integration, ensembles), driven by the
//! analyses' progress callback ([`squeal_analysis::Progress`]).
//!
//! A bar is drawn on stderr only when stderr is a terminal ([`std::io::IsTerminal`]) and the
//! user did not ask for `--quiet`; piped or redirected runs (scripts, CI) get no bar and no
//! control characters. The analysis announces the number of steps when it begins.

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::sync::OnceLock;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressFinish, ProgressStyle};

/// A progress bar on an interactive stderr (or nothing).
#[derive(Debug)]
pub struct Bar {
    visible: bool,
    bar: OnceLock<ProgressBar>,
}

impl Bar {
    /// A bar drawn iff stderr is a terminal and `!quiet`.
    pub fn new(quiet: bool) -> Bar {
        Self::with_visibility(!quiet && std::io::stderr().is_terminal())
    }

    /// A bar drawn iff `visible`.
    pub fn with_visibility(visible: bool) -> Bar {
        Bar {
            visible,
            bar: OnceLock::new(),
        }
    }

    /// Whether anything is drawn.
    #[cfg(test)]
    fn is_visible(&self) -> bool {
        self.bar.get().is_some()
    }

    /// Remove the bar from the terminal (call on success and on error).
    pub fn finish(&self) {
        if let Some(b) = self.bar.get() {
            b.finish_and_clear();
        }
    }
}

impl squeal_analysis::Progress for Bar {
    fn begin(&self, what: &str, total: u64) {
        if !self.visible {
            return;
        }
        let bar = self.bar.get_or_init(|| {
            // Cleared when dropped, so an error path leaves no stale bar.
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
                .with_finish(ProgressFinish::AndClear);
            let style = ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} (eta {eta})",
            )
            .expect("valid progress template");
            bar.set_style(style);
            bar.enable_steady_tick(Duration::from_millis(250));
            bar
        });
        bar.set_length(total);
        bar.set_position(0);
        bar.set_prefix(what.to_string());
    }

    fn advance(&self, steps: u64) -> ControlFlow<()> {
        if let Some(b) = self.bar.get() {
            b.inc(steps);
        }
        ControlFlow::Continue(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_analysis::Progress;

    #[test]
    fn hidden_when_not_visible_and_counting_is_harmless() {
        let p = Bar::with_visibility(false);
        p.begin("map", 10);
        assert!(!p.is_visible());
        assert!(p.advance(3).is_continue());
        p.finish();
        // Under `cargo test` stderr is captured or piped: never drawn with --quiet.
        let q = Bar::new(true);
        q.begin("x", 5);
        assert!(!q.is_visible());
    }
}
