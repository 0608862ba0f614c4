//! The report context: typed study outcomes turned into formatted, serializable data
//! for the templates. No timestamps, no run-dependent values.

use super::format;
use crate::results::{CaseResult, Status, SweepVariant};
pub use crate::run::paper::{StudyOutcome, SweepOutcome};
use crate::study::sweep::SweepParameter;
use faer::c64;
use serde::Serialize;

#[derive(Serialize)]
pub struct RowContext {
    pub subcase: String,
    pub kg: &'static str,
    pub ki: &'static str,
    pub ri: &'static str,
    pub kc: &'static str,
    pub omega: String,
    pub inputs: String,
    pub ours: String,
    pub paper: String,
    pub closed_form: String,
    pub deviation: String,
    pub status: &'static str,
    pub status_class: &'static str,
    pub residual: String,
    pub accuracy: String,
    pub counts: String,
}

#[derive(Serialize)]
pub struct TableContext {
    pub number: u32,
    pub title: String,
    pub description: String,
    pub file: String,
    pub figure: String,
    pub rows: Vec<RowContext>,
    pub has_closed_form: bool,
    pub notes: Vec<String>,
}

#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct Summary {
    pub rows: usize,
    pub exact: usize,
    pub noise: usize,
    pub within: usize,
    pub deviation: usize,
    pub values: usize,
}

#[derive(Serialize)]
pub struct SweepContext {
    pub figure: u32,
    pub title: String,
    pub description: String,
    pub file: String,
    pub locus: String,
    pub parts: String,
    pub points: usize,
    pub findings: Vec<String>,
}

#[derive(Serialize)]
pub struct OpenRow {
    pub table: u32,
    pub subcase: String,
    pub omega: String,
    pub loads: String,
    pub paper_formulation: String,
    /// The paper's table has this row (else the paper formulation was computed).
    pub paper_row: bool,
    pub consistent: String,
    pub accuracy: String,
    pub balancing: String,
    pub kg: String,
    pub ksm: String,
    pub ki: String,
    pub kc: String,
    pub kf: String,
    pub sum: String,
    /// ‖Kφ‖ relative to the largest product K_ij φ_j and to the largest named term.
    pub symmetry: String,
}

#[derive(Serialize)]
pub struct PoleRow {
    pub loads: String,
    pub slope: String,
    pub pole: String,
    pub closed_form: String,
    pub deviation: String,
    pub first_order: String,
    pub first_order_deviation: String,
    pub quasi_static: String,
    pub quasi_static_deviation: String,
    pub inertia_growth: String,
    pub lag_inertia: String,
}

#[derive(Serialize)]
pub struct OpenQuestion {
    pub rows: Vec<OpenRow>,
    pub poles: Vec<PoleRow>,
}

/// The open-question section from the consistent reruns and the Q(Ω) poles.
pub fn open_question(
    paper: &[StudyOutcome],
    consistent: &[CaseResult],
    paper_all_terms: &[CaseResult],
    poles: &[crate::results::TorquePole],
) -> OpenQuestion {
    let zero = 1e-12;
    let rows = consistent
        .iter()
        .map(|r| {
            let same = |p: &&CaseResult| {
                p.table == r.table
                    && p.subcase == r.subcase
                    && p.include == r.include
                    && p.omega == r.omega
            };
            // the published row, else the paper formulation computed for it
            let published = paper.iter().flat_map(|o| o.results.iter()).find(same);
            let computed = paper_all_terms.iter().find(same);
            let twin = published.or(computed);
            let vals = |x: &CaseResult| {
                format::values(
                    &x.eigenvalues.iter().map(|v| c(&v.0)).collect::<Vec<_>>(),
                    4,
                    zero,
                )
            };
            let h = r.hub_stiffness.unwrap_or(crate::results::HubStiffness {
                km: 0.0,
                kg: 0.0,
                ki: 0.0,
                kc: 0.0,
                kf: 0.0,
                shear_moment: 0.0,
                inertia: 0.0,
            });
            let balancing = r
                .released
                .iter()
                .find(|x| x.component == "rx")
                .map(|x| x.value)
                .unwrap_or(0.0);
            OpenRow {
                table: r.table.unwrap_or(0),
                subcase: r.subcase.clone(),
                omega: omega_label(r),
                loads: r.loads.clone(),
                paper_formulation: twin.map(vals).unwrap_or_default(),
                paper_row: published.is_some(),
                consistent: vals(r),
                accuracy: format::real(r.attainable_accuracy, 2),
                balancing: format::real(balancing, 2),
                kg: format::real(h.kg, 6),
                ksm: format::real(h.shear_moment, 6),
                ki: format::real(h.ki, 6),
                kc: format::real(h.kc, 6),
                kf: format::real(h.kf, 6),
                symmetry: r
                    .rotation_symmetry
                    .map(|s| {
                        format!(
                            "{} / {}",
                            format::real(s.stiffness_componentwise, 1),
                            format::real(s.stiffness_residual, 1)
                        )
                    })
                    .unwrap_or_else(|| "—".into()),
                sum: format::real(h.km + h.kg + h.shear_moment + h.ki + h.kc + h.kf, 2),
            }
        })
        .collect();
    let poles = poles
        .iter()
        .map(|p| PoleRow {
            loads: p.loads.clone(),
            slope: format::real(p.slope, 4),
            pole: format::real(p.pole, 7),
            closed_form: format::real(p.closed_form, 7),
            deviation: p
                .relative_deviation
                .map(|d| format::real(d, 2))
                .unwrap_or_else(|| "—".into()),
            first_order: format::real(p.first_order, 7),
            first_order_deviation: format::real(p.first_order_deviation, 2),
            quasi_static: format::real(p.quasi_static, 7),
            quasi_static_deviation: format::real(p.quasi_static_deviation, 2),
            inertia_growth: format::real(p.inertia_growth, 2),
            lag_inertia: format::real(p.lag_inertia, 2),
        })
        .collect();
    OpenQuestion { rows, poles }
}

