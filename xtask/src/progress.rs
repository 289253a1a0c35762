//! Progress of a long parallel run, for a user watching a terminal.
//!
//! A bar appears on stderr only when stderr is a terminal and the run has already lasted
//! [`Progress::DELAY`]: a quick run, a pipe, a redirected file or CI see nothing, so what the run prints
//! and writes is the same with or without it. The bar is cleared when the run ends.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A count of finished items, safe to advance from many threads at once.
pub(crate) struct Progress {
    bar: ProgressBar,
    /// Where the bar goes once the delay has passed; taken (set to `None`) when it is shown.
    target: Mutex<Option<ProgressDrawTarget>>,
    delay: Duration,
    started: Instant,
}

impl Progress {
    /// How long a run lasts before its bar is shown.
    pub(crate) const DELAY: Duration = Duration::from_secs(1);

    /// Progress of `len` items, shown on stderr if it is a terminal.
    pub(crate) fn on_stderr(len: usize, what: &str) -> Progress {
        let target = std::io::stderr().is_terminal().then(ProgressDrawTarget::stderr);
        Progress::new(len, what, target, Progress::DELAY)
    }

    /// Progress of `len` items, drawn on `target` (never, when `None`) once `delay` has passed.
    pub(crate) fn new(len: usize, what: &str, target: Option<ProgressDrawTarget>, delay: Duration) -> Progress {
        let bar = ProgressBar::hidden();
        bar.set_length(len as u64);
        if let Ok(style) = ProgressStyle::with_template("{msg} [{wide_bar}] {pos}/{len}, {eta} left") {
            bar.set_style(style);
        }
        bar.set_message(what.to_owned());
        Progress { bar, target: Mutex::new(target), delay, started: Instant::now() }
    }

    /// One more item finished.
    pub(crate) fn step(&self) {
        if self.started.elapsed() >= self.delay {
            // A poisoned lock only means another thread panicked while showing the bar: show nothing.
            if let Some(target) = self.target.lock().ok().and_then(|mut t| t.take()) {
                self.bar.set_draw_target(target);
            }
        }
        self.bar.inc(1);
    }

    /// The run is over: clear the bar, leaving the terminal as it was.
    pub(crate) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::Progress;
    use indicatif::{ProgressDrawTarget, TermLike};
    use std::io;
    use std::sync::{Arc, Mutex};
    use std::time::Duration;

    /// What a terminal was asked to do, in order: `write:…` for text, `clear` for a cleared line.
    #[derive(Debug, Default, Clone)]
    struct Recorder(Arc<Mutex<Vec<String>>>);

    impl Recorder {
        fn log(&self) -> Vec<String> {
            self.0.lock().expect("recorder").clone()
        }
        fn push(&self, s: String) -> io::Result<()> {
            self.0.lock().expect("recorder").push(s);
            Ok(())
        }
    }

    impl TermLike for Recorder {
        fn width(&self) -> u16 {
            80
        }
        fn move_cursor_up(&self, _: usize) -> io::Result<()> {
            Ok(())
        }
        fn move_cursor_down(&self, _: usize) -> io::Result<()> {
            Ok(())
        }
        fn move_cursor_right(&self, _: usize) -> io::Result<()> {
            Ok(())
        }
        fn move_cursor_left(&self, _: usize) -> io::Result<()> {
            Ok(())
        }
        fn write_line(&self, s: &str) -> io::Result<()> {
            self.push(format!("write:{s}"))
        }
        fn write_str(&self, s: &str) -> io::Result<()> {
            self.push(format!("write:{s}"))
        }
        fn clear_line(&self) -> io::Result<()> {
            self.push("clear".to_owned())
        }
        fn flush(&self) -> io::Result<()> {
            Ok(())
        }
    }

    fn run(steps: usize, delay: Duration) -> Vec<String> {
        let term = Recorder::default();
        let p = Progress::new(4, "sweep k_lateral", Some(ProgressDrawTarget::term_like(Box::new(term.clone()))), delay);
        for _ in 0..steps {
            p.step();
        }
        let before_finish = term.log();
        p.finish();
        let after = term.log();
        assert!(after.last().is_none_or(|l| l == "clear"), "the bar is cleared at the end: {after:?}");
        before_finish
    }

    #[test]
    fn a_run_past_the_delay_shows_what_it_counts_and_how_far_it_is() {
        let log = run(3, Duration::ZERO);
        let drawn: Vec<&String> = log.iter().filter(|l| l.starts_with("write:")).collect();
        assert!(drawn.iter().any(|l| l.contains("sweep k_lateral") && l.contains("3/4")), "{log:?}");
        assert!(!drawn.iter().any(|l| l.contains("4/4")), "counts only finished items: {log:?}");
    }

    #[test]
    fn a_run_shorter_than_the_delay_draws_nothing() {
        assert!(run(4, Duration::from_secs(3600)).is_empty());
    }

    #[test]
    fn no_terminal_means_no_bar() {
        // Tests run with stderr captured or piped, as CI does; the bar must then stay hidden.
        let p = Progress::new(2, "sweep", None, Duration::ZERO);
        p.step();
        assert!(p.bar.is_hidden());
        p.finish();
    }
}
