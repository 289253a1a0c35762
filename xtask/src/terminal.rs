//! Lines for standard output that survive its reader going away: `cargo xtask analyze v.toml |
//! head -1` must still write its report and exit as it would have, not panic the way `println!`
//! does on a broken pipe. A closed pipe is silent; any other failure to write (a full disk) is
//! said once on standard error, and the run goes on: the files it writes are its real output.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Writes one line to standard output (see the module documentation).
pub fn line(args: std::fmt::Arguments) {
    static WARNED: AtomicBool = AtomicBool::new(false);
    let mut out = std::io::stdout().lock();
    let written = out.write_fmt(args).and_then(|()| out.write_all(b"\n"));
    if let Err(e) = written
        && e.kind() != std::io::ErrorKind::BrokenPipe
        && !WARNED.swap(true, Ordering::Relaxed)
    {
        eprintln!("warning: cannot write to standard output: {e}");
    }
}

/// `println!` through [`line`].
macro_rules! say {
    () => {
        $crate::terminal::line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::terminal::line(format_args!($($arg)*))
    };
}