#[derive(Serialize)]
pub struct ReportContext {
    pub version: &'static str,
    pub source_digest: String,
    pub summary: Summary,
    pub tables: Vec<TableContext>,
    pub tip: String,
    pub sweeps: Vec<SweepContext>,
    /// One-line summary of the speed sweep's zero crossing (paper-faithful K_g).
    pub crossing: String,
    pub open: Option<OpenQuestion>,
    /// Solver performance from the committed benchmark files (`bench/*.json`).
    pub performance: Option<super::benchmarks::PerformanceContext>,
    /// "What the nonlinear model does" (the time-domain checks).
    pub time_domain: Option<super::time_domain::TimeDomainContext>,
    /// The Krylov–Schur shift σ [1/s] the report's analyses use.
    pub shift: String,
    /// The tolerance of the rotation-symmetry check that decides the deflation.
    pub symmetry_tol: String,
}

fn c(v: &[f64; 2]) -> c64 {
    c64::new(v[0], v[1])
}

fn omega_label(r: &CaseResult) -> String {
    let w = r.omega;
    let fmt = |x: f64| {
        if (x - std::f64::consts::PI).abs() < 1e-12 {
            "π".to_string()
        } else if (x + std::f64::consts::PI).abs() < 1e-12 {
            "−π".to_string()
        } else {
            format::real(x, 5)
        }
    };
    if r.model == "rigid-body" {
        format!("({}, {}, {})", fmt(w[0]), fmt(w[1]), fmt(w[2]))
    } else {
        fmt(w[0])
    }
}

/// The unit suffix of a swept parameter in the findings (" rpm", " of the full load").
fn unit_suffix(p: SweepParameter) -> String {
    match p {
        SweepParameter::SpeedRpm => " rpm".into(),
        SweepParameter::LoadFraction => " of the full load".into(),
        other if other.unit().is_empty() => String::new(),
        other => format!(" {}", other.unit()),
    }
}

