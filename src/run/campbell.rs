//! The Campbell diagrams of a rotor-speed sweep (`[sweep] parameter = "speed"` or
//! `"speed-rpm"`): every case's modes tracked along the sweep
//! ([`crate::modal::track`]), running the case at midpoints where a step is
//! uncertain, into [`crate::results::campbell::Campbell`].

use super::{run_point, CaseRun, PointOutputs};
use crate::analysis::AnalysisOptions;
use crate::modal::{track_watched, ModalSet, TrackParams};
use crate::results::campbell::{campbell, Campbell};
use crate::study::description::StudySpec;
use crate::study::sweep::SweepParameter;
use rayon::prelude::*;

/// Whether a study's sweep is over the rotor speed (and so has Campbell diagrams).
pub fn is_speed_sweep(study: &StudySpec) -> bool {
    matches!(
        study.sweep.as_ref().map(|s| s.parameter),
        Some(SweepParameter::Speed | SweepParameter::SpeedRpm)
    )
}

/// The sweep value (the parameter's unit) of rotor speed `omega` [rad/s].
fn sweep_value(study: &StudySpec, omega: f64) -> f64 {
    match study.sweep.as_ref().map(|s| s.parameter) {
        Some(SweepParameter::SpeedRpm) => omega * 30.0 / std::f64::consts::PI,
        _ => omega,
    }
}

/// The tracked rows of a point: modes with eigenvectors, free rotation left out, and
/// no real root whose value is unresolved (accuracy bound ≥ |λ|): measured on the
/// heavy 4-blade repro (Krylov–Schur lowest modes), spurious real roots at λ ≈ 0
/// with bounds of 1e3 … 1e25 × |λ|, drawn as 0 Hz points before. An oscillatory mode
/// with an unresolved bound is kept: on the same repro at low speed one member of a
/// near-degenerate blade-mode quadruplet often carries a bound of 1e2 … 1e6 × |λ|
/// although its frequency is that of its family (leaving it out broke the lines).
fn candidates(set: &ModalSet) -> Vec<usize> {
    set.modes
        .iter()
        .filter(|m| !m.vector.is_empty() && !m.free_rotation && (!m.real || resolved(m)))
        .map(|m| m.index)
        .collect()
}

/// Whether a mode's value is resolved: its accuracy bound below its magnitude.
fn resolved(m: &crate::modal::Mode) -> bool {
    m.accuracy.is_finite() && m.accuracy < m.lambda.norm()
}

/// The Campbell diagram of every case of a speed sweep (cases in parallel), from its
/// runs (`(case, run)` in case-major, sweep order, with their modal sets); empty for
/// other studies or without modal sets. `outputs.mode_limit` selects the lines.
pub fn campbells(
    study: &StudySpec,
    runs: &[(usize, CaseRun)],
    opts: &AnalysisOptions,
    outputs: PointOutputs,
) -> Vec<Campbell> {
    if !is_speed_sweep(study) || !outputs.modes {
        return vec![];
    }
    let values = study.points();
    (0..study.cases.len())
        .into_par_iter()
        .filter_map(|c| {
            let rows: Vec<&CaseRun> = runs
                .iter()
                .filter(|(k, _)| *k == c)
                .map(|(_, r)| r)
                .collect();
            if rows.is_empty() {
                return None;
            }
            // every sweep value of the case, in order (None where a row is absent)
            let sets: Vec<Option<&ModalSet>> = values
                .iter()
                .map(|v| {
                    rows.iter()
                        .find(|r| r.result.sweep.as_ref().map(|s| s.value) == *v)
                        .and_then(|r| r.modal.as_ref())
                })
                .collect();
            let present: Vec<&ModalSet> = sets.iter().flatten().copied().collect();
            // midpoints are solved in parallel by the tracking (rayon, on the pool's
            // workers; each solve runs on one worker from start to end)
            let refine = |a: f64, b: f64| -> Option<ModalSet> {
                let mid = sweep_value(study, 0.5 * (a + b));
                let o = PointOutputs {
                    pencil: false,
                    speed_mode: false,
                    ..outputs
                };
                run_point(study, c, Some(mid), opts, o)
                    .ok()
                    .and_then(|r| r.modal)
            };
            // midpoints only for the modes shown (the wider window catches entries)
            let limit = outputs.mode_limit;
            let shown = |s: &ModalSet, row: usize| {
                let m = &s.modes[row];
                limit.admits(m.index, m.frequency_hz())
            };
            let tr = track_watched(
                &present,
                &candidates,
                &shown,
                &refine,
                &TrackParams::default(),
            );
            // back to all sweep values: the tracked points are the present ones
            let mut full = tr.clone();
            for l in &mut full.lines {
                let mut it = l.points.drain(..).collect::<Vec<_>>().into_iter();
                l.points = sets
                    .iter()
                    .map(|s| {
                        if s.is_some() {
                            it.next().flatten()
                        } else {
                            None
                        }
                    })
                    .collect();
            }
            let blades = present.first().map_or(0, |s| s.layout.blades);
            let rpm: Vec<f64> = values
                .iter()
                .map(|v| match study.sweep.as_ref().map(|s| s.parameter) {
                    Some(SweepParameter::SpeedRpm) => v.unwrap_or(f64::NAN),
                    _ => v.unwrap_or(f64::NAN) * 30.0 / std::f64::consts::PI,
                })
                .collect();
            Some(campbell(
                c,
                &study.cases[c].subcase,
                blades,
                rpm,
                &sets,
                &full,
                &outputs.mode_limit,
            ))
        })
        .collect()
}
