//! The search space of the planner (docs/model.md section 7): contact placement on a beam,
//! joint-gain scales and the squeeze intensity, each within a user-given range, read
//! from a scenario's `[search]` table (TOML, SI units):
//!
//! ```toml
//! [search]
//! budget = 5000               # candidates evaluated in all (> 0)
//! seed = 1                    # integer >= 0
//! lambda = [5.0, 40.0]        # squeeze range, N (0 < min <= max); default: the scenario's
//! gain_scale = [0.5, 2.0]     # factor on the scenario's gains (0 < min <= max); default [1, 1]
//! gains = "per_finger"        # or "per_joint": one scale per finger in contact, or per joint
//! refine = 0.2                # fraction of the budget for local refinement (0 <= refine < 1)
//! [[search.contact]]          # per contact of the scenario, by finger name
//! finger = "f2"
//! x = [-0.14, -0.06]          # beam: axial interval in O, m (|x| <= length / 2)
//! sides = ["-y"]              # beam: allowed sides ("+y", "-y", "+z", "-z": outward normal in O)
//! ```
//!
//! Contacts not listed, and listed contacts without `x` or `sides`, keep the scenario's
//! placement. A range whose ends are equal fixes that parameter. Every field is
//! optional: `budget` defaults to 1000, `seed` to 0, `lambda` to the scenario's squeeze,
//! `gain_scale` to [1, 1] (the scenario's gains), `gains` to "per_finger", `refine` to
//! 0.2. Unknown fields are errors.

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use super::Design;
use crate::error::{Error, Result, Source};
use crate::grasp::contact_frame;
use crate::io::{ObjectSpec, Scenario};

/// Which side of a beam a contact touches: the outward normal of the touched surface,
/// in O (the finger pushes along the opposite direction, the contact frame's z).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Side {
    /// The surface whose outward normal is +y of O.
    #[serde(rename = "+y")]
    PlusY,
    /// Outward normal -y of O.
    #[serde(rename = "-y")]
    MinusY,
    /// Outward normal +z of O.
    #[serde(rename = "+z")]
    PlusZ,
    /// Outward normal -z of O.
    #[serde(rename = "-z")]
    MinusZ,
}

impl Side {
    /// The four sides.
    pub const ALL: [Side; 4] = [Side::PlusY, Side::MinusY, Side::PlusZ, Side::MinusZ];

    /// Parse `"+y"`, `"-y"`, `"+z"` or `"-z"`.
    pub fn parse(s: &str) -> Option<Side> {
        Side::ALL.into_iter().find(|side| side.name() == s)
    }

