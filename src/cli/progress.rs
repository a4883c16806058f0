//! The progress bar of the long commands (on stderr, so stdout stays the result).

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `n` steps labelled `what`; the caller ticks it and clears it when done.
pub(crate) fn bar(n: usize, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(n as u64);
    pb.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} {elapsed}")
            .unwrap()
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}
