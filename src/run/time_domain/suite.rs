//! Every time-domain check in one call, as the report runs them: the rigid body of
//! Table 1 (three spin axes), the lowest flap and edge modes, Tables 4–5, the
//! speed-controller pole and the Fig. 6 points at 270 and 310 rpm. The checks are
//! independent simulations and run in parallel; their order (and every number) does
//! not depend on the thread count.

use super::free_rotation::FreeRotationSettings;
use super::free_rotation::{figure6_point_with, speed_controller_with, table4_with, table5_with};
use super::single_mode::{blade_mode_check, rigid_body_check, BladeMode};
use super::{Check, CheckError};
use crate::linearize::Formulation;
use crate::operating_point::OperatingPointCache;
use rayon::prelude::*;
use std::time::Instant;

/// Settings of the whole suite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuiteSettings {
    /// Tables 4–5 and the speed controller.
    pub free_rotation: FreeRotationSettings,
    /// The Fig. 6 points (a shorter run resolves their ~0.5 1/s predictions).
    pub figure6: FreeRotationSettings,
    /// Slope dQ/dΩ of the speed controller's torque law [N·m·s/rad].
    pub controller_slope: f64,
}

impl Default for SuiteSettings {
    /// The settings of `tests/integrate_linear_predictions.rs`.
    fn default() -> Self {
        let free_rotation = FreeRotationSettings::default();
        Self {
            free_rotation,
            figure6: FreeRotationSettings {
                duration: 10.0,
                ..free_rotation
            },
            controller_slope: -2e4,
        }
    }
}

impl SuiteSettings {
    /// The report's settings: those of the tests (they take ~4.5 s of CPU in all,
    /// ~2.5 s on two cores; Table 5's 20 s runs are the longest piece).
    pub fn report() -> Self {
        Self::default()
    }
}

/// One independent piece of the suite.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Job {
    RigidBody(usize),
    Blade(BladeMode),
    Table5,
    Table4,
    Controller,
    Figure6(f64),
}

impl Job {
    fn name(&self) -> String {
        match self {
            Job::RigidBody(a) => format!("table 1, spin about {}", ["x", "y", "z"][*a]),
            Job::Blade(m) => format!("blade {m:?} mode"),
            Job::Table5 => "table 5".into(),
            Job::Table4 => "table 4".into(),
            Job::Controller => "speed controller".into(),
            Job::Figure6(rpm) => format!("fig. 6, {rpm} rpm"),
        }
    }

    fn run(
        &self,
        s: &SuiteSettings,
        cache: &OperatingPointCache,
    ) -> Result<Vec<Check>, CheckError> {
        Ok(match *self {
            Job::RigidBody(a) => vec![rigid_body_check(a)?],
            Job::Blade(m) => vec![blade_mode_check(m, Formulation::Consistent)?],
            Job::Table5 => table5_with(&s.free_rotation, cache)?,
            Job::Table4 => vec![table4_with(&s.free_rotation, cache)?],
            Job::Controller => vec![speed_controller_with(
                s.controller_slope,
                &s.free_rotation,
                cache,
            )?],
            Job::Figure6(rpm) => figure6_point_with(rpm, &s.figure6, cache)?,
        })
    }
}

/// `(piece, wall time [s], process CPU time during it [s])` of each piece of the
/// suite (the CPU time is the piece's own when the pool has one thread).
pub type Timings = Vec<(String, f64, f64)>;

/// The suite's checks, in a fixed order, with the wall time [s] of each piece
/// (run-dependent: for `timing.json` only).
pub fn run_all(s: &SuiteSettings) -> Result<(Vec<Check>, Timings), CheckError> {
    run_all_with(s, &OperatingPointCache::new())
}

/// [`run_all`] with the operating points from `cache` (shared with the other
/// analyses of a run: bitwise the same checks, see [`OperatingPointCache`]).
pub fn run_all_with(
    s: &SuiteSettings,
    cache: &OperatingPointCache,
) -> Result<(Vec<Check>, Timings), CheckError> {
    // the longest pieces first, so that the parallel schedule ends together
    let jobs = [
        Job::Table5,
        Job::Table4,
        Job::Controller,
        Job::Figure6(270.0),
        Job::Figure6(310.0),
        Job::Blade(BladeMode::Flap),
        Job::Blade(BladeMode::Edge),
        Job::RigidBody(0),
        Job::RigidBody(1),
        Job::RigidBody(2),
    ];
    let cpu = || crate::host::process_cpu_seconds().map_or(0.0, |(u, s)| u + s);
    let done: Vec<(Vec<Check>, f64, f64)> = jobs
        .par_iter()
        .map(|j| {
            let (t0, c0) = (Instant::now(), cpu());
            j.run(s, cache)
                .map(|c| (c, t0.elapsed().as_secs_f64(), cpu() - c0))
        })
        .collect::<Result<_, _>>()?;
    // the report's order: Table 1, blade modes, Table 4, Table 5, controller, Fig. 6
    let order = [7, 8, 9, 5, 6, 1, 0, 2, 3, 4];
    let mut checks = vec![];
    let mut times = vec![];
    for k in order {
        checks.extend(done[k].0.iter().cloned());
        times.push((jobs[k].name(), done[k].1, done[k].2));
    }
    Ok((checks, times))
}
