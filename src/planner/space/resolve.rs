//! A search space checked against its scenario and its dimensions laid out
//! ([`SearchSpace::resolve`]): every range is checked (finite, not inverted, in its
//! unit: m, rad, N, or a factor on the scenario's gains) and each error names the field
//! as a `[search]` table spells it (`search.contact[1].x`); then the unit cube's
//! coordinates are listed, continuous first, and the design at the fixed values built.

use std::sync::Arc;

use super::unit_cube::{Dim, GainGroup, Resolved};
use super::{GAIN_SCALE_RANGE, GainMode, Interval, PoseRange, SearchSpace};
use crate::error::{Error, Result, Source};
use crate::io::{ObjectSpec, Scenario};
use crate::planner::{Design, Placement};
use crate::shape::{PreparedRegion, SurfacePoint, beam_side_name};

impl SearchSpace {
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
            if let Placement::Surface {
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
