//! A progress bar on stderr for runs longer than a second.
//!
//! The bar stays hidden for the first second, so quick runs print nothing extra, and it
//! never draws when stderr is not a terminal (pipes, CI, `--json` consumers).
//!
//! ```
//! let progress = ferrocam_cli::progress::Progress::new(3, "simulating cycles");
//! for _ in 0..3 {
//!     progress.inc(1);
//! }
//! progress.finish();
//! ```

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Delay before the bar appears.
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Counts `len` steps of a long job; see the module docs.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicBool,
}

impl Progress {
    /// A bar for `len` steps labelled `message` (e.g. `"simulating cycles"`).
    #[must_use]
    pub fn new(len: u64, message: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        let style = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta} left)")
            .map(|s| s.progress_chars("=> "))
            .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        bar.set_message(message.to_owned());
        Self {
            bar,
            start: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    /// Advances by `steps`; shows the bar once the job has run for a second.
    pub fn inc(&self, steps: u64) {
        if !self.shown.load(Ordering::Relaxed) && self.start.elapsed() >= SHOW_AFTER {
            self.shown.store(true, Ordering::Relaxed);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.inc(steps);
    }

    /// Removes the bar from the terminal.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
