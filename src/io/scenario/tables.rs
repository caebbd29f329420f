//! The scenario file's tables as serde reads them, before any check: one struct per
//! table, `deny_unknown_fields` so that a misspelt field is an error, not a default.

use super::*;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScenarioFile {
    pub(super) hand: PathBuf,
    pub(super) object: ObjectEntry,
    #[serde(rename = "contact")]
    pub(super) contacts: Vec<ContactEntry>,
    pub(super) squeeze: SqueezeEntry,
    #[serde(default)]
    pub(super) analysis: AnalysisEntry,
    #[serde(rename = "direction", default)]
    pub(super) directions: Vec<DirectionEntry>,
    /// The planner's search space, read by `crate::io::search`.
    pub(super) search: Option<toml::Value>,
    /// Study columns as named parameter overrides (replace the object's list).
    #[serde(rename = "variant", default)]
    pub(super) variants: Vec<VariantEntry>,
}

/// `[[variant]]`: one column of a study, the parameters it overrides.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct VariantEntry {
    pub(super) label: Option<String>,
    pub(super) young_modulus: Option<f64>,
    pub(super) material: Option<String>,
    pub(super) lambda: Option<f64>,
    pub(super) mu_scale: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

impl<T: Clone> OneOrMany<T> {
    pub(super) fn to_vec(&self) -> Vec<T> {
        match self {
            OneOrMany::One(v) => vec![v.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectEntry {
    pub(super) kind: String,
    #[serde(default)]
    pub(super) position: [f64; 3],
    #[serde(default)]
    pub(super) rpy: [f64; 3],
    pub(super) length: Option<f64>,
    pub(super) diameter: Option<f64>,
    pub(super) j_z: Option<f64>,
    pub(super) young_modulus: Option<OneOrMany<f64>>,
    pub(super) material: Option<OneOrMany<String>>,
    pub(super) e_max: Option<f64>,
    pub(super) compliance: Option<Vec<Vec<f64>>>,
    pub(super) contact_stiffness: Option<Vec<[[f64; 3]; 3]>>,
    pub(super) shape: Option<String>,
    pub(super) size: Option<[f64; 3]>,
    pub(super) radius: Option<f64>,
    pub(super) height: Option<f64>,
    pub(super) file: Option<PathBuf>,
    pub(super) scale: Option<Scale>,
    pub(super) normals: Option<String>,
    // --- The finite-element rod (docs/model.md section 11.2), beams only. ---
    /// "fe" (default) or "paper".
    pub(super) model: Option<String>,
    /// FE: element count.
    pub(super) elements: Option<usize>,
    /// FE: target accuracy that picks the element count (relative change of C_obj).
    pub(super) accuracy: Option<f64>,
    /// FE: Timoshenko elements (shear deformation).
    pub(super) shear: Option<bool>,
    /// FE: a tube's inner diameter (m).
    pub(super) inner_diameter: Option<f64>,
    /// FE: Poisson's ratio (G = E / (2 (1 + nu))).
    pub(super) poisson_ratio: Option<f64>,
    /// FE: allowable stress, Pa, or "material" (each named material's documented value).
    pub(super) allowable_stress: Option<AllowableEntry>,
}

/// A mesh's scale: one factor or one per axis.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub(super) enum Scale {
    One(f64),
    PerAxis([f64; 3]),
}

/// `object.allowable_stress`: a stress (Pa) or "material".
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub(super) enum AllowableEntry {
    Pa(f64),
    Named(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ContactEntry {
    pub(super) finger: String,
    pub(super) x: Option<f64>,
    pub(super) side: Option<String>,
    pub(super) point: Option<[f64; 3]>,
    pub(super) normal: Option<[f64; 3]>,
    pub(super) face: Option<String>,
    pub(super) uv: Option<[f64; 2]>,
    pub(super) angle: Option<f64>,
    pub(super) h: Option<f64>,
    pub(super) cap: Option<String>,
    pub(super) r: Option<f64>,
    pub(super) phi: Option<f64>,
    pub(super) dome: Option<String>,
    pub(super) azimuth: Option<f64>,
    pub(super) elevation: Option<f64>,
    pub(super) mu: Option<f64>,
    pub(super) kp: Option<Vec<f64>>,
    pub(super) contact: Option<String>,
    pub(super) torsional_compliance: Option<f64>,
    pub(super) friction_length: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SqueezeEntry {
    pub(super) lambda: f64,
    pub(super) pattern: Option<Vec<f64>>,
    pub(super) steps: Option<usize>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AnalysisEntry {
    pub(super) mode: Option<String>,
    pub(super) alpha_cap: Option<f64>,
    pub(super) alpha_tolerance: Option<f64>,
    pub(super) step_tolerance: Option<f64>,
    pub(super) ik_tolerance: Option<f64>,
    pub(super) track_tolerance: Option<f64>,
    pub(super) q_start: Option<Vec<f64>>,
    /// Pads roll on the object's surface (docs/model.md 11.4).
    pub(super) rolling: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DirectionEntry {
    pub(super) name: Option<String>,
    pub(super) force: Option<[f64; 3]>,
    pub(super) wrench: Option<[f64; 6]>,
}
