//! The search space of the planner (docs/model.md section 7): contact placement on the
//! object's shape (for a beam: each contact's axial position and side, the beam's own
//! chart; for any other shape: a region of its surface), joint-gain scales and the
//! squeeze intensity, each within a user-given range. A typed value, built in code or
//! read from a scenario's `[search]` table by [`crate::io::search_space`] (the planner
//! reads no file).
//!
//! Contacts not listed, and listed contacts without a range, keep the scenario's
//! placement. A range whose ends are equal fixes that parameter.

use serde::Serialize;

use std::sync::Arc;

use super::Design;
use crate::error::{Error, Result, Source};
use crate::io::{ObjectSpec, Scenario};
use crate::shape::{PreparedRegion, Region, SurfacePoint, beam_side_name};

/// Serialise beam side angles (rad) by their names (`"+y"`, ...), as a `[search]`
/// table spells them.
fn side_names<S: serde::Serializer>(
    sides: &Option<Vec<f64>>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match sides {
        None => s.serialize_none(),
        Some(v) => s.collect_seq(v.iter().map(|&a| beam_side_name(a).unwrap_or("?"))),
    }
}

/// A closed interval [min, max].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// Lower end.
    pub min: f64,
    /// Upper end (>= min).
    pub max: f64,
}

impl Interval {
    /// [min, max].
    pub fn new(min: f64, max: f64) -> Self {
        Interval { min, max }
    }

    /// A single value.
    pub fn fixed(v: f64) -> Self {
        Interval { min: v, max: v }
    }

    /// Whether the interval has width (so that it is a dimension of the search).
    pub fn varies(&self) -> bool {
        self.max > self.min
    }
}

/// The range of the object's pose in the hand frame W that the planner searches
/// (docs/model.md section 7): a box of positions p_WO (m) and a box of rotation vectors
/// r (rad, in W), `R_WO = exp([r]x) R_WO0` with R_WO0 the scenario's orientation (a
/// rotation about O's origin, along W's axes). Contacts given in O move with the object;
/// reach and collision are checked for each candidate's pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseRange {
    /// Ranges of p_WO along x, y, z of W (m).
    pub position: [Interval; 3],
    /// Ranges of the rotation vector's components along x, y, z of W (rad, each
    /// within [-pi, pi]).
    pub rotation: [Interval; 3],
}

impl PoseRange {
    /// The fixed pose of `scenario` (nothing varies): its position, no rotation.
    pub fn fixed(scenario: &Scenario) -> Self {
        let p = scenario.x_wo.translation.vector;
        PoseRange {
            position: [
                Interval::fixed(p.x),
                Interval::fixed(p.y),
                Interval::fixed(p.z),
            ],
            rotation: [Interval::fixed(0.0); 3],
        }
    }

    /// X_WO at position `p` (m) and rotation vector `r` (rad) about the orientation of
    /// `x_wo0`.
    pub fn pose(
        x_wo0: &nalgebra::Isometry3<f64>,
        p: [f64; 3],
        r: [f64; 3],
    ) -> nalgebra::Isometry3<f64> {
        let rot = if r == [0.0; 3] {
            x_wo0.rotation
        } else {
            nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::from(r)) * x_wo0.rotation
        };
        nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(p[0], p[1], p[2]), rot)
    }
}

/// How gain scales are assigned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GainMode {
    /// One scale per finger in contact, on all of its own joints.
    PerFinger,
    /// One scale per joint of every finger in contact.
    PerJoint,
}

