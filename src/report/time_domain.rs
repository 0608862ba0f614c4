//! The section "What the nonlinear model does": the time-domain checks of
//! [`crate::run::time_domain`] laid out as a table (predicted against measured), one
//! figure per distinct time history (the simulated signal with the linear
//! predictions from the same start overlaid) and a conclusion that follows from the
//! verdicts. Formatting and figures only; the numbers come from the checks.

use super::format;
use super::plots::{xy_plot, Axes, LegendPosition, PlotError, PlotStyle, Series};
use crate::run::time_domain::suite::{run_all_with, SuiteSettings};
use crate::run::time_domain::{Check, CheckError};
use faer::c64;
use serde::Serialize;

/// One row of the table.
#[derive(Serialize)]
pub struct TimeDomainRow {
    pub table: String,
    pub case: String,
    pub formulation: &'static str,
    pub quantity: String,
    pub predicted: String,
    pub measured: String,
    /// Largest standard error of the measured parts.
    pub std_error: String,
    /// Relative error, or the absolute one where the prediction is 0.
    pub error: String,
    pub tolerance: String,
    /// The simulation agrees with the prediction within the check's tolerance.
    pub agrees: bool,
    pub step: String,
    pub duration: String,
    /// The row's figure (relative path), shared by rows with the same history.
    pub figure: String,
}

/// A figure of the section.
#[derive(Serialize)]
pub struct TimeDomainFigure {
    pub file: String,
    pub caption: String,
}

impl TimeDomainRow {
    /// The verdict column's word.
    pub fn verdict(&self) -> &'static str {
        if self.agrees {
            "agrees"
        } else {
            "contradicted"
        }
    }
}

/// The section's context.
#[derive(Serialize)]
pub struct TimeDomainContext {
    pub rows: Vec<TimeDomainRow>,
    pub figures: Vec<TimeDomainFigure>,
    pub agree: usize,
    pub total: usize,
    /// The conclusion, sentence by sentence, from the verdicts.
    pub conclusion: Vec<String>,
}

fn value(v: [f64; 2]) -> String {
    let z = c64::new(v[0], v[1]);
    format::complex(z, 7, (1e-9 * z.norm()).max(1e-300))
}

/// The file name of the figure of check `i` (relative to the report directory).
fn figure_name(i: usize) -> String {
    format!("figures/time_domain_{:02}.svg", i + 1)
}

/// For each check, the index of the first check with the same history.
fn first_with_same_history(checks: &[Check]) -> Vec<usize> {
    (0..checks.len())
        .map(|i| {
            (0..i)
                .find(|&j| checks[j].history == checks[i].history)
                .unwrap_or(i)
        })
        .collect()
}

/// The section's context from the checks.
pub fn context(checks: &[Check]) -> TimeDomainContext {
    let first = first_with_same_history(checks);
    let rows = checks
        .iter()
        .zip(&first)
        .map(|(c, &f)| TimeDomainRow {
            table: c.table.clone(),
            case: c.case.clone(),
            formulation: c.formulation_name(),
            quantity: c.quantity.clone(),
            predicted: value(c.predicted),
            measured: value(c.measured),
            std_error: format::real(c.std_error[0].max(c.std_error[1]), 2),
            error: match c.relative_error {
                Some(r) => format::real(r, 2),
                None => format!("{} (absolute)", format::real(c.absolute_error, 2)),
            },
            tolerance: match c.relative_error {
                Some(_) => format::real(c.tolerance, 2),
                None => format!("{} (absolute)", format::real(c.tolerance, 2)),
            },
            agrees: c.agrees,
            step: format::real(c.time_step, 3),
            duration: format::real(c.duration, 3),
            figure: figure_name(f),
        })
        .collect();
    let figures = checks
        .iter()
        .enumerate()
        .filter(|(i, _)| first[*i] == *i)
        .map(|(i, c)| TimeDomainFigure {
            file: figure_name(i),
            caption: caption(c),
        })
        .collect();
    TimeDomainContext {
        rows,
        figures,
        agree: checks.iter().filter(|c| c.agrees).count(),
        total: checks.len(),
        conclusion: conclusion(checks),
    }
}

