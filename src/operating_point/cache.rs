//! Reuse of solved operating points between the analyses of one run.
//!
//! The operating point depends only on the model (as the formulation sees it) and
//! the Newton parameters, not on the terms a case includes nor on the K_g length of
//! its linearization: the cases of a paper table at one speed, or the curves of a
//! sweep that differ only in their linearization, solve the same Newton problem.
//! [`OperatingPointCache`] solves it once and hands out copies; a copy is bitwise
//! the point a fresh [`super::solve`] computes (the key is the exact model), so
//! every result is the same with or without the cache, and for any thread count.
//!
//! The key is the model's `Debug` text (every field, floats in their shortest
//! round-trip form: equal texts ⇔ bitwise-equal models) with the Newton parameters.
//! The cache stores at most [`MAX_CACHED_DOFS`] DOFs in all (then it only solves),
//! so a large sweep of a finely meshed rotor cannot grow it without bound. Failed
//! solves are not stored (their error is computed again).

use super::{solve, NewtonParams, OperatingPoint, OperatingPointError};
use crate::model::Model;
use std::collections::HashMap;
use std::sync::Mutex;

/// Largest number of DOFs (summed over the stored points) kept by one cache: ~2
/// million DOFs, a few hundred MB at most (state, multipliers and constraints).
pub const MAX_CACHED_DOFS: usize = 2_000_000;

/// Solved operating points of one run, shared by its worker threads.
#[derive(Default)]
pub struct OperatingPointCache {
    inner: Mutex<Stored>,
}

#[derive(Default)]
struct Stored {
    points: HashMap<String, OperatingPoint>,
    dofs: usize,
    hits: usize,
    solves: usize,
}

/// Counts of a cache's use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Points handed out from the cache.
    pub hits: usize,
    /// Points solved (stored or not).
    pub solves: usize,
}

fn key(model: &Model, params: &NewtonParams) -> String {
    format!("{params:?}|{model:?}")
}

impl OperatingPointCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// [`super::solve`]`(model, params)`, from the cache when the same model and
    /// parameters were solved before. Two threads asking for the same new point
    /// at the same time both solve it (with the same result).
    pub fn solve(
        &self,
        model: &Model,
        params: &NewtonParams,
    ) -> Result<OperatingPoint, OperatingPointError> {
        let k = key(model, params);
        {
            let mut s = self.lock();
            if let Some(op) = s.points.get(&k).cloned() {
                s.hits += 1;
                return Ok(op);
            }
        }
        let op = solve(model, params)?;
        let mut s = self.lock();
        s.solves += 1;
        let dofs = model.dof_count();
        if s.dofs + dofs <= MAX_CACHED_DOFS && !s.points.contains_key(&k) {
            s.dofs += dofs;
            s.points.insert(k, op.clone());
        }
        Ok(op)
    }

    /// How often the cache answered and how often it solved.
    pub fn stats(&self) -> CacheStats {
        let s = self.lock();
        CacheStats {
            hits: s.hits,
            solves: s.solves,
        }
    }

    /// The lock; a panic in another thread while it held the lock leaves only
    /// complete entries behind (insertions are single calls), so the data stay usable.
    fn lock(&self) -> std::sync::MutexGuard<'_, Stored> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rotor::RootFreedom;
    use crate::model::samples;

    /// A cached point is bitwise the point a fresh solve gives, a changed model is
    /// solved again, and the counts say which happened.
    #[test]
    fn cached_points_are_the_fresh_points_and_keys_are_exact() {
        let model = samples::paper_flexible_rotor(
            RootFreedom::XAxis,
            std::f64::consts::PI,
            samples::PaperLoads::Follower.blade_loads(1.0),
        )
        .unwrap();
        let params = NewtonParams::default();
        let cache = OperatingPointCache::new();
        let fresh = solve(&model, &params).unwrap();
        let a = cache.solve(&model, &params).unwrap();
        let b = cache.solve(&model, &params).unwrap();
        assert_eq!(cache.stats(), CacheStats { hits: 1, solves: 1 });
        for op in [&a, &b] {
            assert_eq!(format!("{:?}", op.state), format!("{:?}", fresh.state));
            assert_eq!(op.gamma, fresh.gamma);
            assert_eq!(op.newton, fresh.newton);
            assert_eq!(op.released, fresh.released);
        }
        // the smallest change of the speed is another model
        let mut faster = model.clone();
        faster.spin.x = f64::from_bits(faster.spin.x.to_bits() + 1);
        let c = cache.solve(&faster, &params).unwrap();
        assert_eq!(cache.stats(), CacheStats { hits: 1, solves: 2 });
        let c_fresh = solve(&faster, &params).unwrap();
        assert_eq!(format!("{:?}", c.state), format!("{:?}", c_fresh.state));
        // other Newton parameters are another key too
        let loose = NewtonParams {
            tolerance: 1e-8,
            ..params
        };
        cache.solve(&model, &loose).unwrap();
        assert_eq!(cache.stats(), CacheStats { hits: 1, solves: 3 });
    }
}
