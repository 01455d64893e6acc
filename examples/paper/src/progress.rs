//! Progress of a local run, in full-system simulated seconds (a prediction-only case counts
//! by its [`CaseSpec::cost`]): an indicatif bar on a terminal; without one (log file, CI) one
//! line per finished case instead; failed cases are printed either way unless quiet.

use crate::case_result::CaseResult;
use crate::cases::CaseSpec;
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// The progress of a run of `cases` cases costing `total` full-system seconds.
pub struct Progress {
    bar: ProgressBar,
    quiet: bool,
    cases: usize,
    total: f64,
    done: AtomicUsize,
    simulated: Mutex<f64>,
    t_start: Instant,
}

impl Progress {
    /// A bar (hidden when `quiet`) for `cases` cases costing `total` full-system seconds.
    pub fn new(cases: usize, total: f64, quiet: bool) -> Progress {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(total.round() as u64)
        };
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} s ({eta} left) {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        Progress {
            bar,
            quiet,
            cases,
            total,
            done: AtomicUsize::new(0),
            simulated: Mutex::new(0.0),
            t_start: Instant::now(),
        }
    }

    /// `spec` simulated `ds` more seconds.
    pub fn advance(&self, spec: &CaseSpec, ds: f64) {
        if let Ok(mut a) = self.simulated.lock() {
            *a += ds * spec.cost() / spec.stop_s.max(1e-9);
            self.bar.set_position(a.round() as u64);
        }
    }

    /// `r` is done.
    pub fn finished(&self, r: &CaseResult) {
        let name = &r.spec.name;
        let k = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        let status = match (&r.error, &r.terminated_by_model) {
            (None, None) => format!("{name} ({:.1} s)", r.wall_s),
            (None, Some(t)) => format!("{name} ({:.1} s, terminated by the model: {t})", r.wall_s),
            (Some(e), _) => {
                let word = if r.refused_as_expected() {
                    "refused as planned"
                } else {
                    "FAILED"
                };
                format!("{name} {word}: {}", e.chars().take(120).collect::<String>())
            }
        };
        self.bar
            .set_message(format!("{k}/{} cases; last {status}", self.cases));
        if self.bar.is_hidden() && !self.quiet {
            let done_s = self.simulated.lock().map(|a| *a).unwrap_or(0.0);
            eprintln!(
                "[{:>6.1} s] {k}/{} cases, {:.0}/{:.0} full-system s: {status}",
                self.t_start.elapsed().as_secs_f64(),
                self.cases,
                done_s,
                self.total
            );
        } else if r.failed_unexpectedly() {
            self.bar.println(format!("case {status}"));
        }
    }

    /// The run is over.
    pub fn finish(&self) {
        self.bar.finish();
    }
}
