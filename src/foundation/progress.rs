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

    /// A spinner labelled `what` with the time elapsed, for a step whose length is not counted
    /// (hidden when progress is not shown).
    pub fn spinner(&self, what: &str) -> ProgressBar {
        if !self.visible {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new_spinner();
        bar.set_style(ProgressStyle::with_template("{prefix:>10} {spinner} {elapsed}").expect("static template"));
        bar.set_prefix(what.to_string());
        bar.enable_steady_tick(std::time::Duration::from_millis(200));
        bar
    }
}

/// CPU time of the whole process so far (s), over all its threads (`CLOCK_PROCESS_CPUTIME_ID`):
/// what a work estimate's rates are measured in, so that they do not depend on how many cores
/// ran the measurement.
pub fn process_cpu_s() -> f64 {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let r = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    if r == 0 { t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64 } else { 0.0 }
}