fn sweep_context(s: &SweepOutcome, crossing: &mut String) -> SweepContext {
    let mut findings = vec![];
    let Some(sweep) = &s.spec.sweep else {
        unreachable!("sweep outcomes come from studies with a [sweep]")
    };
    let unit = unit_suffix(sweep.parameter);
    for r in &s.results {
        let name = match r.variant {
            SweepVariant::Reference => "K_g on the unstretched length (the paper's choice)",
            SweepVariant::Current => "K_g on the current (stretched) length",
            SweepVariant::Consistent => "Consistent formulation, driving torque balanced",
        };
        if r.variant == SweepVariant::Consistent {
            let (mut big, mut at) = (0.0_f64, 0.0);
            for (x, p) in r.values.iter().zip(&r.eigenvalues) {
                let m = p[0].0[0].hypot(p[0].0[1]).max(p[1].0[0].hypot(p[1].0[1]));
                if m > big {
                    big = m;
                    at = *x;
                }
            }
            findings.push(format!("{name}: one eigenvalue is zero to round-off (the rotor angle, deflated) and the other, the speed mode, stays at most {} 1/s (at {}{unit}). It is the physical pole Q_Ω/(H_Ω − Q_Ω̇): the follower loads' torque grows with speed through the blade deformation (see the open-question section).", format::real(big, 3), format::real(at, 4)));
        } else if r.find_crossing {
            match r.crossing {
                Some(x) => {
                    let line = format!("{name}: the free-rotation pair crosses zero (real → imaginary) at {}{unit} (root finding on λ²; the paper: approx. 290 rpm).", format::real(x, 4));
                    if r.variant == SweepVariant::Reference {
                        *crossing = format!("Speed sweep (Fig. 6): zero crossing of the free-rotation pair at {}{unit} with K_g on the unstretched length (paper: approx. 290 rpm).", format::real(x, 4));
                    }
                    findings.push(line);
                }
                None => {
                    let last = r
                        .eigenvalues
                        .last()
                        .map(|p| format::values(&[c(&p[0].0), c(&p[1].0)], 4, 1e-6))
                        .unwrap_or_default();
                    findings.push(format!("{name}: no zero crossing between {} and {}{unit}; the pair stays real (at {}{unit}: {last}).", sweep.from, sweep.to, sweep.to));
                }
            }
        }
        if let (Some(sl), Some(r2)) = (r.slope, r.r_squared) {
            findings.push(format!("{name}: |Re λ| grows linearly with the follower-force amplitude, slope {} 1/s per unit fraction, R² = {} (1 − R² = {}).", format::real(sl, 5), format::real(r2, 9), format::real(1.0 - r2, 2)));
        }
    }
    let figure = s.spec.figure.unwrap_or(0);
    SweepContext {
        figure,
        title: s.spec.title.clone(),
        description: s.spec.description.clone(),
        file: s.file.clone(),
        locus: format!("figures/figure{figure}_root_locus.svg"),
        parts: format!("figures/figure{figure}_parts.svg"),
        points: sweep.count,
        findings,
    }
}

/// One paper table: a row per case and the notes.
fn table_context(o: &StudyOutcome, summary: &mut Summary, tip: &mut String) -> TableContext {
    let number = o.spec.table.unwrap_or(0);
    let mut rows = vec![];
    let mut notes = vec![];
    for (i, r) in o.results.iter().enumerate() {
        rows.push(row_context(o, i, r, summary));
        row_notes(r, &mut notes, tip);
    }
    TableContext {
        number,
        title: o.spec.title.clone(),
        description: o.spec.description.clone(),
        file: o.file.clone(),
        figure: format!("figures/table{number}.svg"),
        has_closed_form: o.results.iter().any(|r| r.closed_form.is_some()),
        rows,
        notes,
    }
}

/// The row of case `i` (result `r`) of a paper table, counting its comparison in
/// `summary`.
fn row_context(o: &StudyOutcome, i: usize, r: &CaseResult, summary: &mut Summary) -> RowContext {
    let zero = 1e-12;
    let ours: Vec<c64> = r
        .comparison
        .as_ref()
        .map(|cm| cm.matched.iter().map(|v| c(&v.0)).collect())
        .unwrap_or_else(|| r.eigenvalues.iter().map(|v| c(&v.0)).collect());
    let (status, class, dev) = match &r.comparison {
        Some(cm) => {
            summary.rows += 1;
            summary.values += cm.status.len();
            for s in &cm.status {
                match s {
                    Status::Exact => summary.exact += 1,
                    Status::Noise => summary.noise += 1,
                    Status::Within => summary.within += 1,
                    Status::Deviation => summary.deviation += 1,
                }
            }
            let class = match cm.row_status {
                Status::Exact | Status::Noise => "ok",
                Status::Within => "near",
                Status::Deviation => "bad",
            };
            (
                cm.row_status.mark(),
                class,
                format::real(cm.deviation.iter().copied().fold(0.0, f64::max), 2),
            )
        }
        None => ("", "", String::new()),
    };
    let has = |t: &str| {
        if r.include.iter().any(|x| x == t) {
            "×"
        } else {
            ""
        }
    };
    let inputs = match r.inertia {
        Some(j) => format!("m = 1.3 kg, J = ({}, {}, {}) kg·m²", j[0], j[1], j[2]),
        None => r.loads.clone(),
    };
    RowContext {
        subcase: r.subcase.clone(),
        kg: has("Kg"),
        ki: has("Ki"),
        ri: has("Ri"),
        kc: has("Kc"),
        omega: omega_label(r),
        inputs,
        ours: format::values(&ours, 5, zero),
        // the paper's cell exactly as printed
        paper: o
            .spec
            .cases
            .get(i)
            .and_then(|c| c.paper.clone())
            .unwrap_or_default(),
        closed_form: r
            .closed_form
            .as_ref()
            .map(|v| format::values(&v.iter().map(|x| c(&x.0)).collect::<Vec<_>>(), 5, zero))
            .unwrap_or_default(),
        deviation: dev,
        status,
        status_class: class,
        residual: format::real(r.max_residual, 2),
        accuracy: format::real(r.attainable_accuracy, 2),
        counts: format!("{} / {}", r.finite_eigenvalues, r.infinite_eigenvalues),
    }
}