fn caption(c: &Check) -> String {
    let scale = if c.history.log_scale {
        "|value| on a log scale; "
    } else {
        ""
    };
    let case = if c.case.starts_with("Table") || c.case.starts_with("Fig.") {
        c.case.clone()
    } else {
        format!("{}, {}", what(&c.table), c.case)
    };
    format!(
        "{case}: {} — simulated (solid) and the linear predictions from the same start (dashed); {scale}h = {} s.",
        c.history.label,
        format::real(c.time_step, 3)
    )
}

/// The conclusion: what agrees, what the simulation contradicts, and — where the
/// verdicts say so — what that means for the two formulations.
fn conclusion(checks: &[Check]) -> Vec<String> {
    let agree = checks.iter().filter(|c| c.agrees).count();
    let mut out = vec![format!(
        "{agree} of {} linear predictions agree with the simulated nonlinear model within their tolerances.",
        checks.len()
    )];
    let bad: Vec<&Check> = checks.iter().filter(|c| !c.agrees).collect();
    if bad.is_empty() {
        return out;
    }
    let list: Vec<String> = bad
        .iter()
        .map(|c| {
            format!(
                "{} ({}, {}): predicted {}, measured {}",
                c.table,
                c.formulation_name(),
                c.quantity,
                value(c.predicted),
                value(c.measured)
            )
        })
        .collect();
    out.push(format!(
        "The simulation contradicts {}: {}.",
        bad.len(),
        list.join("; ")
    ));
    let free_rotation = |c: &Check| c.quantity.contains("free-rotation pair");
    let only_paper_pairs = bad
        .iter()
        .all(|c| c.formulation_name() == "paper" && free_rotation(c));
    let consistent_pairs: Vec<&Check> = checks
        .iter()
        .filter(|c| c.formulation_name() == "consistent" && free_rotation(c))
        .collect();
    if only_paper_pairs && !consistent_pairs.is_empty() && consistent_pairs.iter().all(|c| c.agrees)
    {
        out.push(format!(
            "Every contradicted value is a free-rotation eigenvalue of the paper's formulation: released at the same operating point, the nonlinear rotor neither diverges nor oscillates as those pairs say, and it keeps the consistent formulation's pair (the rotor angle's zero and the small speed pole), which agrees in all {} of its checks. The paper's non-zero free-rotation pairs are therefore artefacts of its linearization, not behaviour of the model it linearizes.",
            consistent_pairs.len()
        ));
    }
    out
}

/// At most `n` evenly spaced samples of `(t, y)`, the last one kept.
fn thin(t: &[f64], y: &[f64], n: usize) -> Vec<(f64, f64)> {
    let stride = t.len().div_ceil(n.max(1)).max(1);
    let mut pts: Vec<(f64, f64)> = t
        .iter()
        .zip(y)
        .step_by(stride)
        .map(|(a, b)| (*a, *b))
        .collect();
    if let (Some(&tl), Some(&yl)) = (t.last(), y.last()) {
        if pts.last() != Some(&(tl, yl)) {
            pts.push((tl, yl));
        }
    }
    pts
}

/// Samples per curve in a figure.
const SAMPLES: usize = 400;