    /// `"+y"`, `"-y"`, `"+z"` or `"-z"`.
    pub fn name(self) -> &'static str {
        match self {
            Side::PlusY => "+y",
            Side::MinusY => "-y",
            Side::PlusZ => "+z",
            Side::MinusZ => "-z",
        }
    }

    /// The outward unit normal of the side, in O.
    pub fn outward(self) -> Vector3<f64> {
        match self {
            Side::PlusY => Vector3::y(),
            Side::MinusY => -Vector3::y(),
            Side::PlusZ => Vector3::z(),
            Side::MinusZ => -Vector3::z(),
        }
    }

    /// The side whose inward normal (a contact frame's z, in O) is `z_oc`, if any.
    pub fn of_inward(z_oc: &Vector3<f64>) -> Option<Side> {
        Side::ALL
            .into_iter()
            .find(|s| (s.outward() + z_oc).norm() < 1e-9)
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The undeformed contact frame X0_OC of a beam contact at axial position `x` (m, in
/// O) on `side`, for a beam of radius `radius` (m): origin on the surface, z = inward
/// normal, x along the beam axis. The same construction as the scenario loader's
/// (`tests/planner.rs` checks that they agree bit for bit).
pub fn beam_contact_frame(x: f64, side: Side, radius: f64) -> nalgebra::Isometry3<f64> {
    let out = side.outward();
    contact_frame(
        Point3::from(Vector3::new(x, 0.0, 0.0) + out * radius),
        &-out,
        &Vector3::x(),
    )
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
    /// Beam: the sides allowed; `None` keeps the scenario's side.
    pub sides: Option<Vec<Side>>,
}

/// The planner's search space. Build it with [`SearchSpace::from_scenario`] (the
/// scenario's `[search]` table), or in code; [`super::Planner`] validates it against
/// the scenario either way.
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
    /// Placement ranges of contacts (a beam only).
    pub contacts: Vec<ContactRange>,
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
        }
    }

    /// The space of the scenario's `[search]` table; errors name the scenario file and
    /// the field (`search.lambda`, `search.contact[1].x`, ...).
    pub fn from_scenario(scenario: &Scenario) -> Result<Self> {
        let src = Source::File(scenario.path.clone());
        let table = scenario.search.as_ref().ok_or_else(|| {
            Error::input(
                src.clone(),
                "search",
                "the scenario has no [search] table: the planner needs the ranges to search",
            )
        })?;
        let space = parse(scenario, table, &src)?;
        space.resolve(scenario, &src)?;
        Ok(space)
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
        let mut sides: Vec<Option<Vec<Side>>> = vec![None; n];
        let mut seen = vec![None; n];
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
            let Some(length) = beam else {
                if c.x.is_some() || c.sides.is_some() {
                    let kind = match scenario.object {
                        ObjectSpec::Rigid => "rigid",
                        _ => "matrix",
                    };
                    return Err(bad(
                        field(if c.x.is_some() { "x" } else { "sides" }),
                        format!(
                            "placement ranges are supported on a beam only, not on a {kind} object (its contacts stay where [[contact]] puts them)"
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
                for (a, side) in s.iter().enumerate() {
                    if s[..a].contains(side) {
                        return Err(bad(
                            format!("search.contact[{r}].sides[{a}]"),
                            format!("side \"{side}\" is listed twice"),
                        ));
                    }
                }
                sides[i] = Some(s.clone());
            }
        }

        // Dimensions: continuous first (they get the low Halton bases), then discrete.
        let mut continuous = Vec::new();
        let mut discrete = Vec::new();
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
            if let super::Placement::Beam { x, side } = &mut base.placements[i] {
                if let Some(iv) = x_range[i] {
                    *x = iv.min;
                }
                if let Some(s) = &sides[i] {
                    *side = s[0];
                }
            }
        }
        for v in 0..base.kp.len() {
            if gain_groups.iter().any(|g| g.vars.contains(&v)) {
                base.kp[v] = scenario.kp[v] * self.gain_scale.min;
            }
        }
        base.lambda = self.lambda.min;
        Ok(Resolved {
            continuous,
            discrete,
            gain_groups,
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
    /// The side of a beam contact, one of `sides` (coordinate split in equal parts).
    Side { contact: usize, sides: Vec<Side> },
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
    /// The design with every varying parameter at its lower end.
    pub base: Design,
}

impl Resolved {
    pub fn dim(&self) -> usize {
        self.continuous.len() + self.discrete.len()
    }

    /// Whether any coordinate moves a contact (an axial position or a side): if none
    /// does, every candidate has the contacts of `base`.
    pub fn placement_varies(&self) -> bool {
        self.continuous
            .iter()
            .chain(&self.discrete)
            .any(|d| matches!(d, Dim::X { .. } | Dim::Side { .. }))
    }

    /// The design at the unit-cube point `u` (continuous, then discrete coordinates).
    pub fn design(&self, scenario: &Scenario, u: &[f64]) -> Design {
        let mut d = self.base.clone();
        for (dim, &t) in self.continuous.iter().chain(&self.discrete).zip(u) {
            let t = t.clamp(0.0, 1.0);
            match dim {
                Dim::X { contact, iv } => {
                    if let super::Placement::Beam { x, .. } = &mut d.placements[*contact] {
                        *x = iv.min + t * (iv.max - iv.min);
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
                    if let super::Placement::Beam { side, .. } = &mut d.placements[*contact] {
                        *side = sides[k];
                    }
                }
            }
        }
        d
    }
}

// ---------------------------------------------------------------------------------
// Reading the [search] table.

fn parse(scenario: &Scenario, table: &toml::Value, src: &Source) -> Result<SearchSpace> {
    let bad = |field: &str, msg: String| Error::input(src.clone(), field.to_string(), msg);
    let t = table
        .as_table()
        .ok_or_else(|| bad("search", "must be a table ([search])".into()))?;
    let mut space = SearchSpace::fixed(scenario);
    for (key, v) in t {
        let field = format!("search.{key}");
        match key.as_str() {
            "budget" => {
                let b = v
                    .as_integer()
                    .ok_or_else(|| bad(&field, format!("{v} is not an integer")))?;
                if b <= 0 {
                    return Err(bad(
                        &field,
                        format!("{b} must be at least 1 (candidates evaluated in all)"),
                    ));
                }
                space.budget = b as usize;
            }
            "seed" => {
                let s = v
                    .as_integer()
                    .ok_or_else(|| bad(&field, format!("{v} is not an integer")))?;
                if s < 0 {
                    return Err(bad(&field, format!("{s} must be >= 0")));
                }
                space.seed = s as u64;
            }
            "lambda" => space.lambda = interval(v).map_err(|m| bad(&field, m))?,
            "gain_scale" => space.gain_scale = interval(v).map_err(|m| bad(&field, m))?,
            "gains" => {
                space.gains = match v.as_str() {
                    Some("per_finger") => GainMode::PerFinger,
                    Some("per_joint") => GainMode::PerJoint,
                    _ => {
                        return Err(bad(
                            &field,
                            format!("{v} is not \"per_finger\" or \"per_joint\""),
                        ));
                    }
                }
            }
            "refine" => {
                let r = number(v).map_err(|m| bad(&field, m))?;
                space.refine = r;
            }
            "contact" => {
                let list = v.as_array().ok_or_else(|| {
                    bad(
                        &field,
                        "must be an array of tables ([[search.contact]])".into(),
                    )
                })?;
                for (r, c) in list.iter().enumerate() {
                    space.contacts.push(contact(c, r, src)?);
                }
            }
            other => {
                return Err(bad(
                    &field,
                    format!(
                        "unknown field '{other}': expected budget, seed, lambda, gain_scale, gains, refine or contact"
                    ),
                ));
            }
        }
    }
    Ok(space)
}

fn contact(v: &toml::Value, r: usize, src: &Source) -> Result<ContactRange> {
    let bad = |f: &str, msg: String| {
        let field = if f.is_empty() {
            format!("search.contact[{r}]")
        } else {
            format!("search.contact[{r}].{f}")
        };
        Error::input(src.clone(), field, msg)
    };
    let t = v
        .as_table()
        .ok_or_else(|| bad("", "must be a table ([[search.contact]])".into()))?;
    let mut finger = None;
    let mut out = ContactRange {
        finger: String::new(),
        x: None,
        sides: None,
    };
    for (key, v) in t {
        match key.as_str() {
            "finger" => {
                finger = Some(
                    v.as_str()
                        .ok_or_else(|| bad("finger", format!("{v} is not a string")))?
                        .to_string(),
                )
            }
            "x" => out.x = Some(interval(v).map_err(|m| bad("x", m))?),
            "sides" => {
                let list = v.as_array().ok_or_else(|| {
                    bad(
                        "sides",
                        "must be an array of \"+y\", \"-y\", \"+z\", \"-z\"".into(),
                    )
                })?;
                let mut s = Vec::with_capacity(list.len());
                for (a, e) in list.iter().enumerate() {
                    let side = e.as_str().and_then(Side::parse).ok_or_else(|| {
                        bad(
                            &format!("sides[{a}]"),
                            format!("{e} is not one of \"+y\", \"-y\", \"+z\", \"-z\""),
                        )
                    })?;
                    s.push(side);
                }
                out.sides = Some(s);
            }
            other => {
                return Err(bad(
                    other,
                    format!("unknown field '{other}': expected finger, x or sides"),
                ));
            }
        }
    }
    out.finger = finger.ok_or_else(|| bad("finger", "missing: the finger's name".into()))?;
    Ok(out)
}

/// A number (TOML float or integer).
fn number(v: &toml::Value) -> std::result::Result<f64, String> {
    match v {
        toml::Value::Float(f) => Ok(*f),
        toml::Value::Integer(i) => Ok(*i as f64),
        other => Err(format!("{other} is not a number")),
    }
}

/// `[min, max]`, two numbers (checked for order and finiteness by `resolve`).
fn interval(v: &toml::Value) -> std::result::Result<Interval, String> {
    let a = v
        .as_array()
        .filter(|a| a.len() == 2)
        .ok_or_else(|| format!("{v} is not a range [min, max] of two numbers"))?;
    Ok(Interval::new(number(&a[0])?, number(&a[1])?))
}
