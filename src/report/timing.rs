//! `report/timing.json`: where the report's time goes, run by run (the only
//! run-dependent output; nothing else reads it).
//!
//! The report's phases — the paper's tables, the sweeps (Figs. 6–7), the open
//! question (consistent reruns and the Q(Ω) poles), the time-domain checks — run
//! concurrently on the analysis pool; each phase records when it started and ended
//! (wall seconds from the start of the run), so the phases overlap. The CPU time
//! (user + system, all threads) is the process's, from `/proc/self/stat`, for the
//! whole run and for the analyses (before the output is written). With
//! `--timing-runs N` the report binary regenerates N times and records every run
//! and the median of the wall and CPU times ([`TimingFile`]).

use serde::Serialize;
use std::time::Instant;

/// Start and end of one phase [s from the start of the run].
#[derive(Clone, Debug, Serialize)]
pub struct Phase {
    pub name: String,
    pub start_s: f64,
    pub end_s: f64,
    pub wall_s: f64,
    /// Process CPU time (user + system, all threads) during the phase [s]: the
    /// phase's own CPU time when the report runs with `--threads 1` (the phases then
    /// run one after the other); with more threads it includes the concurrent phases.
    pub cpu_s: f64,
}

/// A phase clock: the run's start time.
#[derive(Clone, Copy, Debug)]
pub struct Clock(Instant);

impl Clock {
    pub fn start() -> Self {
        Self(Instant::now())
    }

    /// Seconds since the start.
    pub fn now(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }

    /// Runs `f` as the phase `name`.
    pub fn phase<R>(&self, name: &str, f: impl FnOnce() -> R) -> (R, Phase) {
        let start_s = self.now();
        let cpu0 = crate::run::paper::process_cpu_seconds().unwrap_or((0.0, 0.0));
        let r = f();
        let (u, s) = cpu_since(cpu0);
        let end_s = self.now();
        (
            r,
            Phase {
                name: name.into(),
                start_s,
                end_s,
                wall_s: end_s - start_s,
                cpu_s: u + s,
            },
        )
    }
}

/// CPU seconds (user, system) of the process since `base`; zeros where `/proc` is
/// unavailable.
pub fn cpu_since(base: (f64, f64)) -> (f64, f64) {
    let (u, s) = crate::run::paper::process_cpu_seconds().unwrap_or(base);
    (u - base.0, s - base.1)
}

/// One run of the report.
#[derive(Clone, Debug, Serialize)]
pub struct RunTiming {
    /// Wall time of the whole run [s].
    pub total_s: f64,
    /// CPU time of the whole run, user and system [s] (all threads).
    pub cpu_user_s: f64,
    pub cpu_sys_s: f64,
    pub cpu_s: f64,
    /// Wall time [s] and CPU time [s] until every analysis is done (the rest:
    /// figures, pages, JSON).
    pub analyses_s: f64,
    pub analyses_cpu_s: f64,
    /// CPU time / wall time: how well the pool's threads were kept busy.
    pub cpu_over_wall: f64,
    /// The phases, overlapping (they run concurrently).
    pub phases: Vec<Phase>,
    /// Wall time [s] of each time-domain check (they run in parallel too).
    pub time_domain_checks_s: Vec<(String, f64)>,
    /// Process CPU time [s] during each time-domain check: the check's own CPU time
    /// with `--threads 1` (the checks then run one after the other).
    pub time_domain_checks_cpu_s: Vec<(String, f64)>,
    /// Paper-table cases, the slowest's wall time [s] and the five slowest.
    pub cases: usize,
    pub case_s_max: f64,
    pub slowest_cases: Vec<(String, f64)>,
    /// Operating points shared between the analyses of the run (the report-wide
    /// cache; sweeps keep their own) and solved.
    pub operating_point_hits: usize,
    pub operating_point_solves: usize,
    pub threads: usize,
    /// Load averages (1, 5, 15 min) at the end of the run, from `/proc/loadavg`: a
    /// loaded machine inflates the wall times, not the CPU times.
    pub load_average: Option<[f64; 3]>,
}

/// The file: every run, and the medians over the runs.
#[derive(Clone, Debug, Serialize)]
pub struct TimingFile {
    pub git_commit: Option<String>,
    pub runs: usize,
    pub nproc: usize,
    pub median_total_s: f64,
    pub median_cpu_s: f64,
    /// What the median CPU time implies on this machine's CPUs, idle and perfectly
    /// shared: `median_cpu_s / nproc` [s] (a lower bound of the idle wall time).
    pub cpu_bound_wall_s: f64,
    pub median_phase_wall_s: Vec<(String, f64)>,
    /// Median process CPU time [s] during each phase (each phase's own with
    /// `--threads 1`, see [`Phase::cpu_s`]).
    pub median_phase_cpu_s: Vec<(String, f64)>,
    pub per_run: Vec<RunTiming>,
}

/// The median of `v`, 0 when empty (a phase that did not run).
fn median(mut v: Vec<f64>) -> f64 {
    crate::math::median(&mut v).unwrap_or(0.0)
}

/// The load averages of `/proc/loadavg`.
pub fn load_average() -> Option<[f64; 3]> {
    let t = std::fs::read_to_string("/proc/loadavg").ok()?;
    let v: Vec<f64> = t
        .split_whitespace()
        .take(3)
        .filter_map(|x| x.parse().ok())
        .collect();
    (v.len() == 3).then(|| [v[0], v[1], v[2]])
}

impl TimingFile {
    /// The file for `runs` (at least one).
    pub fn new(git_commit: Option<String>, runs: Vec<RunTiming>) -> Self {
        let names: Vec<String> = runs
            .first()
            .map(|r| r.phases.iter().map(|p| p.name.clone()).collect())
            .unwrap_or_default();
        let per_phase = |of: fn(&Phase) -> f64| -> Vec<(String, f64)> {
            names
                .iter()
                .map(|n| {
                    let w = runs
                        .iter()
                        .filter_map(|r| r.phases.iter().find(|p| &p.name == n))
                        .map(of)
                        .collect();
                    (n.clone(), median(w))
                })
                .collect()
        };
        let median_phase_wall_s = per_phase(|p| p.wall_s);
        let median_phase_cpu_s = per_phase(|p| p.cpu_s);
        let nproc = std::thread::available_parallelism().map_or(1, |n| n.get());
        let median_cpu_s = median(runs.iter().map(|r| r.cpu_s).collect());
        Self {
            git_commit,
            runs: runs.len(),
            nproc,
            median_total_s: median(runs.iter().map(|r| r.total_s).collect()),
            median_cpu_s,
            cpu_bound_wall_s: median_cpu_s / nproc as f64,
            median_phase_wall_s,
            median_phase_cpu_s,
            per_run: runs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(vec![]), 0.0);
    }

    #[test]
    fn phases_are_timed_in_order() {
        let c = Clock::start();
        let (x, p) = c.phase("a", || 7);
        assert_eq!(x, 7);
        assert!(p.start_s <= p.end_s && p.wall_s >= 0.0);
        assert_eq!(p.name, "a");
    }
}
