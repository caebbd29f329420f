//! The search space of the planner (docs/model.md section 7): contact placement on the
//! object's shape (for a beam: each contact's axial position and side, the beam's own
//! chart; for any other shape: a region of its surface), joint-gain scales and the
//! squeeze intensity, each within a user-given range. A typed value, built in code or
//! read from a scenario's `[search]` table by [`crate::io::search_space`] (the planner
//! reads no file).
//!
//! Contacts not listed, and listed contacts without a range, keep the scenario's
//! placement. A range whose ends are equal fixes that parameter.
//!
//! Here: [`SearchSpace`] itself, its defaults and what it offers callers (the design at
//! a point of the unit cube, the global phase's designs). The ranges it is made of are
//! in `ranges.rs`, its check against a scenario and the layout of its dimensions in
//! `resolve.rs`, and the unit cube's coordinates with their map to a design in
//! `unit_cube.rs`.

mod ranges;
mod resolve;
mod unit_cube;

pub use ranges::{ContactRange, GainMode, Interval, PoseRange};
pub(crate) use unit_cube::Resolved;

use serde::Serialize;

use super::Design;
use crate::error::{Error, Result, Source};
use crate::io::Scenario;

/// The planner's search space. Build it in code, or from a scenario's `[search]` table
/// ([`crate::io::search_space`], also [`SearchSpace::from_scenario`]);
/// [`super::Planner`] validates it against the scenario either way.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchSpace {
    /// Candidates evaluated in all, global sampling and refinement together (> 0).
    pub budget: usize,
    /// Seed of the quasi-random sequence.
    pub seed: u64,
    /// Squeeze intensity lambda (N): the push of the finger that pushes hardest.
    pub lambda: Interval,
    /// Factor on the scenario's servo gains (dimensionless, > 0), sampled log-uniformly.
    pub gain_scale: Interval,
    /// One factor per finger, or one per joint.
    pub gains: GainMode,
    /// Fraction of the budget spent on local refinement of the best candidates, in
    /// [0, 1).
    pub refine: f64,
    /// Placement ranges of contacts.
    pub contacts: Vec<ContactRange>,
    /// The range of the object's pose in the hand, `None`: the scenario's pose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object_pose: Option<PoseRange>,
}

/// The range a gain scale may take: a million times softer or stiffer than the
/// scenario's servos is already far outside any hand.
pub const GAIN_SCALE_RANGE: (f64, f64) = (1e-6, 1e6);

/// Default budget when `[search]` does not give one.
pub const DEFAULT_BUDGET: usize = 1000;
/// Default refinement fraction.
pub const DEFAULT_REFINE: f64 = 0.2;

impl SearchSpace {
    /// The trivial space of a scenario: nothing varies (its squeeze and gains).
    pub fn fixed(scenario: &Scenario) -> Self {
        SearchSpace {
            budget: DEFAULT_BUDGET,
            seed: 0,
            lambda: Interval::fixed(scenario.squeeze.lambda),
            gain_scale: Interval::fixed(1.0),
            gains: GainMode::PerFinger,
            refine: DEFAULT_REFINE,
            contacts: Vec::new(),
            object_pose: None,
        }
    }

    /// The space of the scenario's `[search]` table: [`crate::io::search_space`] (the
    /// file is read by io; kept here for callers of the planner's API). Errors name the
    /// scenario file and the field.
    pub fn from_scenario(scenario: &Scenario) -> Result<Self> {
        crate::io::search_space(scenario)
    }

    /// Check the space against `scenario`; errors name `origin` and the field as it is
    /// spelled in a `[search]` table (`search.contact[1].x`, ...).
    pub fn check(&self, scenario: &Scenario, origin: &Source) -> Result<()> {
        self.resolve(scenario, origin).map(|_| ())
    }

    /// The design at a point `u` of the unit cube (continuous coordinates first, then
    /// one per contact with a choice of sides), for pipelines that drive their own
    /// sampling. Errors as [`SearchSpace::from_scenario`] (fields named as in a
    /// `[search]` table, origin: the API), or when `u` has the wrong length.
    pub fn design_at(&self, scenario: &Scenario, u: &[f64]) -> Result<Design> {
        let r = self.resolve(scenario, &Source::Api)?;
        if u.len() != r.dim() {
            return Err(Error::input(
                Source::Api,
                "u",
                format!("expected {} coordinates, got {}", r.dim(), u.len()),
            ));
        }
        Ok(r.design(scenario, u))
    }

    /// The first `n` designs of the global phase for `seed`, in the order the planner
    /// evaluates them (point i of the scrambled Halton sequence mapped by
    /// [`SearchSpace::design_at`]).
    pub fn global_designs(&self, scenario: &Scenario, seed: u64, n: usize) -> Result<Vec<Design>> {
        let r = self.resolve(scenario, &Source::Api)?;
        let h = super::halton::ScrambledHalton::new(r.dim(), seed);
        let mut u = vec![0.0; r.dim()];
        Ok((0..n)
            .map(|i| {
                h.point(i as u64, &mut u);
                r.design(scenario, &u)
            })
            .collect())
    }

    /// The number of coordinates of the unit cube the space maps (see
    /// [`SearchSpace::design_at`]).
    pub fn dim(&self, scenario: &Scenario) -> Result<usize> {
        Ok(self.resolve(scenario, &Source::Api)?.dim())
    }
}
