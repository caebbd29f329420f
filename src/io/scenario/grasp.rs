//! What a loaded scenario gives the analysis: its grasp for a variant (with the
//! variant's overrides), and its errors located in the file and field that caused them.

use super::*;

impl Scenario {
    /// The scenario's `[[direction]]`s as a task, each required at `required` (units of
    /// alpha: N for a unit force direction): what `evaluate` reports a margin against
    /// when no task file is given.
    pub fn directions_as_task(&self, required: f64) -> Vec<crate::analysis::TaskDirection> {
        self.directions
            .iter()
            .map(|d| crate::analysis::TaskDirection {
                name: d.name.clone(),
                direction: d.direction,
                required,
            })
            .collect()
    }

    /// Name the scenario file and the field to blame in an error of the grasp itself
    /// (a contact the hand cannot reach, a singular finger at its contact, a squeeze
    /// that bends the object without bound, ...): errors of the scenario's contact
    /// placement, object, squeeze or settings. An exhaustive match on the typed causes:
    /// a new variant must say here which field it blames.
    pub fn locate_error(&self, e: Error) -> Error {
        let src = Source::File(self.path.clone());
        let contact_of = |finger: &str| {
            self.fingers
                .iter()
                .position(|&k| self.hand.model.fingers[k].name == finger)
                .map(|i| format!("contact[{i}]"))
                .unwrap_or_else(|| "contact".into())
        };
        let contacts = |misses: &[crate::error::Miss]| {
            let each: Vec<String> = misses
                .iter()
                .map(|m| format!("contact[{}]", m.contact))
                .collect();
            each.join(", ")
        };
        // Without an explicit pattern, the default one follows from the contacts.
        let pattern_or = |contact: String| {
            if self.squeeze.pattern.is_some() {
                "squeeze.pattern".to_string()
            } else {
                contact
            }
        };
        let field = match &e {
            Error::Unreachable { finger, .. } => {
                format!("{} (or object.position)", contact_of(finger))
            }
            Error::ContactsUnreachable { misses } => {
                format!("{} (or object.position)", contacts(misses))
            }
            Error::CannotFollow { misses, .. } => {
                format!(
                    "{} (or squeeze.lambda, or analysis.track_tolerance)",
                    contacts(misses)
                )
            }
            Error::RigidFinger { contact, .. } => format!("contact[{contact}]"),
            Error::PatternNotInternal { .. } => "squeeze.pattern".to_string(),
            Error::PatternPulls { contact, .. } | Error::PatternOutsideCone { contact, .. } => {
                pattern_or(format!("contact[{contact}]"))
            }
            Error::NoPush => pattern_or("contact".to_string()),
            Error::SqueezeUnbounded { .. } | Error::FramesUnsettled { .. } => {
                "squeeze.lambda".to_string()
            }
            Error::PreloadEnergy { .. } => "object.e_max (or squeeze.lambda)".to_string(),
            Error::Object(o) => match o {
                ObjectError::Layout(_) => "contact".to_string(),
                ObjectError::Rolling { .. } => "analysis.rolling".to_string(),
                ObjectError::YoungModulus { .. } => "object.young_modulus".to_string(),
                ObjectError::SecondMoment { .. } => "object.j_z".to_string(),
                ObjectError::BendingStiffness { .. } => {
                    "object.young_modulus (with object.j_z)".to_string()
                }
                ObjectError::MatrixShape { .. }
                | ObjectError::MatrixNonFinite
                | ObjectError::MatrixNotSymmetric { .. }
                | ObjectError::MatrixNotPositiveSemiDefinite { .. } => {
                    "object.compliance".to_string()
                }
                ObjectError::StiffnessCount { .. }
                | ObjectError::RigidCoupling { .. }
                | ObjectError::StiffnessEntry { .. }
                | ObjectError::StiffnessNotPositiveDefinite { .. } => {
                    "object.contact_stiffness".to_string()
                }
                ObjectError::FeRod(r) => fe_rod_field(r),
            },
            Error::ComplianceNotPositiveDefinite { contact, .. } => format!("contact[{contact}]"),
            Error::Collision { .. } => "contact (or object.position)".to_string(),
            Error::GraspStiffnessNotPositiveDefinite
            | Error::GeometricStiffnessCancels
            | Error::RankChanged { .. } => "contact".to_string(),
            Error::Stalled { .. } => "analysis.step_tolerance (or squeeze.lambda)".to_string(),
            // Already named, or not the scenario's fault.
            Error::Io { .. }
            | Error::Input { .. }
            | Error::Output { .. }
            | Error::Environment(_)
            | Error::NonFinite { .. }
            | Error::Internal(_) => return e,
        };
        let message = match &e {
            Error::Unreachable { .. } | Error::ContactsUnreachable { .. } => {
                format!("{e}: move the object or the contact")
            }
            _ => e.to_string(),
        };
        Error::input(src, field, message)
    }

