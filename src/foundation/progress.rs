//! Progress bars (indicatif) for steps that take seconds, drawn on stderr when it is a terminal
//! and the caller has not asked for quiet (`--json`); hidden otherwise, so piped output stays
//! plain.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// Whether and where progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    visible: bool,
}

impl Progress {
    /// Bars when stderr is a terminal.
    pub fn on_terminal() -> Progress {
        Progress { visible: std::io::stderr().is_terminal() }
    }

    /// No bars.
    pub fn hidden() -> Progress {
        Progress { visible: false }
    }

    /// A bar of `len` steps labelled `what` (hidden when progress is not shown).
    pub fn bar(&self, len: u64, what: &str) -> ProgressBar {
        if !self.visible {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(len);
        bar.set_style(
            ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} {msg}")
                .expect("static template")
                .progress_chars("=> "),
        );
        bar.set_prefix(what.to_string());
        bar
    }
}
