//! Export of the descriptor pencil `E y' = A y` (Eq. 12) of an analysis: A and E as
//! MatrixMarket coordinate files and a JSON map of what each index is.
//!
//! The exported pencil is the one in physical floating-frame coordinates (before the
//! MBC transformation, which is an orthogonal congruence and leaves the spectrum
//! unchanged), with the analysis's included terms.

use crate::analysis::Analysis;
use crate::linalg::Triplets;
use crate::linearize::Include;
use crate::model::Model;
use crate::operating_point::COMPONENT_LABELS;
use crate::system::SecondOrder;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The pencil of one case as file contents.
#[derive(Clone, Debug)]
pub struct PencilExport {
    /// `A` in MatrixMarket coordinate format.
    pub a: String,
    /// `E` in MatrixMarket coordinate format.
    pub e: String,
    /// The index map.
    pub map: PencilMap,
}

/// What index k of the pencil is (row k = equation k, column k = unknown y_k).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IndexInfo {
    pub index: usize,
    /// `position` (z_k), `velocity` (ż_k) or `multiplier` (γ_k).
    pub block: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_index: Option<usize>,
    /// `tx`, `ty`, `tz` (translation, m) or `rx`, `ry`, `rz` (virtual rotation, rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dof: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint: Option<String>,
    /// Constrained component of the joint (joint-frame axes): `tx` … `rz`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub component: Option<&'static str>,
}

/// The JSON map written next to the matrices.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PencilMap {
    /// Number of structural DOFs n.
    pub n: usize,
    /// Number of multipliers m.
    pub m: usize,
    /// Size 2n + m.
    pub size: usize,
    pub layout: &'static str,
    pub coordinates: &'static str,
    pub indices: Vec<IndexInfo>,
}

const LAYOUT: &str = "y = [z; ż; γ]. Index k < n is the coordinate z_k, n ≤ k < 2n the rate ż_(k−n), 2n ≤ k the multiplier γ_(k−2n); row k of A and E is the kinematic equation of z_k (k < n), the dynamic equation of DOF k−n (n ≤ k < 2n) or constraint k−2n. E = diag(I, M, 0), A = [0 I 0; −K −R −C_qᵀ; −C_q 0 0]. MatrixMarket indices are 1-based (index k here is line k+1).";
const COORDINATES: &str = "Floating-frame coordinates at the operating point: the hub's translations (inertial, m) and virtual rotations (hub frame, rad); every other body's position relative to the hub in its blade frame H_i (span, chord, axis; m) and its own virtual rotations (body frame, rad).";

/// A file-name-safe short form of a label (lower-case ASCII letters and digits,
/// other runs of characters as `-`, at most 40 characters).
pub fn slug(s: &str) -> String {
    let mut out = String::new();
    for ch in s.chars() {
        if ch.is_ascii_alphanumeric() {
            out.push(ch.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
        if out.len() >= 40 {
            break;
        }
    }
    out.trim_end_matches('-').to_string()
}

/// The file stem of the pencil files of row `row` (case `case`, result `r`):
/// `rowNNN_caseC_<subcase>[_<parameter>-<value>]`, the swept value in at most six
/// significant digits ([`crate::math::short`]: `1e-300`, `2.61799`), so that names
/// stay short and stable.
pub fn export_stem(row: usize, case: usize, r: &super::CaseResult) -> String {
    let mut stem = format!("row{row:03}_case{case}_{}", slug(&r.subcase));
    if let Some(s) = &r.sweep {
        stem.push_str(&format!("_{}-{}", s.parameter, crate::math::short(s.value)));
    }
    stem
}

/// MatrixMarket coordinate text of `t` (duplicates summed, zeros dropped).
pub fn matrix_market(t: &Triplets, comment: &str) -> String {
    let mut sum: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    for &(r, c, v) in &t.entries {
        *sum.entry((c, r)).or_insert(0.0) += v;
    }
    sum.retain(|_, v| *v != 0.0);
    let mut s = String::from("%%MatrixMarket matrix coordinate real general\n");
    for line in comment.lines() {
        let _ = writeln!(s, "% {line}");
    }
    let _ = writeln!(s, "{} {} {}", t.nrows, t.ncols, sum.len());
    for ((c, r), v) in sum {
        let _ = writeln!(s, "{} {} {v:e}", r + 1, c + 1);
    }
    s
}

/// The pencil of an analysis of `model` with the included terms.
pub fn pencil(model: &Model, a: &Analysis, include: &Include) -> PencilExport {
    let so = SecondOrder {
        mass: a.terms.mass.clone(),
        damping: a.terms.damping(include),
        stiffness: a.terms.stiffness(include),
        cq: a.terms.cq.clone(),
    };
    let (am, em) = so.descriptor();
    let n = so.n();
    let m = so.m();
    let mut indices = Vec::with_capacity(2 * n + m);
    for (block, base) in [("position", 0), ("velocity", n)] {
        for k in 0..n {
            let b = k / 6;
            indices.push(IndexInfo {
                index: base + k,
                block,
                body: model.bodies.get(b).map(|x| x.name.clone()),
                body_index: Some(b),
                dof: Some(COMPONENT_LABELS[k % 6]),
                joint: None,
                component: None,
            });
        }
    }
    let mut rows = vec![None; m];
    for aj in &a.op.constraints.list {
        for (i, comp) in aj.mask.components().iter().enumerate() {
            if let Some(r) = rows.get_mut(aj.offset + i) {
                *r = Some((aj.joint.name.clone(), COMPONENT_LABELS[*comp]));
            }
        }
    }
    for (j, r) in rows.into_iter().enumerate() {
        indices.push(IndexInfo {
            index: 2 * n + j,
            block: "multiplier",
            body: None,
            body_index: None,
            dof: None,
            joint: r.as_ref().map(|x| x.0.clone()),
            component: r.map(|x| x.1),
        });
    }
    let note = format!(
        "rotorfrm descriptor pencil E y' = A y, size {} (n = {n}, m = {m}); see the JSON map",
        2 * n + m
    );
    PencilExport {
        a: matrix_market(&am, &format!("A of the {note}")),
        e: matrix_market(&em, &format!("E of the {note}")),
        map: PencilMap {
            n,
            m,
            size: 2 * n + m,
            layout: LAYOUT,
            coordinates: COORDINATES,
            indices,
        },
    }
}
