//! Progress of long runs on standard error: points done / total, elapsed time and
//! the estimated time left, from one second on, at most four times a second, then a
//! final line. Nothing else is affected (no output file depends on it); `quiet`
//! silences it.

use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Seconds before the first report.
const AFTER_S: f64 = 1.0;
/// Seconds between reports.
const EVERY_S: f64 = 0.25;

/// A progress reporter shared by the workers of one run.
#[derive(Debug)]
pub struct Progress {
    label: String,
    what: &'static str,
    total: usize,
    done: AtomicUsize,
    t0: Instant,
    quiet: bool,
    /// Time of the last report [s since t0]; whether anything was printed.
    last: Mutex<(f64, bool)>,
}

/// `3.2 s`, `1 min 05 s`, `1 h 02 min`.
fn duration(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    if s < 60.0 {
        format!("{s:.1} s")
    } else if s < 3600.0 {
        format!("{} min {:02} s", (s / 60.0) as u64, (s % 60.0) as u64)
    } else {
        format!(
            "{} h {:02} min",
            (s / 3600.0) as u64,
            ((s % 3600.0) / 60.0) as u64
        )
    }
}

impl Progress {
    /// A reporter for `total` units of `what` (e.g. "points") of the run `label`.
    pub fn new(label: &str, what: &'static str, total: usize, quiet: bool) -> Self {
        Self {
            label: label.into(),
            what,
            total,
            done: AtomicUsize::new(0),
            t0: Instant::now(),
            quiet,
            last: Mutex::new((0.0, false)),
        }
    }

    /// One unit done.
    pub fn tick(&self) {
        let k = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.quiet {
            return;
        }
        let t = self.t0.elapsed().as_secs_f64();
        let Ok(mut last) = self.last.lock() else {
            return;
        };
        if t < AFTER_S || (t - last.0 < EVERY_S && k < self.total) {
            return;
        }
        *last = (t, true);
        let eta = t / k as f64 * (self.total.saturating_sub(k)) as f64;
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r{}: {k}/{} {}, {} elapsed, {} left   ",
            self.label,
            self.total,
            self.what,
            duration(t),
            duration(eta)
        );
        let _ = err.flush();
    }

    /// Ends the progress line, if one was printed.
    pub fn finish(&self) {
        if self.quiet {
            return;
        }
        if self.last.lock().map(|l| l.1).unwrap_or(false) {
            let _ = writeln!(std::io::stderr().lock());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_well() {
        assert_eq!(duration(3.21), "3.2 s");
        assert_eq!(duration(65.0), "1 min 05 s");
        assert_eq!(duration(3720.0), "1 h 02 min");
        assert_eq!(duration(f64::NAN), "?");
    }
}