    /// The grasp for an object variant (`young_modulus` overrides the beam's modulus,
    /// Pa; ignored for other objects).
    pub fn grasp(&self, young_modulus: Option<f64>) -> Result<Grasp<'_>> {
        let e = young_modulus.or(self.variants[0].young_modulus);
        let object = self
            .object
            .model(self.x0_oc.clone(), e, self.e_max)
            .and_then(|o| self.with_rolling(o, &self.surface_points))
            .map_err(|err| self.locate_error(err.into()))?;
        Ok(Grasp {
            hand: &self.hand.model,
            object,
            fingers: self.fingers.clone(),
            x_wo: self.x_wo,
            kp: self.kp.clone(),
            mu: self.mu.clone(),
        })
    }

    /// `object` with the pads rolling when the scenario says so (`analysis.rolling`,
    /// docs/model.md 11.4): the curvature of the scenario's shape at each contact's
    /// surface point `points[i]`; `object` unchanged otherwise.
    pub fn with_rolling(
        &self,
        object: ObjectModel,
        points: &[SurfacePoint],
    ) -> std::result::Result<ObjectModel, ObjectError> {
        if !self.rolling {
            return Ok(object);
        }
        let Some(shape) = &self.shape else {
            return Err(ObjectError::Rolling {
                problem: "the object has no shape".into(),
            });
        };
        let k = points
            .iter()
            .map(|p| {
                crate::object::rolling::surface_curvature(shape, p).ok_or_else(|| {
                    ObjectError::Rolling {
                        problem: format!("no curvature of the shape at {p:?}"),
                    }
                })
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        object.with_rolling(k)
    }

    /// The grasp and the squeeze of variant `k` (0 <= k < `variants.len()`), with its
    /// overrides applied: the Young modulus, the squeeze intensity lambda (N) and the
    /// factor on every friction coefficient. What a table column evaluates.
    pub fn variant_grasp(&self, k: usize) -> Result<(Grasp<'_>, Squeeze)> {
        let v = &self.variants[k];
        self.grasp_with(
            v.young_modulus,
            v.lambda.unwrap_or(self.squeeze.lambda),
            v.mu_scale.unwrap_or(1.0),
        )
    }

    /// The grasp with the beam's Young modulus `young_modulus` (Pa; `None`: the first
    /// variant's), every friction coefficient times `mu_scale`, and the scenario's
    /// squeeze at intensity `lambda` (N).
    pub fn grasp_with(
        &self,
        young_modulus: Option<f64>,
        lambda: f64,
        mu_scale: f64,
    ) -> Result<(Grasp<'_>, Squeeze)> {
        let mut grasp = self.grasp(young_modulus)?;
        for m in &mut grasp.mu {
            *m *= mu_scale;
        }
        let mut squeeze = self.squeeze.clone();
        squeeze.lambda = lambda;
        Ok((grasp, squeeze))
    }
}