/// The notes of a paper table that result `r` adds (tip deflection at rest, the
/// rigid-rotation stiffness of each term, released reactions), each once; the
/// follower-load tip deflection also becomes the summary's `tip`.
fn row_notes(r: &CaseResult, notes: &mut Vec<String>, tip: &mut String) {
    if let (Some(t), true) = (&r.tip_deflection, r.omega[0] == 0.0 && r.loads != "none") {
        let line = format!(
            "Tip deflection of blade 1 at ω = 0 ({} loads): {} m out of plane, {} m in plane (paper: 0.24 m and 0.016 m).",
            r.loads,
            format::real(t.out_of_plane, 4),
            format::real(t.in_plane, 4)
        );
        if !notes.contains(&line) {
            if r.loads == "follower" {
                *tip = line.clone();
            }
            notes.push(line);
        }
    }
    if let Some(h) = &r.hub_stiffness {
        let line = format!(
            "Rigid-rotation stiffness φᵀKφ at ω = {} rad/s ({}), N·m/rad: K_g {}, K_i {}, K_c {}, K_m {}, K_f {} (K_f is not in the paper's formulation); rotor inertia φᵀMφ = {} kg·m². For a rigid mode λ² ≈ −ΣK/J: K_g + K_i + K_c = {}.",
            omega_label(r),
            if r.loads == "none" { "no external loads".to_string() } else { format!("{} loads", r.loads) },
            format::real(h.kg, 6),
            format::real(h.ki, 6),
            format::real(h.kc, 6),
            format::real(h.km, 2),
            format::real(h.kf, 6),
            format::real(h.inertia, 7),
            format::real(h.kg + h.ki + h.kc, 4)
        );
        if r.omega[0] != 0.0 && !notes.contains(&line) {
            notes.push(line);
        }
    }
    for rel in &r.released {
        if rel.value.abs() > 1e-6 && rel.component == "rx" && r.include.len() == 1 {
            // the freed rotor accelerates at Q/J (J = φᵀMφ about X)
            let accel = r
                .hub_stiffness
                .filter(|h| h.inertia > 0.0)
                .map(|h| {
                    format!(
                        "; freed, the rotor accelerates at Q/J = {} rad/s² (J = {} kg·m²)",
                        format::real(rel.value / h.inertia, 4),
                        format::real(h.inertia, 6)
                    )
                })
                .unwrap_or_default();
            let line = format!(
                "Released reaction of {} about X at ω = {}: {} N·m — the driving torque of the in-plane loads that the freed rotor no longer balances{accel} (the paper's operating point is then not an equilibrium).",
                rel.joint,
                omega_label(r),
                format::real(rel.value, 5)
            );
            if !notes.contains(&line) {
                notes.push(line);
            }
        }
    }
}

/// Builds the context. `source_digest` identifies the code and study files.
pub fn build(
    outcomes: &[StudyOutcome],
    sweeps: &[SweepOutcome],
    source_digest: String,
) -> ReportContext {
    let mut crossing = String::new();
    let sweep_ctx: Vec<SweepContext> = sweeps
        .iter()
        .map(|s| sweep_context(s, &mut crossing))
        .collect();
    let mut summary = Summary {
        rows: 0,
        exact: 0,
        noise: 0,
        within: 0,
        deviation: 0,
        values: 0,
    };
    let mut tip = String::new();
    let tables = outcomes
        .iter()
        .map(|o| table_context(o, &mut summary, &mut tip))
        .collect();
    ReportContext {
        version: env!("CARGO_PKG_VERSION"),
        source_digest,
        summary,
        tables,
        tip,
        sweeps: sweep_ctx,
        crossing,
        open: None,
        performance: None,
        time_domain: None,
        shift: format::real(crate::eigen::sparse::FreeRotationParams::default().shift, 1),
        symmetry_tol: format::real(crate::transform::rotation_symmetry::SYMMETRY_TOL, 1),
    }
}