/// The placement range of one contact, by finger name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactRange {
    /// The finger whose contact this is (a finger of the scenario's contacts).
    pub finger: String,
    /// Beam: axial interval in O (m); `None` keeps the scenario's x.
    pub x: Option<Interval>,
    /// Beam: the sides allowed, as [`SurfacePoint::Side`] angles of the beam (rad, one
    /// of [`crate::shape::BEAM_SIDES`]: +y 0, -y pi, +z pi/2, -z -pi/2); `None` keeps
    /// the scenario's side. Serialised by name.
    #[serde(serialize_with = "side_names")]
    pub sides: Option<Vec<f64>>,
    /// An object with a shape (not a beam): the region of its surface the contact is
    /// sampled in, area-uniformly; `None` keeps the scenario's contact.
    pub region: Option<Region>,
}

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

    /// Check the space against `scenario` and lay out its dimensions. Errors name
    /// `origin` and the field as it is spelled in a `[search]` table.
    pub(crate) fn resolve(&self, scenario: &Scenario, origin: &Source) -> Result<Resolved> {
        let bad = |field: String, msg: String| Error::input(origin.clone(), field, msg);
        if self.budget == 0 {
            return Err(bad(
                "search.budget".into(),
                "must be at least 1 (candidates evaluated in all)".into(),
            ));
        }
        if !(self.refine.is_finite() && (0.0..1.0).contains(&self.refine)) {
            return Err(bad(
                "search.refine".into(),
                format!(
                    "{} must lie in [0, 1): the fraction of the budget spent refining",
                    self.refine
                ),
            ));
        }
        for (name, iv, unit) in [
            ("search.lambda", self.lambda, " N"),
            ("search.gain_scale", self.gain_scale, ""),
        ] {
            check_interval(iv, unit).map_err(|m| bad(name.into(), m))?;
            if iv.min <= 0.0 {
                return Err(bad(
                    name.into(),
                    format!("the range must be positive: min = {}{unit} <= 0", iv.min),
                ));
            }
        }
        // Scales are sampled log-uniformly, min (max / min)^t: a ratio beyond f64 (or a
        // gain of 10^300 N m/rad) would give infinite gains.
        let (lo, hi) = GAIN_SCALE_RANGE;
        if self.gain_scale.min < lo || self.gain_scale.max > hi {
            return Err(bad(
                "search.gain_scale".into(),
                format!(
                    "[{}, {}] must lie within [{lo:e}, {hi:e}] (a factor on the scenario's gains)",
                    self.gain_scale.min, self.gain_scale.max
                ),
            ));
        }
        let model = &scenario.hand.model;
        let n = scenario.fingers.len();
        let beam = match &scenario.object {
            ObjectSpec::Beam { length, .. } => Some(*length),
            _ => None,
        };

        // The scenario's own design.
        let baseline = Design::from_scenario(scenario);

        // Contacts.
        let mut x_range: Vec<Option<Interval>> = vec![None; n];
        let mut sides: Vec<Option<Vec<f64>>> = vec![None; n];
        let mut seen = vec![None; n];
        let mut regions: Vec<(usize, Arc<PreparedRegion>)> = Vec::new();
        for (r, c) in self.contacts.iter().enumerate() {
            let field = |f: &str| format!("search.contact[{r}].{f}");
            let k = model.finger_index(&c.finger).ok_or_else(|| {
                let names: Vec<&str> = model.fingers.iter().map(|f| f.name.as_str()).collect();
                bad(
                    field("finger"),
                    format!("unknown finger '{}': the hand has {names:?}", c.finger),
                )
            })?;
            let i = scenario
                .fingers
                .iter()
                .position(|&f| f == k)
                .ok_or_else(|| {
                    bad(
                        field("finger"),
                        format!(
                            "finger '{}' has no contact in this scenario (only contacts of [[contact]] can be moved)",
                            c.finger
                        ),
                    )
                })?;
            if let Some(prev) = seen[i] {
                return Err(bad(
                    field("finger"),
                    format!(
                        "finger '{}' is listed twice (also search.contact[{prev}])",
                        c.finger
                    ),
                ));
            }
            seen[i] = Some(r);
            if let Some(region) = &c.region {
                let shape = match (&scenario.shape, beam) {
                    (Some(sh), None) => sh,
                    (_, Some(_)) => {
                        return Err(bad(
                            field("region"),
                            "a beam's contacts are searched by x and sides, not by region".into(),
                        ));
                    }
                    (None, None) => {
                        return Err(bad(
                            field("region"),
                            "the object has no shape (object.shape): its contacts stay where [[contact]] puts them".into(),
                        ));
                    }
                };
                let prepared = PreparedRegion::new(shape, region, origin, &field("region"))?;
                regions.push((i, Arc::new(prepared)));
            }
            let Some(length) = beam else {
                if c.x.is_some() || c.sides.is_some() {
                    let kind = match scenario.object {
                        ObjectSpec::Rigid => "rigid",
                        _ => "matrix",
                    };
                    return Err(bad(
                        field(if c.x.is_some() { "x" } else { "sides" }),
                        format!(
                            "x and sides are placement ranges on a beam, not on a {kind} object (give the object a shape and search a region of it)"
                        ),
                    ));
                }
                continue;
            };
            if let Some(iv) = c.x {
                check_interval(iv, " m").map_err(|m| bad(field("x"), m))?;
                let half = 0.5 * length;
                if iv.min < -half || iv.max > half {
                    return Err(bad(
                        field("x"),
                        format!(
                            "[{}, {}] m is off the beam, whose length is {length} m (|x| <= {half})",
                            iv.min, iv.max
                        ),
                    ));
                }
                x_range[i] = Some(iv);
            }
            if let Some(s) = &c.sides {
                if s.is_empty() {
                    return Err(bad(
                        field("sides"),
                        "is empty: give at least one of \"+y\", \"-y\", \"+z\", \"-z\"".into(),
                    ));
                }
                for (a, &side) in s.iter().enumerate() {
                    let Some(name) = beam_side_name(side) else {
                        return Err(bad(
                            format!("search.contact[{r}].sides[{a}]"),
                            format!(
                                "{side} rad is not a side of the beam (+y 0, -y pi, +z pi/2, -z -pi/2)"
                            ),
                        ));
                    };
                    if s[..a].iter().any(|&b| beam_side_name(b) == Some(name)) {
                        return Err(bad(
                            format!("search.contact[{r}].sides[{a}]"),
                            format!("side \"{name}\" is listed twice"),
                        ));
                    }
                }
                sides[i] = Some(s.clone());
            }
        }

        // Dimensions: continuous first (they get the low Halton bases), then discrete.
        let mut continuous = Vec::new();
        let mut discrete = Vec::new();
        for slot in 0..regions.len() {
            for axis in 0..2 {
                continuous.push(Dim::Surface { slot, axis });
            }
        }
        for i in 0..n {
            if let Some(iv) = x_range[i].filter(Interval::varies) {
                continuous.push(Dim::X { contact: i, iv });
            }
        }
        let mut gain_groups = Vec::new();
        for &k in &scenario.fingers {
            let f = &model.fingers[k];
            match self.gains {
                GainMode::PerFinger => gain_groups.push(GainGroup {
                    vars: f.own_vars.clone(),
                }),
                GainMode::PerJoint => {
                    for &v in &f.own_vars {
                        gain_groups.push(GainGroup { vars: vec![v] });
                    }
                }
            }
        }
        if self.gain_scale.varies() {
            for g in 0..gain_groups.len() {
                continuous.push(Dim::Gain {
                    group: g,
                    iv: self.gain_scale,
                });
            }
        }
        if self.lambda.varies() {
            continuous.push(Dim::Lambda { iv: self.lambda });
        }
        if let Some(pr) = &self.object_pose {
            let names = ["x", "y", "z", "rx", "ry", "rz"];
            for (axis, iv) in pr.position.iter().chain(&pr.rotation).enumerate() {
                let field = format!("search.object_pose.{}", names[axis]);
                let unit = if axis < 3 { " m" } else { " rad" };
                if iv.min > iv.max {
                    return Err(bad(
                        field,
                        format!(
                            "the range is empty: min = {}{unit} > max = {}{unit}",
                            iv.min, iv.max
                        ),
                    ));
                }
                check_interval(*iv, unit).map_err(|m| bad(field.clone(), m))?;
                if axis >= 3 && (iv.min < -std::f64::consts::PI || iv.max > std::f64::consts::PI) {
                    return Err(bad(
                        field,
                        format!(
                            "[{}, {}] rad must lie within [-pi, pi] (a rotation vector component)",
                            iv.min, iv.max
                        ),
                    ));
                }
                if iv.varies() {
                    continuous.push(Dim::Pose { axis, iv: *iv });
                }
            }
        }
        for (i, s) in sides.iter().enumerate() {
            if let Some(s) = s.as_ref().filter(|s| s.len() > 1) {
                discrete.push(Dim::Side {
                    contact: i,
                    sides: s.clone(),
                });
            }
        }

        // The design at the fixed values: fixed sides and x, the lower end of fixed
        // ranges (min == max), the scenario's gains scaled by a fixed scale.
        let mut base = baseline;
        for i in 0..n {
            if let super::Placement::Surface {
                point: SurfacePoint::Side { angle, h },
            } = &mut base.placements[i]
                && beam.is_some()
            {
                if let Some(iv) = x_range[i] {
                    *h = iv.min;
                }
                if let Some(s) = &sides[i] {
                    *angle = s[0];
                }
            }
        }
        for v in 0..base.kp.len() {
            if gain_groups.iter().any(|g| g.vars.contains(&v)) {
                base.kp[v] = scenario.kp[v] * self.gain_scale.min;
            }
        }
        base.lambda = self.lambda.min;
        if let Some(pr) = &self.object_pose {
            let lo = |iv: &[Interval; 3]| [iv[0].min, iv[1].min, iv[2].min];
            base.x_wo = PoseRange::pose(&scenario.x_wo, lo(&pr.position), lo(&pr.rotation));
        }
        Ok(Resolved {
            pose: self.object_pose,
            continuous,
            discrete,
            gain_groups,
            regions,
            base,
        })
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

fn check_interval(iv: Interval, unit: &str) -> std::result::Result<(), String> {
    if !(iv.min.is_finite() && iv.max.is_finite()) {
        return Err(format!("[{}, {}]{unit} must be finite", iv.min, iv.max));
    }
    if iv.min > iv.max {
        return Err(format!(
            "the range is inverted: min = {}{unit} > max = {}{unit}",
            iv.min, iv.max
        ));
    }
    Ok(())
}

/// One coordinate of the unit cube.
#[derive(Debug, Clone)]
pub(crate) enum Dim {
    /// Axial position of a beam contact, uniform in the interval (m).
    X { contact: usize, iv: Interval },
    /// Scale of a gain group, log-uniform in the interval.
    Gain { group: usize, iv: Interval },
    /// Squeeze intensity, uniform in the interval (N).
    Lambda { iv: Interval },
    /// The side of a beam contact, one of `sides` (beam side angles, rad; the
    /// coordinate is split in equal parts).
    Side { contact: usize, sides: Vec<f64> },
    /// Coordinate `axis` of the object's pose (0-2: p_WO along x, y, z of W, m; 3-5:
    /// the rotation vector's components, rad), uniform in the interval.
    Pose { axis: usize, iv: Interval },
    /// Chart coordinate `axis` (0 or 1) of search region `slot` ([`Resolved::regions`]):
    /// the unit square maps area-uniformly onto the region.
    Surface { slot: usize, axis: usize },
}

/// Joint variables that share one gain scale.
#[derive(Debug, Clone)]
pub(crate) struct GainGroup {
    pub vars: Vec<usize>,
}

/// A space checked against its scenario, with its dimensions laid out.
#[derive(Debug, Clone)]
pub(crate) struct Resolved {
    pub continuous: Vec<Dim>,
    pub discrete: Vec<Dim>,
    pub gain_groups: Vec<GainGroup>,
    /// The search regions: the contact each places, and the region prepared on the
    /// scenario's shape.
    pub regions: Vec<(usize, Arc<PreparedRegion>)>,
    /// The design with every varying parameter at its lower end.
    pub base: Design,
    /// The object's pose range, when searched.
    pub pose: Option<PoseRange>,
}

impl Resolved {
    pub fn dim(&self) -> usize {
        self.continuous.len() + self.discrete.len()
    }

    /// Whether any coordinate moves a contact (an axial position or a side): if none
    /// does, every candidate has the contacts of `base`.
    pub fn placement_varies(&self) -> bool {
        self.continuous.iter().chain(&self.discrete).any(|d| {
            matches!(
                d,
                Dim::X { .. } | Dim::Side { .. } | Dim::Surface { .. } | Dim::Pose { .. }
            )
        })
    }

    /// The design at the unit-cube point `u` (continuous, then discrete coordinates).
    pub fn design(&self, scenario: &Scenario, u: &[f64]) -> Design {
        let mut d = self.base.clone();
        let mut chart = vec![[0.0; 2]; self.regions.len()];
        let mut pose = self.pose.map(|pr| {
            let lo = |iv: &[Interval; 3]| [iv[0].min, iv[1].min, iv[2].min];
            (lo(&pr.position), lo(&pr.rotation))
        });
        for (dim, &t) in self.continuous.iter().chain(&self.discrete).zip(u) {
            let t = t.clamp(0.0, 1.0);
            match dim {
                Dim::Surface { slot, axis } => chart[*slot][*axis] = t,
                Dim::Pose { axis, iv } => {
                    if let Some((p, r)) = &mut pose {
                        let v = iv.min + t * (iv.max - iv.min);
                        if *axis < 3 {
                            p[*axis] = v;
                        } else {
                            r[*axis - 3] = v;
                        }
                    }
                }
                Dim::X { contact, iv } => {
                    if let super::Placement::Surface {
                        point: SurfacePoint::Side { h, .. },
                    } = &mut d.placements[*contact]
                    {
                        *h = iv.min + t * (iv.max - iv.min);
                    }
                }
                Dim::Gain { group, iv } => {
                    let s = iv.min * (iv.max / iv.min).powf(t);
                    for &v in &self.gain_groups[*group].vars {
                        d.kp[v] = scenario.kp[v] * s;
                    }
                }
                Dim::Lambda { iv } => d.lambda = iv.min + t * (iv.max - iv.min),
                Dim::Side { contact, sides } => {
                    let k = ((t * sides.len() as f64) as usize).min(sides.len() - 1);
                    if let super::Placement::Surface {
                        point: SurfacePoint::Side { angle, .. },
                    } = &mut d.placements[*contact]
                    {
                        *angle = sides[k];
                    }
                }
            }
        }
        if let Some((p, r)) = pose {
            d.x_wo = PoseRange::pose(&scenario.x_wo, p, r);
        }
        if let Some(shape) = &scenario.shape {
            for ((contact, region), s) in self.regions.iter().zip(&chart) {
                d.placements[*contact] = super::Placement::Surface {
                    point: region.sample(shape, *s),
                };
            }
        }
        d
    }
}