/// The figure of one check's history: the simulated signal and each linear
/// prediction; `|value|` on a log axis where the check compares a growth or decay
/// rate. The vertical range follows the simulated signal (predictions that leave it
/// are clipped at the frame: that is the contradiction).
pub fn history_figure(c: &Check) -> Result<String, PlotError> {
    let h = &c.history;
    let log = h.log_scale;
    let tr = |v: &[f64]| -> Vec<f64> {
        if log {
            v.iter().map(|x| x.abs()).collect()
        } else {
            v.to_vec()
        }
    };
    let measured = tr(&h.measured);
    let mut series =
        vec![Series::line("simulated", thin(&h.time, &measured, SAMPLES)).with_color(0)];
    for (k, (name, v)) in h.predicted.iter().enumerate() {
        series.push(
            Series::line(name.clone(), thin(&h.time, &tr(v), SAMPLES))
                .with_dash(true)
                .with_color(k + 1),
        );
    }
    let title = format!("{} — {}", what(&c.table), c.history.label);
    let y_label = if log {
        format!("|{}|", h.label)
    } else {
        h.label.clone()
    };
    let mut axes = Axes::new(title, "time t (s)", y_label).with_log(false, log);
    if let Some(range) = y_range(&measured, log) {
        axes = axes.with_y_range(range.0, range.1);
    }
    xy_plot(
        &PlotStyle::default()
            .with_legend(LegendPosition::OutsideRight)
            .with_size(1000, 480),
        &axes,
        &series,
    )
}

/// The vertical range: that of the simulated signal, widened by a tenth of its span
/// (at least 2 % of its size; on a log axis, from its smallest positive value, at
/// most six decades below its largest, to three times its largest).
fn y_range(measured: &[f64], log: bool) -> Option<(f64, f64)> {
    let finite = || measured.iter().copied().filter(|x| x.is_finite());
    let big = finite().fold(0.0f64, |a, x| a.max(x.abs()));
    if big <= 0.0 {
        return None;
    }
    if log {
        let small = finite().filter(|x| *x > 0.0).fold(big, f64::min);
        return Some((0.5 * small.max(1e-6 * big), 3.0 * big));
    }
    let lo = finite().fold(f64::INFINITY, f64::min);
    let hi = finite().fold(f64::NEG_INFINITY, f64::max);
    let pad = (0.1 * (hi - lo)).max(0.02 * big);
    Some((lo - pad, hi + pad))
}

/// "Table 5", "Fig. 6" or the check's own label.
fn what(table: &str) -> String {
    match table.parse::<u32>() {
        Ok(n) => format!("Table {n}"),
        Err(_) if table == "fig6" => "Fig. 6".into(),
        Err(_) => table.to_string(),
    }
}

/// `(file name, SVG)` of every figure of the section.
pub fn figures(checks: &[Check]) -> Result<Vec<(String, String)>, PlotError> {
    let first = first_with_same_history(checks);
    checks
        .iter()
        .enumerate()
        .filter(|(i, _)| first[*i] == *i)
        .map(|(i, c)| Ok((figure_name(i), history_figure(c)?)))
        .collect()
}

/// Errors of the section.
#[derive(Debug, thiserror::Error)]
pub enum SectionError {
    #[error(transparent)]
    Check(#[from] CheckError),
    #[error("plot: {0}")]
    Plot(#[from] PlotError),
}

/// The section as the report writes it.
pub struct Section {
    pub context: TimeDomainContext,
    /// `(file name, SVG)`.
    pub figures: Vec<(String, String)>,
    /// The checks (the `time_domain` entries of results.json).
    pub checks: Vec<Check>,
    /// `(check, wall [s], process CPU during it [s])` of each piece
    /// ([`crate::run::time_domain::suite::Timings`]) and the wall time of the whole
    /// suite (timing.json only).
    pub times: crate::run::time_domain::suite::Timings,
    pub seconds: f64,
}

/// Runs the suite with `settings` and lays it out.
pub fn section(settings: &SuiteSettings) -> Result<Section, SectionError> {
    section_with(settings, &crate::run::paper::OperatingPointCache::new())
}

/// [`section`] with the operating points from `cache` (bitwise the same section).
pub fn section_with(
    settings: &SuiteSettings,
    cache: &crate::run::paper::OperatingPointCache,
) -> Result<Section, SectionError> {
    let t0 = std::time::Instant::now();
    let (checks, times) = run_all_with(settings, cache)?;
    let seconds = t0.elapsed().as_secs_f64();
    Ok(Section {
        context: context(&checks),
        figures: figures(&checks)?,
        checks,
        times,
        seconds,
    })
}
