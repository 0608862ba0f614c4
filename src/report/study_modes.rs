//! The modal outputs of a study, prepared once for writing and rendering: which rows
//! carry a mode table (every row of a study without a sweep; the last point of each
//! case of a sweep), their modes with shapes and the shape figures, the Campbell
//! diagrams of a rotor-speed sweep (figures, `campbell.csv`, `.cmb`, compact table),
//! and `modes.csv` with every mode of every row.

use super::campbell::{figure, shape_figure, table, Frame, Table};
use super::render::RenderError;
use crate::results::campbell::{cmb, csv};
use crate::results::modes::{mode_result, mode_results, ModeResult};
use crate::run::study::StudyRun;

/// Columns of the compact Campbell table.
const TABLE_COLUMNS: usize = 11;

/// The mode table of one row: its modes (with shapes) and shape figures.
pub struct RowModes {
    pub modes: Vec<ModeResult>,
    /// `(mode index, relative path, SVG)`.
    pub figures: Vec<(usize, String, String)>,
}

/// One case's Campbell outputs.
pub struct CampbellFiles {
    /// `(relative path, SVG)` of the rotating- and the ground-frame diagram.
    pub rotating: (String, String),
    pub ground: (String, String),
    /// `(file name, text)`: the CSV and the two `.cmb` files.
    pub files: Vec<(String, String)>,
    pub table: Table,
}

/// Everything modal a study writes.
pub struct ModalOutputs {
    /// Per row of `run.runs`: its mode table, if it has one.
    pub rows: Vec<Option<RowModes>>,
    pub campbell: Vec<CampbellFiles>,
    /// `modes.csv` (rows with modes only).
    pub modes_csv: Option<String>,
}

/// The rows with a mode table: all rows without a sweep, else the last of each case.
fn table_rows(run: &StudyRun) -> Vec<bool> {
    let n = run.runs.len();
    if run.spec.sweep.is_none() {
        return vec![true; n];
    }
    (0..n)
        .map(|k| k + 1 == n || run.runs[k + 1].0 != run.runs[k].0)
        .collect()
}

/// The mode table of row `k`.
fn row_modes(run: &StudyRun, k: usize) -> Result<Option<RowModes>, RenderError> {
    let r = &run.runs[k].1;
    let Some(set) = &r.modal else {
        return Ok(None);
    };
    let modes = mode_results(set, &run.mode_limit, true);
    let mut figures = vec![];
    for m in &modes {
        if m.harmonic == "free-rotation" || m.shape.is_none() {
            continue;
        }
        let title = format!(
            "{} — {}, {} Hz",
            r.result.subcase,
            m.name,
            super::format::real(m.frequency_hz, 4)
        );
        if let Some(svg) = shape_figure(m, &title) {
            let row = run.row_numbers.get(k).copied().unwrap_or(k);
            let path = format!("figures/shape_row{row:03}_mode{:03}.svg", m.index);
            figures.push((m.index, path, svg?));
        }
    }
    Ok(Some(RowModes { modes, figures }))
}

/// `modes.csv`: one line per mode of every row.
fn modes_csv(run: &StudyRun) -> Option<String> {
    let mut out = String::from(
        "row,case,subcase,sweep_value,index,name,harmonic,re_lambda,im_lambda,frequency_hz,per_rev,ground_frequency_hz,damping_ratio,damping_resolved,residual\n",
    );
    let mut any = false;
    for (k, (case, r)) in run.runs.iter().enumerate() {
        let Some(set) = &r.modal else { continue };
        any = true;
        let sweep = r
            .result
            .sweep
            .as_ref()
            .map(|s| s.value.to_string())
            .unwrap_or_default();
        for m in &set.modes {
            let e = mode_result(m, set.speed);
            out.push_str(&format!(
                "{k},{case},{},{sweep},{},{},{},{:e},{:e},{:e},{},{:e},{},{},{:e}\n",
                csv_field(&r.result.subcase),
                e.index,
                csv_field(&e.name),
                e.harmonic,
                e.lambda.0[0],
                e.lambda.0[1],
                e.frequency_hz,
                e.per_rev.map(|x| format!("{x:e}")).unwrap_or_default(),
                e.ground_frequency_hz,
                e.damping_ratio
                    .map(|x| format!("{x:e}"))
                    .unwrap_or_default(),
                e.damping_resolved,
                e.residual
            ));
        }
    }
    any.then_some(out)
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Prepares the modal outputs of a run.
pub fn prepare(run: &StudyRun) -> Result<ModalOutputs, RenderError> {
    let with_table = table_rows(run);
    let rows = (0..run.runs.len())
        .map(|k| {
            if with_table[k] {
                row_modes(run, k)
            } else {
                Ok(None)
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let single = run.campbell.len() == 1;
    let mut campbell = vec![];
    for c in &run.campbell {
        let stem = if single {
            "campbell".to_string()
        } else {
            format!("campbell_case{}", c.case)
        };
        let title = |frame: &str| format!("{} — Campbell diagram, {frame} frame", c.subcase);
        let rot = (
            format!("figures/{stem}_rotating.svg"),
            figure(c, Frame::Rotating, &title("rotating"))?,
        );
        let gnd = (
            format!("figures/{stem}_ground.svg"),
            figure(c, Frame::Ground, &title("ground"))?,
        );
        campbell.push(CampbellFiles {
            rotating: rot,
            ground: gnd,
            files: vec![
                (format!("{stem}.csv"), csv(c)),
                (format!("{stem}.cmb"), cmb::write(c, "ground")),
                (format!("{stem}_rotating.cmb"), cmb::write(c, "rotating")),
                (format!("{stem}.amp"), crate::results::amp::write(c)),
            ],
            table: table(c, TABLE_COLUMNS),
        });
    }
    Ok(ModalOutputs {
        rows,
        campbell,
        modes_csv: modes_csv(run),
    })
}
