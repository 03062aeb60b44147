//! The terminal progress line of long runs: `step N/M  P%  R steps/s  elapsed  ETA`, redrawn
//! in place (carriage return, erase to end of line) under the screen output, only when the
//! screen is the program's standard output and that is an interactive terminal. It is never
//! written to the log file, a screen file, a pipe or a redirected standard output, so logs
//! and captured screens are byte-identical with and without it; the next screen text erases
//! it first. It appears once a run has gone on for 2 s (`LMP_RS_PROGRESS_DELAY` seconds) and
//! is redrawn at most twice a second.
//!
//! Off with `-progress no` on the command line or `LMP_RS_PROGRESS=off` (also `no`, `0`,
//! `none`, `false`) in the environment.
use std::io::Write;
use std::time::{Duration, Instant};

/// Redraws at most this often.
const EVERY: Duration = Duration::from_millis(500);
/// A run shorter than this never shows the line.
const DELAY: Duration = Duration::from_secs(2);

#[derive(Default)]
pub struct Progress {
    /// Drawing allowed (a terminal screen, not turned off).
    pub enabled: bool,
    /// The line is on the screen now (the next screen text erases it first).
    pub shown: bool,
    delay: Option<Duration>,
    /// The run being followed: (first step, last step), its start, the last redraw.
    run: Option<(i64, i64)>,
    start: Option<Instant>,
    last_draw: Option<Instant>,
    calls: u32,
}

/// Whether the environment turns the line off.
pub fn env_off() -> bool {
    std::env::var("LMP_RS_PROGRESS")
        .map(|v| {
            matches!(
                v.trim().to_ascii_lowercase().as_str(),
                "off" | "no" | "0" | "none" | "false"
            )
        })
        .unwrap_or(false)
}

impl Progress {
    /// The program's setting: `allowed` (the screen is standard output and `-progress` is
    /// not `no`), the environment, and standard output being a terminal.
    pub fn for_program(allowed: bool) -> Progress {
        use std::io::IsTerminal;
        let delay = std::env::var("LMP_RS_PROGRESS_DELAY")
            .ok()
            .and_then(|v| v.trim().parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s >= 0.0)
            .map(Duration::from_secs_f64);
        Progress {
            enabled: allowed && !env_off() && std::io::stdout().is_terminal(),
            delay,
            ..Default::default()
        }
    }

    /// What erases the line (when shown): written before any other screen text.
    pub fn take_erase(&mut self) -> Option<&'static str> {
        if self.shown {
            self.shown = false;
            Some("\r\x1b[K")
        } else {
            None
        }
    }
}

/// The text of the line for step `now` of a run from `first` to `last` that has run
/// `elapsed` (no control characters).
pub fn render(first: i64, last: i64, now: i64, elapsed: Duration) -> String {
    let total = (last - first).max(1) as f64;
    let done = (now - first).clamp(0, last - first) as f64;
    let secs = elapsed.as_secs_f64();
    let rate = if secs > 0.0 { done / secs } else { 0.0 };
    let eta = if rate > 0.0 {
        clock((total - done) / rate)
    } else {
        "--:--:--".to_string()
    };
    format!(
        "[lmp-rs] step {}/{}  {:5.1}%  {} steps/s  elapsed {}  ETA {}",
        now,
        last,
        100.0 * done / total,
        rate_text(rate),
        clock(secs),
        eta
    )
}

fn rate_text(r: f64) -> String {
    if r >= 1.0e4 {
        format!("{:.3e}", r)
    } else {
        format!("{:.1}", r)
    }
}

/// `H:MM:SS` (hours beyond 99 written out).
fn clock(s: f64) -> String {
    let s = if s.is_finite() {
        s.max(0.0).round() as u64
    } else {
        0
    };
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

/// Called by the engines after each step (or window of steps) with the run's first and
/// last step and the current one: redraws the line when due.
#[inline]
pub fn tick(p: &mut Progress, firststep: i64, laststep: i64, ntimestep: i64) {
    if !p.enabled {
        return;
    }
    p.calls = p.calls.wrapping_add(1);
    let run = (firststep, laststep);
    if p.run != Some(run) {
        p.run = Some(run);
        p.start = Some(Instant::now());
        p.last_draw = None;
        return;
    }
    // the clock is read every 16th step of the exact engine (a window of the frozen-bed
    // engine is one call)
    if p.calls % 16 != 0 && ntimestep != laststep {
        return;
    }
    let now = Instant::now();
    let start = p.start.unwrap_or(now);
    if now - start < p.delay.unwrap_or(DELAY) {
        return;
    }
    if p.last_draw.is_some_and(|t| now - t < EVERY) {
        return;
    }
    p.last_draw = Some(now);
    let text = render(run.0, run.1, ntimestep, now - start);
    p.shown = true;
    let out = std::io::stdout();
    let mut o = out.lock();
    let _ = write!(o, "\r{}\x1b[K", text);
    let _ = o.flush();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_text() {
        let t = render(0, 1000, 250, Duration::from_secs(10));
        assert_eq!(
            t,
            "[lmp-rs] step 250/1000   25.0%  25.0 steps/s  elapsed 0:00:10  ETA 0:00:30"
        );
        let t = render(1000, 2_001_000, 1_001_000, Duration::from_secs(3600));
        assert!(t.contains("50.0%"), "{t}");
        assert!(t.contains("ETA 1:00:00"), "{t}");
        assert!(t.contains("2.778e2") || t.contains("277.8"), "{t}");
        // nothing done yet: no estimate
        assert!(render(0, 10, 0, Duration::ZERO).ends_with("ETA --:--:--"));
        assert!(!t.contains('\r') && !t.contains('\x1b'));
    }

    #[test]
    fn erased_once() {
        let mut p = Progress::default();
        assert_eq!(p.take_erase(), None);
        p.shown = true;
        assert_eq!(p.take_erase(), Some("\r\x1b[K"));
        assert_eq!(p.take_erase(), None);
    }
}
