//! Constraint terms: the Jacobian `C_q` and the tangent stiffness of constraints
//! `K_c = ∂(C_qᵀγ)/∂q` (Sec. 2.2), both mapped through the floating frame
//! (`C_q B`, `Bᵀ K_c B`).

use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::linalg::Triplets;
use crate::model::joint::{DofMask, Endpoint, Joint, JointFrame, Pose};
use crate::model::Model;
use faer::Mat;

/// A joint with the components it constrains in this analysis and its first
/// multiplier row.
#[derive(Clone, Debug)]
pub struct ActiveJoint {
    pub joint: Joint,
    pub mask: DofMask,
    pub offset: usize,
    /// True for the temporary hub lock added for a model without root joint.
    pub temporary: bool,
}

/// The set of active constraints and their multiplier numbering.
#[derive(Clone, Debug)]
pub struct Constraints {
    pub list: Vec<ActiveJoint>,
    pub count: usize,
}

impl Constraints {
    fn from(list: Vec<(Joint, DofMask, bool)>) -> Self {
        let mut off = 0;
        let list = list
            .into_iter()
            .map(|(joint, mask, temporary)| {
                let a = ActiveJoint {
                    joint,
                    mask,
                    offset: off,
                    temporary,
                };
                off += mask.count();
                a
            })
            .collect();
        Self { list, count: off }
    }

    /// The model's joints as they are (root joint C_R with its released DOFs).
    pub fn of_model(model: &Model) -> Self {
        Self::from(
            model
                .joints
                .iter()
                .map(|j| (j.clone(), j.mask, false))
                .collect(),
        )
    }

    /// The joints with the hub locked: C_R becomes a fixed joint; a model without a
    /// root joint gets a temporary fixed hub–ground joint.
    pub fn locked(model: &Model) -> Self {
        let mut list: Vec<(Joint, DofMask, bool)> = model
            .joints
            .iter()
            .enumerate()
            .map(|(k, j)| {
                if Some(k) == model.root_joint {
                    (j.clone(), DofMask::FIXED, false)
                } else {
                    (j.clone(), j.mask, false)
                }
            })
            .collect();
        if model.root_joint.is_none() {
            let h = model.hub;
            let hub = &model.bodies[h];
            let lock = Joint::fixed(
                "hub lock",
                Endpoint::Body(h),
                Endpoint::Ground,
                JointFrame::identity(),
                JointFrame {
                    offset: hub.position,
                    orientation: hub.orientation,
                },
            );
            list.push((lock, DofMask::FIXED, true));
        }
        Self::from(list)
    }

    /// [`Constraints::locked`] with every joint fixed (hinges and bearings too): the
    /// first stage of releasing an operating point ([`crate::operating_point`]).
    pub fn all_fixed(model: &Model) -> Self {
        let mut c = Self::locked(model);
        let mut off = 0;
        for aj in &mut c.list {
            aj.mask = DofMask::FIXED;
            aj.offset = off;
            off += 6;
        }
        c.count = off;
        c
    }

    /// The same set with the mask of joint `k` replaced (multiplier rows renumbered).
    pub fn with_mask(&self, k: usize, mask: DofMask) -> Self {
        Self::from(
            self.list
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    (
                        a.joint.clone(),
                        if i == k { mask } else { a.mask },
                        a.temporary,
                    )
                })
                .collect(),
        )
    }

    /// Bodies of a joint (ground excluded).
    pub fn bodies(j: &Joint) -> Vec<usize> {
        [j.a, j.b]
            .iter()
            .filter_map(|e| {
                if let Endpoint::Body(k) = e {
                    Some(*k)
                } else {
                    None
                }
            })
            .collect()
    }

    fn pose(state: &State, e: Endpoint) -> Pose {
        match e {
            Endpoint::Body(k) => Pose {
                x: state.x[k],
                r: state.r[k],
            },
            Endpoint::Ground => Pose::ground(),
        }
    }

    /// Original-basis rows (12 columns) restricted to the joint's bodies (6 per body).
    fn local_rows(aj: &ActiveJoint, state: &State) -> (Vec<usize>, Vec<f64>, Vec<Vec<f64>>) {
        let j = &aj.joint;
        let e = j.evaluate(&Self::pose(state, j.a), &Self::pose(state, j.b), &aj.mask);
        let bodies = Self::bodies(j);
        let rows =
            e.cq.iter()
                .map(|row| {
                    let mut r = vec![];
                    if matches!(j.a, Endpoint::Body(_)) {
                        r.extend((0..6).map(|i| row[i]));
                    }
                    if matches!(j.b, Endpoint::Body(_)) {
                        r.extend((6..12).map(|i| row[i]));
                    }
                    r
                })
                .collect();
        (bodies, e.c, rows)
    }

    /// Constraint values C(q).
    pub fn values(&self, state: &State) -> Vec<f64> {
        let mut out = vec![0.0; self.count];
        for aj in &self.list {
            let (_, c, _) = Self::local_rows(aj, state);
            out[aj.offset..aj.offset + c.len()].copy_from_slice(&c);
        }
        out
    }

    /// `C_q B` (count × n).
    pub fn jacobian(&self, ff: &FloatingFrame, state: &State, n: usize) -> Triplets {
        let mut t = Triplets::new(self.count, n);
        for aj in &self.list {
            let (bodies, _, rows) = Self::local_rows(aj, state);
            for (i, row) in rows.iter().enumerate() {
                ff.project_row(&bodies, row, aj.offset + i, &mut t);
            }
        }
        t
    }

    /// Generalized constraint force `Bᵀ C_qᵀ γ` (frozen B) added to `out`.
    pub fn force(&self, ff: &FloatingFrame, state: &State, gamma: &[f64], out: &mut [f64]) {
        for aj in &self.list {
            let (bodies, _, rows) = Self::local_rows(aj, state);
            let mut f = vec![0.0; 6 * bodies.len()];
            for (i, row) in rows.iter().enumerate() {
                for (fk, rk) in f.iter_mut().zip(row) {
                    *fk += rk * gamma[aj.offset + i];
                }
            }
            ff.project_force(&bodies, &f, out);
        }
    }

    /// `Bᵀ K_c B` (n × n) for multipliers `gamma`.
    pub fn kc(&self, ff: &FloatingFrame, state: &State, gamma: &[f64], n: usize) -> Triplets {
        let mut t = Triplets::new(n, n);
        for aj in &self.list {
            let j = &aj.joint;
            let g = &gamma[aj.offset..aj.offset + aj.mask.count()];
            let k12 = j.kc(
                &Self::pose(state, j.a),
                &Self::pose(state, j.b),
                &aj.mask,
                g,
            );
            let mut idx = vec![];
            if matches!(j.a, Endpoint::Body(_)) {
                idx.extend(0..6);
            }
            if matches!(j.b, Endpoint::Body(_)) {
                idx.extend(6..12);
            }
            let k = Mat::<f64>::from_fn(idx.len(), idx.len(), |r, c| k12[(idx[r], idx[c])]);
            ff.project_matrix(&Self::bodies(j), &k, &mut t);
        }
        t
    }
}
