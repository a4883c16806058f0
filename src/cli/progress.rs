//! Progress of the long commands, on stderr so that stdout stays the result: a bar on a
//! terminal, and one line per stage and a closing line elsewhere (CI logs, pipes).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

/// The progress of one command: `what` names it in every line.
pub(crate) struct Progress {
    what: String,
    bar: ProgressBar,
    terminal: bool,
    started: Instant,
    /// The stage running, and when it began.
    stage: Mutex<Option<(String, Instant)>>,
}

impl Progress {
    /// A command of `n` steps, or of stages that say their own ([`Progress::begin`]).
    pub(crate) fn new(what: &str, n: Option<usize>) -> Progress {
        let terminal = std::io::stderr().is_terminal();
        let bar = if terminal {
            ProgressBar::new(0)
        } else {
            ProgressBar::hidden()
        };
        let p = Progress {
            what: what.to_string(),
            bar,
            terminal,
            started: Instant::now(),
            stage: Mutex::new(None),
        };
        if n.is_some() {
            p.begin(what, n);
        }
        p
    }

    /// A stage begins: a bar when its length is known, a counter when not.
    pub(crate) fn begin(&self, name: &str, n: Option<usize>) {
        self.end_stage();
        let style = match n {
            Some(_) => ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} {elapsed}"),
            None => ProgressStyle::with_template("{msg} {spinner} {pos} simulations {elapsed}"),
        };
        if let Ok(style) = style {
            self.bar.set_style(style.progress_chars("=> "));
        }
        self.bar.set_length(n.unwrap_or(0) as u64);
        self.bar.set_position(0);
        self.bar.set_message(if name == self.what {
            name.to_string()
        } else {
            format!("{}: {name}", self.what)
        });
        if !self.terminal {
            let size = n.map_or(String::new(), |n| format!(" ({n} simulations)"));
            if name == self.what {
                eprintln!("madlot: {}{size}", self.what);
            } else {
                eprintln!("madlot: {}: {name}{size}", self.what);
            }
        }
        if let Ok(mut s) = self.stage.lock() {
            *s = Some((name.to_string(), Instant::now()));
        }
    }

    /// One step done; a bar never runs past its end (an estimate grows instead).
    pub(crate) fn inc(&self) {
        self.bar.inc(1);
        if let Some(len) = self.bar.length() {
            if len > 0 && self.bar.position() > len {
                self.bar.set_length(self.bar.position());
            }
        }
    }

    fn end_stage(&self) {
        if self.terminal {
            return;
        }
        if let Ok(mut s) = self.stage.lock() {
            if let Some((name, t)) = s.take() {
                if name != self.what {
                    eprintln!(
                        "madlot: {}: {name} done in {:.1} s",
                        self.what,
                        t.elapsed().as_secs_f64()
                    );
                }
            }
        }
    }

    /// The command is done: the bar cleared, or a closing line.
    pub(crate) fn finish(&self) {
        self.end_stage();
        self.bar.finish_and_clear();
        if !self.terminal {
            eprintln!(
                "madlot: {}: done in {:.1} s",
                self.what,
                self.started.elapsed().as_secs_f64()
            );
        }
    }
}

impl madlot::diagnose::Progress for Progress {
    fn stage(&self, name: &str, simulations: Option<usize>) {
        self.begin(name, simulations);
    }

    fn tick(&self) {
        self.inc();
    }
}
