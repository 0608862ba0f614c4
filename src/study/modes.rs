//! The `[modes]` table (and a case's `modes` table): which modes a study reports and
//! the sparse solver computes — the first `count` (a conjugate pair once) and/or every
//! mode up to `max_frequency_hz`. Feeds [`crate::modal::ModeLimit`] (mode tables,
//! Campbell lines) and [`crate::analysis::AnalysisOptions::modes`] (the sparse
//! lowest-modes solver, asked for the widened limit so that tracking along a sweep
//! sees modes entering the window).

use super::StudyError;
use crate::eigen::sparse::lowest::LowestRequest;
use crate::math::Short;
use crate::modal::ModeLimit;
use serde::{Deserialize, Serialize};

/// Largest `modes.count`.
pub const MAX_MODE_COUNT: usize = 2000;

/// Largest `modes.max_frequency_hz` [Hz].
pub const MAX_FREQUENCY_HZ: f64 = 1e6;

/// `[modes]`: both optional; neither: the first 20 modes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ModesSpec {
    /// The first `count` modes by |λ| (1 … 2000).
    #[serde(default)]
    pub count: Option<usize>,
    /// Every mode with frequency up to this [Hz] (> 0, ≤ 1e6).
    #[serde(default)]
    pub max_frequency_hz: Option<f64>,
}

impl ModesSpec {
    /// Checks the given fields; errors name `{prefix}.{field}`.
    pub fn validate(&self, prefix: &str) -> Result<(), StudyError> {
        let bad = |f: &str, rule: String| {
            Err(StudyError::Invalid {
                field: format!("{prefix}.{f}"),
                rule,
            })
        };
        if let Some(c) = self.count {
            if !(1..=MAX_MODE_COUNT).contains(&c) {
                return bad(
                    "count",
                    format!("must be a whole number from 1 to {MAX_MODE_COUNT}, got {c}"),
                );
            }
        }
        if let Some(f) = self.max_frequency_hz {
            if !(f > 0.0 && f <= MAX_FREQUENCY_HZ) {
                return bad(
                    "max_frequency_hz",
                    format!(
                        "must be > 0 and ≤ {} Hz, got {}",
                        Short(MAX_FREQUENCY_HZ),
                        Short(f)
                    ),
                );
            }
        }
        Ok(())
    }

    /// The display limit.
    pub fn limit(&self) -> ModeLimit {
        match (self.count, self.max_frequency_hz) {
            (None, None) => ModeLimit::default(),
            (count, max_frequency_hz) => ModeLimit {
                count,
                max_frequency_hz,
            },
        }
    }
}

/// What the sparse solver is asked for to show `limit`: the widened limit
/// ([`ModeLimit::widened`]).
pub fn request(limit: &ModeLimit) -> LowestRequest {
    let w = limit.widened();
    LowestRequest {
        count: w.count,
        max_frequency_hz: w.max_frequency_hz,
    }
}
