//! The unit cube a resolved search space maps: its coordinates (a beam contact's axial
//! position in m, a gain scale, the squeeze in N, a side, a coordinate of the object's
//! pose in W in m or rad, a chart coordinate of a search region), each in [0, 1], and
//! the design at a point of the cube.

use std::sync::Arc;

use super::{Interval, PoseRange};
use crate::io::Scenario;
use crate::planner::{Design, Placement};
use crate::shape::{PreparedRegion, SurfacePoint};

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
                    if let Placement::Surface {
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
                    if let Placement::Surface {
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
                d.placements[*contact] = Placement::Surface {
                    point: region.sample(shape, *s),
                };
            }
        }
        d
    }
}
