//! Seeing a grasp: the data behind `graspwell show`, apart from its drawing.
//!
//! [`build_scene`] turns a scenario (and optionally a plan's chosen grasp, see
//! [`plan_file`]) into a plain, serialisable [`Scene`]: every URDF link with visual
//! geometry at its world pose, the object, the contact frames X_WC with their friction
//! cones, the contact forces at the preload and at the limit state of one disturbance
//! direction, the binding constraint, and the direction. Nothing physical is computed
//! here: the forces, frames and limit state are the library's own ([`preload`],
//! [`alpha_max`] and its [`LimitState`]), only re-expressed in W; so the HTML page
//! ([`html`]) and the static SVG ([`svg`]) draw exactly what `graspwell evaluate`
//! reports. Units SI (m, N, rad), every position and vector in W unless named otherwise.
//!
//! What is drawn, in docs/model.md's terms: the contact frames X_WC and pads (sections
//! 1.1 and 1.4), the forces at the end of the preload (section 4.3) and at the limit
//! state (section 5.3), the friction cones of the friction constraint (section 5.1), the
//! binding constraint (section 5.3) and a beam's deflected axis (section 3.3).

pub mod html;
pub mod plan_file;
pub mod svg;

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

use crate::analysis::{
    AlphaMax, ConstraintKind, Direction, Grasp, LimitState, Preloaded, Workspace, alpha_max,
    alpha_max_linear, label, preload,
};
use crate::error::{Error, Result, Source};
use crate::hand::{HandData, HandModel, forward_kinematics};
use crate::io::{ObjectSpec, Scenario};
use crate::object::ObjectKind;

/// A pose X_WA: p_WA (m) and R_WA, row-major (`rotation[i][j]` = row i, column j).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pose {
    /// p_WA (m).
    pub translation: [f64; 3],
    /// R_WA, row-major.
    pub rotation: [[f64; 3]; 3],
}

impl Pose {
    /// The pose of an isometry.
    pub fn of(x: &Isometry3<f64>) -> Self {
        let r = x.rotation.to_rotation_matrix();
        let m = r.matrix();
        let t = x.translation.vector;
        Pose {
            translation: [t.x, t.y, t.z],
            rotation: [
                [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
            ],
        }
    }
}

/// Visual geometry of a URDF `<visual>`, in its own visual frame V (URDF conventions:
/// a box centred on V, a cylinder and a capsule along V's z, centred on V). m.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Geometry {
    /// A box centred on V.
    Box {
        /// Edge lengths along V's x, y, z (m).
        size: [f64; 3],
    },
    /// A cylinder along V's z, centred on V.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along V's z (m).
        length: f64,
    },
    /// A capsule (a cylinder with hemispherical ends) along V's z, centred on V.
    Capsule {
        /// Radius of the cylinder and its end caps (m).
        radius: f64,
        /// Length of the cylindrical part along V's z (m).
        length: f64,
    },
    /// A sphere centred on V.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A mesh file, named as in the URDF (`package://` paths are looked for below the
    /// URDF's folder and its parents). STL files are read: `mesh` holds the triangles
    /// in V, scaled; a file that is absent, unreadable or of another format is not
    /// drawn (`drawn` false, `reason` says why, and so does the legend).
    Mesh {
        /// The filename as the URDF gives it.
        filename: String,
        /// The URDF's scale factors along V's x, y, z (dimensionless).
        scale: [f64; 3],
        /// Whether the mesh was read and is drawn.
        drawn: bool,
        /// The triangles in V (m, scaled), when read.
        mesh: Option<TriMesh>,
        /// Why the mesh is not drawn, when it is not.
        reason: Option<String>,
    },
}

/// One visual element of a link: its pose X_WV and its geometry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Visual {
    /// X_WV, the visual frame in W.
    pub x_wv: Pose,
    /// The geometry, in V.
    pub geometry: Geometry,
}

/// A URDF link that has visual geometry, at the preloaded posture.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkView {
    /// The URDF link's name.
    pub name: String,
    /// The finger whose chain the link lies on (None for the palm and other links).
    pub finger: Option<String>,
    /// X_WL, the link frame in W.
    pub x_wl: Pose,
    /// The link's visual elements.
    pub visuals: Vec<Visual>,
}

/// A finger's pad in contact: a sphere fixed in its tip link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PadView {
    /// The finger's name (as in the hand file).
    pub finger: String,
    /// Pad centre p_W at the preloaded posture (m).
    pub centre: [f64; 3],
    /// m.
    pub radius: f64,
}

/// A triangle mesh in O: vertices (m) and triangles (vertex indices, counter-clockwise
/// seen from outside). For objects whose shape is given as a triangulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriMesh {
    /// Vertex positions (m).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles: three indices into `vertices` each.
    pub triangles: Vec<[u32; 3]>,
}

/// The object as drawn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectView {
    /// "beam", "rigid" or "matrix".
    pub kind: &'static str,
    /// X_WO at the preload (the scenario's pose: the object is held where it is put).
    pub x_wo: Pose,
    /// X_WO at the limit state (the preload pose moved by the limit's displacement and
    /// rotation), None without a direction.
    pub x_wo_limit: Option<Pose>,
    /// A beam: a solid cylinder along O's x, centred on O (m).
    pub cylinder: Option<BeamShape>,
    /// A triangulated shape in O: the object's shape (box, cylinder, sphere, capsule,
    /// mesh) where the scenario gives one.
    pub mesh: Option<TriMesh>,
    /// A flexible beam's deflected axis at the limit state, in W (m), with the
    /// deflection multiplied by `exaggeration`; empty when there is nothing to show.
    pub deformed_axis: Vec<[f64; 3]>,
    /// Factor on the deflection in `deformed_axis`.
    pub exaggeration: f64,
    /// Largest true deflection of the axis from the supports' chord at the limit (m).
    pub max_deflection: f64,
    /// What of the object is and is not drawn, for the legend.
    pub note: String,
}

/// A beam's cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BeamShape {
    /// Length along O's x (m).
    pub length: f64,
    /// Radius of the cross-section (m).
    pub radius: f64,
}

/// A contact, its friction cone and forces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactView {
    /// Index of the contact (its row block in G and J).
    pub index: usize,
    /// The finger that makes it.
    pub finger: String,
    /// Friction coefficient (dimensionless).
    pub mu: f64,
    /// X_WC at the preload: origin on the object's surface, z the inward normal.
    pub x_wc: Pose,
    /// Friction cone half-angle atan(mu) (rad), about z of X_WC, apex at its origin,
    /// opening into the object (the side a finger's force points to).
    pub cone_half_angle: f64,
    /// Force of the finger on the object at the end of the preload: components in C
    /// (N, exactly `preload_forces` of `graspwell evaluate --json`) and in W.
    pub f_c_preload: [f64; 3],
    /// The preload force in W (N).
    pub f_w_preload: [f64; 3],
    /// The same at the limit state (exactly the limit's `f_c`), None without a direction.
    pub f_c_limit: Option<[f64; 3]>,
    /// The limit force in W (N).
    pub f_w_limit: Option<[f64; 3]>,
    /// Contact point p_WC at the limit state (m).
    pub p_w_limit: Option<[f64; 3]>,
    /// This contact is the binding constraint's (friction or contact loss).
    pub binding: bool,
}

/// The binding constraint of the shown direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BindingView {
    /// What binds.
    pub kind: ConstraintKind,
    /// The label `graspwell evaluate` prints for it.
    pub label: String,
    /// The contact, for friction or contact loss.
    pub contact: Option<usize>,
    /// The joint variable's name, for a joint limit or effort limit.
    pub joint: Option<String>,
}

/// The disturbance direction shown, and its result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionView {
    /// Index of the direction among the scenario's (or the plan task's).
    pub index: usize,
    /// The direction's name.
    pub name: String,
    /// d_W: force (N) and moment about O's origin (N m) per unit alpha, in W.
    pub wrench: [f64; 6],
    /// Required magnitude s_j (units of alpha; 1 for a scenario's own directions).
    pub required: f64,
    /// alpha_max along it (N for a unit force direction).
    pub alpha_max: f64,
    /// The constraint that binds at alpha_max.
    pub binding: BindingView,
    /// The library's limit state, as `graspwell evaluate --json` reports it.
    pub limit: LimitState,
}

/// One line of the table of every direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionSummary {
    /// Index of the direction.
    pub index: usize,
    /// The direction's name.
    pub name: String,
    /// alpha_max along it (N for a unit force direction).
    pub alpha_max: f64,
    /// Required magnitude s_j (units of alpha; 1 for a scenario's own directions).
    pub required: f64,
    /// What binds at alpha_max, as `graspwell evaluate` labels it.
    pub binding_label: String,
}

/// Drawing scales shared by the HTML page and the SVG, so both show the same picture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scales {
    /// Length of a force arrow per newton (m/N).
    pub force: f64,
    /// Height of a friction cone along its axis (m).
    pub cone_height: f64,
    /// Length of the disturbance direction's arrow (m).
    pub direction: f64,
}

/// How many of each element the scene holds (what the browser test checks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Links with at least one visual.
    pub links: usize,
    /// Visual elements drawn (meshes not read are not counted).
    pub visuals: usize,
    /// Contacts drawn.
    pub contacts: usize,
    /// Friction cones drawn (one per contact).
    pub cones: usize,
}

/// Everything `graspwell show` draws, in W. Serialised as JSON into the HTML page.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    /// The page's title: the scenario and, for a plan, the plan file.
    pub title: String,
    /// The scenario file.
    pub scenario: String,
    /// The plan file whose best grasp is shown, if any.
    pub plan: Option<String>,
    /// The hand description file.
    pub hand: String,
    /// The object variant (a beam's Young modulus): the scenario's first column.
    pub variant: String,
    /// "continuation" or "linear": how alpha_max was computed (docs/model.md sections
    /// 2.6 and 2.8).
    pub mode: &'static str,
    /// Squeeze lambda (N).
    pub lambda: f64,
    /// The units of every number in the scene, for the legend.
    pub units: &'static str,
    /// Names of the joint variables, the order of `q`.
    pub joint_order: Vec<String>,
    /// The preloaded posture the links are drawn at (rad or m).
    pub q: Vec<f64>,
    /// The URDF's links with visual geometry, at the preloaded posture.
    pub links: Vec<LinkView>,
    /// The fingers' pads.
    pub pads: Vec<PadView>,
    /// The object.
    pub object: ObjectView,
    /// The contacts, their cones and forces.
    pub contacts: Vec<ContactView>,
    /// The direction whose limit state is shown, if the scenario has any.
    pub direction: Option<DirectionView>,
    /// Every direction's result, for the legend's table.
    pub directions: Vec<DirectionSummary>,
    /// Drawing scales.
    pub scales: Scales,
    /// Element counts.
    pub counts: Counts,
    /// Things the legend must say (what is not drawn, and why).
    pub notes: Vec<String>,
}

/// What to show.
#[derive(Debug, Clone, Default)]
pub struct ShowOptions {
    /// Index of the direction (None: the one with the smallest margin
    /// alpha_max / required).
    pub direction: Option<usize>,
    /// Factor on a flexible object's deflection (None: chosen so the largest
    /// deflection shows as 20 mm, at least 1).
    pub exaggeration: Option<f64>,
}

/// A direction to evaluate: from the scenario, or from the plan's task.
#[derive(Debug, Clone)]
pub struct ShowDirection {
    /// The direction's name.
    pub name: String,
    /// The wrench d (force N, moment N m, per unit alpha, in W).
    pub direction: Direction,
    /// Required magnitude s_j (units of alpha).
    pub required: f64,
}

/// Build the scene of the scenario's grasp, or of `plan`'s chosen grasp, with the
/// limit state of one direction.
///
/// Errors: the scenario's (an unreachable contact, ...), a direction index out of range
/// (naming the range), a plan that does not fit the scenario.
pub fn build_scene(
    sc: &Scenario,
    plan: Option<&plan_file::PlanChoice>,
    opts: &ShowOptions,
) -> Result<Scene> {
    // The grasp and its preload, exactly as `evaluate` (first column) or the planner
    // computes them.
    let (grasp, pre, lambda): (Grasp, Preloaded, f64) = match plan {
        Some(p) => {
            let g = crate::planner::PreparedGrasp::new(sc, &p.design).map_err(|e| {
                Error::input(
                    Source::File(p.path.clone()),
                    "result.best",
                    format!(
                        "the plan's grasp cannot be placed on {}: {e}",
                        sc.path.display()
                    ),
                )
            })?;
            (g.grasp, g.preloaded, p.design.lambda)
        }
        None => {
            let g = sc.grasp(sc.variants[0].young_modulus)?;
            let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings)
                .map_err(|e| sc.locate_error(e))?;
            (g, pre, sc.squeeze.lambda)
        }
    };
    let directions: Vec<ShowDirection> = match plan {
        Some(p) if !p.directions.is_empty() => p.directions.clone(),
        _ => sc
            .directions
            .iter()
            .map(|d| ShowDirection {
                name: d.name.clone(),
                direction: d.direction,
                required: 1.0,
            })
            .collect(),
    };
    if let Some(k) = opts.direction {
        if k >= directions.len() {
            let range = if directions.is_empty() {
                "there are none: the scenario has no [[direction]]".to_string()
            } else {
                format!(
                    "it must lie in 0 to {} ({} directions: {})",
                    directions.len() - 1,
                    directions.len(),
                    directions
                        .iter()
                        .enumerate()
                        .map(|(i, d)| format!("{i} '{}'", d.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            return Err(Error::input(
                Source::CommandLine,
                "--direction",
                format!("{k} is out of range: {range}"),
            ));
        }
    }
    let mut ws = Workspace::new(&grasp);
    let run = |d: &ShowDirection, ws: &mut Workspace| -> Result<AlphaMax> {
        if sc.linear {
            alpha_max_linear(&grasp, &pre, &d.direction, &sc.settings, ws)
        } else {
            alpha_max(&grasp, &pre, &d.direction, &sc.settings, ws)
        }
        .map_err(|e| sc.locate_error(e))
    };
    let mut results = Vec::with_capacity(directions.len());
    for d in &directions {
        results.push(run(d, &mut ws)?);
    }
    let chosen = opts.direction.or_else(|| {
        (0..results.len()).min_by(|&a, &b| {
            let m = |k: usize| results[k].alpha_max / directions[k].required;
            m(a).total_cmp(&m(b))
        })
    });
    // Re-run the chosen direction last: the workspace then holds its limit state, whose
    // deformed contact frames turn the limit's forces into W.
    let limit = match chosen {
        Some(k) => {
            let r = run(&directions[k], &mut ws)?;
            // Force components by the contact layout (a soft contact's m_n follows its
            // force in the workspace, docs/model.md section 11.3).
            let lay = &ws.eval.grasp.layout;
            let exact = r == results[k]
                && r.limit.f_c.iter().enumerate().all(|(i, f)| {
                    let o = lay.offset(i);
                    (0..3).all(|a| f[a].to_bits() == ws.eval.f_c[o + a].to_bits())
                });
            if !exact {
                return Err(Error::Internal(
                    "show: the workspace does not hold the limit state of the direction shown"
                        .into(),
                ));
            }
            Some((k, r, ws.eval.frames.clone()))
        }
        None => None,
    };

    let hand = grasp.hand;
    let n = grasp.n_contacts();
    let x_wo = pre.state.x_wo;
    let x_wo_limit = limit.as_ref().map(|(_, r, _)| {
        let d = r.limit.displacement;
        let rv = r.limit.rotation;
        x_wo * Isometry3::from_parts(
            Translation3::new(d[0], d[1], d[2]),
            UnitQuaternion::from_scaled_axis(Vector3::new(rv[0], rv[1], rv[2])),
        )
    });
    let binding = limit.as_ref().map(|(_, r, _)| r.binding);
    let mut contacts = Vec::with_capacity(n);
    for i in 0..n {
        let x_wc = x_wo * pre.frames[i];
        let f_c: [f64; 3] = pre.layout.force(&pre.f_c, i).into();
        let f_w = x_wc.rotation * Vector3::from(f_c);
        let (f_c_limit, f_w_limit, p_w_limit) = match (&limit, &x_wo_limit) {
            (Some((_, r, frames)), Some(xl)) => {
                let x = xl * frames[i];
                let fc = r.limit.f_c[i];
                let fw = x.rotation * Vector3::from(fc);
                let p = x.translation.vector;
                (Some(fc), Some([fw.x, fw.y, fw.z]), Some([p.x, p.y, p.z]))
            }
            _ => (None, None, None),
        };
        contacts.push(ContactView {
            index: i,
            finger: hand.fingers[grasp.fingers[i]].name.clone(),
            mu: grasp.mu[i],
            x_wc: Pose::of(&x_wc),
            cone_half_angle: grasp.mu[i].atan(),
            f_c_preload: f_c,
            f_w_preload: [f_w.x, f_w.y, f_w.z],
            f_c_limit,
            f_w_limit,
            p_w_limit,
            binding: binding.is_some_and(|b| {
                b.contact == Some(i)
                    && matches!(b.kind, ConstraintKind::Friction | ConstraintKind::Contact)
            }),
        });
    }

    let mut data = HandData::new(hand);
    forward_kinematics(hand, &mut data, &pre.state.q);
    let mut notes = Vec::new();
    let links = link_views(sc, hand, &pre.state.q, &mut notes)?;
    let pads = grasp
        .fingers
        .iter()
        .map(|&f| {
            let p = data.p_wpad[f];
            PadView {
                finger: hand.fingers[f].name.clone(),
                centre: [p.x, p.y, p.z],
                radius: hand.fingers[f].pad.radius,
            }
        })
        .collect();
    let object = object_view(
        sc,
        &grasp,
        &x_wo,
        x_wo_limit.as_ref(),
        limit.as_ref().map(|(k, r, _)| (&directions[*k], r)),
        opts.exaggeration,
    );
    if object.cylinder.is_none() && object.mesh.is_none() {
        notes.push(object.note.clone());
    }

    let fmax = contacts
        .iter()
        .flat_map(|c| {
            let mut v = vec![c.f_w_preload];
            v.extend(c.f_w_limit);
            v
        })
        .map(|f| Vector3::from(f).norm())
        .fold(0.0, f64::max);
    // Forces drawn so that the largest arrow is about 40 mm, at a 1-2-5 scale.
    let force_scale = if fmax > 0.0 {
        nice_floor(0.04 / fmax)
    } else {
        1e-3
    };
    let direction = limit.as_ref().map(|(k, r, _)| {
        let d = &directions[*k];
        let w = d.direction.wrench_w;
        DirectionView {
            index: *k,
            name: d.name.clone(),
            wrench: [w[0], w[1], w[2], w[3], w[4], w[5]],
            required: d.required,
            alpha_max: r.alpha_max,
            binding: BindingView {
                kind: r.binding.kind,
                label: label(&r.binding, hand, &grasp.fingers),
                contact: r.binding.contact,
                joint: r.binding.joint.map(|j| hand.joints[j].name.clone()),
            },
            limit: r.limit.clone(),
        }
    });
    let summaries = directions
        .iter()
        .zip(&results)
        .enumerate()
        .map(|(i, (d, r))| DirectionSummary {
            index: i,
            name: d.name.clone(),
            alpha_max: r.alpha_max,
            required: d.required,
            binding_label: label(&r.binding, hand, &grasp.fingers),
        })
        .collect();
    if directions.is_empty() {
        notes.push("no disturbance direction: the preload only".into());
    }
    let counts = Counts {
        links: links.len(),
        visuals: links
            .iter()
            .flat_map(|l| &l.visuals)
            .filter(|v| !matches!(v.geometry, Geometry::Mesh { drawn: false, .. }))
            .count(),
        contacts: n,
        cones: n,
    };
    Ok(Scene {
        title: match plan {
            Some(p) => format!("{}: best grasp of {}", sc.path.display(), p.path.display()),
            None => format!("{}", sc.path.display()),
        },
        scenario: sc.path.display().to_string(),
        plan: plan.map(|p| p.path.display().to_string()),
        hand: hand.name.clone(),
        variant: sc.variants[0].label.clone(),
        mode: if sc.linear { "linear" } else { "continuation" },
        lambda,
        units: "SI: m, N (forces), N m (moments), rad; positions and vectors in W (the palm), poses X_WA with row-major R_WA",
        joint_order: hand.joints.iter().map(|j| j.name.clone()).collect(),
        q: pre.state.q.clone(),
        links,
        pads,
        object,
        contacts,
        direction,
        directions: summaries,
        scales: Scales {
            force: force_scale,
            cone_height: 0.02,
            direction: 0.06,
        },
        counts,
        notes,
    })
}

/// The largest 1, 2 or 5 times a power of ten not above `v` (> 0): a readable scale.
pub fn nice_floor(v: f64) -> f64 {
    let e = v.log10().floor();
    let base = 10f64.powf(e);
    let m = v / base;
    let k = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    k * base
}

/// URDF `<origin>` as an isometry (rpy: R = Rz(yaw) Ry(pitch) Rx(roll)).
fn origin(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    )
}

/// World pose X_WL of every URDF link at the joint vector `q`, by walking the tree from
/// the root (W). Joints on a finger's chain take their value from q (mimic joints
/// through their multiplier and offset); movable joints on no chain stay at 0, where
/// the hand model keeps them too.
pub fn link_poses(
    robot: &urdf_rs::Robot,
    hand: &HandModel,
    q: &[f64],
) -> HashMap<String, Isometry3<f64>> {
    let mut value: HashMap<&str, f64> = HashMap::new();
    for f in &hand.fingers {
        for j in &f.joints {
            value.insert(j.name.as_str(), j.multiplier * q[j.var] + j.offset);
        }
    }
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    let mut is_child: HashMap<&str, ()> = HashMap::new();
    for j in &robot.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
        is_child.insert(j.child.link.as_str(), ());
    }
    let mut out = HashMap::new();
    let mut stack: Vec<(&str, Isometry3<f64>)> = robot
        .links
        .iter()
        .filter(|l| !is_child.contains_key(l.name.as_str()))
        .map(|l| (l.name.as_str(), Isometry3::identity()))
        .collect();
    while let Some((name, x)) = stack.pop() {
        if out.contains_key(name) {
            continue; // a malformed tree with a cycle: each link once
        }
        out.insert(name.to_string(), x);
        for j in children.get(name).into_iter().flatten() {
            let v = value.get(j.name.as_str()).copied().unwrap_or(0.0);
            let a = Vector3::from(j.axis.xyz.0);
            let a = if a.norm() > 0.0 {
                a.normalize()
            } else {
                Vector3::x()
            };
            let motion = match j.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_scaled_axis(a * v),
                    )
                }
                urdf_rs::JointType::Prismatic => {
                    Isometry3::from_parts(Translation3::from(a * v), UnitQuaternion::identity())
                }
                _ => Isometry3::identity(),
            };
            stack.push((j.child.link.as_str(), x * origin(&j.origin) * motion));
        }
    }
    out
}

/// The links with visual geometry at `q`, in URDF order.
fn link_views(
    sc: &Scenario,
    hand: &HandModel,
    q: &[f64],
    notes: &mut Vec<String>,
) -> Result<Vec<LinkView>> {
    let robot = crate::hand::read_urdf(&sc.hand.urdf_path)?;
    let poses = link_poses(&robot, hand, q);
    let finger_of = |link: &str| -> Option<String> {
        hand.fingers
            .iter()
            .find(|f| f.tip_link == link || chain_has(&robot, &f.base_link, &f.tip_link, link))
            .map(|f| f.name.clone())
    };
    let urdf_dir = sc
        .hand
        .urdf_path
        .parent()
        .unwrap_or(std::path::Path::new("."));
    let mut missing = 0;
    let mut out = Vec::new();
    for l in &robot.links {
        if l.visual.is_empty() {
            continue;
        }
        let Some(x_wl) = poses.get(&l.name) else {
            continue;
        };
        let visuals = l
            .visual
            .iter()
            .map(|v| {
                let geometry = match &v.geometry {
                    urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
                    urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                    urdf_rs::Geometry::Mesh { filename, scale } => {
                        let scale = scale.map_or([1.0; 3], |s| s.0);
                        let (mesh, reason) = match read_mesh(urdf_dir, filename, scale) {
                            Ok(m) => (Some(m), None),
                            Err(why) => {
                                missing += 1;
                                (None, Some(why))
                            }
                        };
                        Geometry::Mesh {
                            filename: filename.clone(),
                            scale,
                            drawn: mesh.is_some(),
                            mesh,
                            reason,
                        }
                    }
                };
                Visual {
                    x_wv: Pose::of(&(x_wl * origin(&v.origin))),
                    geometry,
                }
            })
            .collect();
        out.push(LinkView {
            name: l.name.clone(),
            finger: finger_of(&l.name),
            x_wl: Pose::of(x_wl),
            visuals,
        });
    }
    if missing > 0 {
        let first = out
            .iter()
            .flat_map(|l: &LinkView| &l.visuals)
            .find_map(|v| match &v.geometry {
                Geometry::Mesh {
                    filename,
                    reason: Some(r),
                    ..
                } => Some(format!("{filename}: {r}")),
                _ => None,
            })
            .unwrap_or_default();
        notes.push(format!(
            "{missing} mesh visual(s) of the URDF are not drawn (only STL files that can be found are read; first: {first})"
        ));
    }
    Ok(out)
}

/// Where a URDF mesh filename points: a `file://` or plain path (relative to the URDF's
/// folder), or `package://PKG/REST`, looked for as REST and PKG/REST below the URDF's
/// folder and its three nearest parents (a package folder is not known here).
pub fn resolve_mesh(urdf_dir: &std::path::Path, filename: &str) -> Option<std::path::PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let sub = rest.split_once('/').map_or(rest, |(_, s)| s);
        return urdf_dir
            .ancestors()
            .take(4)
            .flat_map(|d| [d.join(sub), d.join(rest)])
            .find(|p| p.is_file());
    }
    let path = std::path::Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    let p = if path.is_absolute() {
        path.to_path_buf()
    } else {
        urdf_dir.join(path)
    };
    p.is_file().then_some(p)
}

/// Read an STL mesh file of a URDF visual, scaled, in its visual frame (m).
fn read_mesh(
    urdf_dir: &std::path::Path,
    filename: &str,
    scale: [f64; 3],
) -> std::result::Result<TriMesh, String> {
    let path = resolve_mesh(urdf_dir, filename).ok_or_else(|| "file not found".to_string())?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if ext.as_deref() != Some("stl") {
        return Err(format!(
            "{} files are not read (STL only)",
            ext.unwrap_or_else(|| "extension-less".into())
        ));
    }
    // The cap of every input file: a mesh larger than that would make a page no
    // browser opens comfortably.
    let len = std::fs::metadata(&path)
        .map_err(|e| format!("cannot inspect: {e}"))?
        .len();
    if len > crate::fsio::MAX_FILE_BYTES {
        return Err(format!(
            "{len} bytes, more than the {} MiB read from any input file",
            crate::fsio::MAX_FILE_BYTES >> 20
        ));
    }
    let mut f = std::fs::File::open(&path).map_err(|e| format!("cannot open: {e}"))?;
    let m = stl_io::read_stl(&mut f).map_err(|e| format!("not a readable STL file: {e}"))?;
    let n = m.vertices.len();
    let mut triangles = Vec::with_capacity(m.faces.len());
    for t in &m.faces {
        if t.vertices.iter().any(|&v| v >= n) {
            return Err("a triangle names a vertex the file does not have".into());
        }
        triangles.push(t.vertices.map(|v| v as u32));
    }
    let vertices: Vec<[f64; 3]> = m
        .vertices
        .iter()
        .map(|v| {
            [
                f64::from(v[0]) * scale[0],
                f64::from(v[1]) * scale[1],
                f64::from(v[2]) * scale[2],
            ]
        })
        .collect();
    if vertices.iter().flatten().any(|x| !x.is_finite()) {
        return Err("a vertex is not finite".into());
    }
    Ok(TriMesh {
        vertices,
        triangles,
    })
}

/// Whether `link` lies on the chain from `base` (exclusive) to `tip` (inclusive).
fn chain_has(robot: &urdf_rs::Robot, base: &str, tip: &str, link: &str) -> bool {
    let parent: HashMap<&str, &str> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j.parent.link.as_str()))
        .collect();
    let mut cur = tip;
    for _ in 0..robot.links.len() {
        if cur == base {
            return false;
        }
        if cur == link {
            return true;
        }
        match parent.get(cur) {
            Some(p) => cur = p,
            None => return false,
        }
    }
    false
}

/// Segments around a curved primitive drawn as the object (the box's faces are split as
/// finely): smooth enough on a page, a few thousand triangles.
const OBJECT_RESOLUTION: usize = 48;

/// A shape in words for the legend (m).
fn shape_words(shape: &crate::shape::Shape) -> String {
    use crate::shape::Shape;
    match shape {
        Shape::Box { half_extents: h } => {
            format!("box {} x {} x {} m", 2.0 * h[0], 2.0 * h[1], 2.0 * h[2])
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => format!(
            "cylinder, radius {radius} m, height {} m",
            2.0 * half_height
        ),
        Shape::Sphere { radius } => format!("sphere, radius {radius} m"),
        Shape::Capsule {
            radius,
            half_height,
        } => format!(
            "capsule, radius {radius} m, segment {} m",
            2.0 * half_height
        ),
        Shape::Beam { radius, length } => {
            format!("beam, length {length} m, diameter {} m", 2.0 * radius)
        }
        Shape::Mesh(m) => format!("mesh of {} triangles", m.triangles().len()),
    }
}

/// The object: a beam's cylinder and its deflected axis at the limit, another shape's
/// triangulation, or a note that only the contacts are known.
fn object_view(
    sc: &Scenario,
    grasp: &Grasp,
    x_wo: &Isometry3<f64>,
    x_wo_limit: Option<&Isometry3<f64>>,
    limit: Option<(&ShowDirection, &AlphaMax)>,
    exaggeration: Option<f64>,
) -> ObjectView {
    let mut v = ObjectView {
        kind: match grasp.object.kind {
            ObjectKind::Rigid => "rigid",
            ObjectKind::Matrix => "matrix",
            ObjectKind::Beam(_) => "beam",
            // The FE rod (docs/model.md section 11.2) is not drawn yet: contacts only.
            ObjectKind::Fe(_) => "fe_rod",
        },
        x_wo: Pose::of(x_wo),
        x_wo_limit: x_wo_limit.map(Pose::of),
        cylinder: None,
        mesh: None,
        deformed_axis: Vec::new(),
        exaggeration: 1.0,
        max_deflection: 0.0,
        note: "the object is given by its contact points only: its shape is not drawn".into(),
    };
    let ObjectSpec::Beam { length, .. } = &sc.object else {
        // Any other object with a shape: its triangulation in O (a primitive's inscribed
        // mesh, or the mesh itself), undeformed (rigid and matrix objects have no
        // deflection field to draw).
        if let Some(shape) = &sc.shape {
            match crate::shape::to_mesh(shape, OBJECT_RESOLUTION, crate::shape::NormalMode::Face) {
                Ok(m) => {
                    v.mesh = Some(TriMesh {
                        vertices: m.vertices().iter().map(|p| [p.x, p.y, p.z]).collect(),
                        triangles: m.triangles().to_vec(),
                    });
                    v.note = format!("{}, as given (not deformed)", shape_words(shape));
                }
                Err(e) => v.note = format!("the object's shape is not drawn: {e}"),
            }
        }
        return v;
    };
    let radius = match &sc.shape {
        Some(crate::shape::Shape::Beam { radius, .. }) => *radius,
        _ => {
            let p = grasp.object.x0_oc[0].translation.vector;
            p.y.hypot(p.z)
        }
    };
    v.cylinder = Some(BeamShape {
        length: *length,
        radius,
    });
    v.note = format!("beam, length {} m, diameter {} m", length, 2.0 * radius);
    let beam = match &grasp.object.kind {
        ObjectKind::Beam(beam) => beam,
        ObjectKind::Fe(fe) => {
            v.note = format!(
                "FE rod, length {} m, diameter {} m; deflection relative to its section at O",
                length,
                2.0 * radius
            );
            fe_axis(&mut v, fe, grasp, limit, x_wo_limit, exaggeration, *length);
            return v;
        }
        _ => return v,
    };
    let (Some((d, r)), Some(xl)) = (limit, x_wo_limit) else {
        return v;
    };
    // The beam model's own deflection line at the limit: the load contact's push and
    // the external force along e_d at O's origin; the supports' reactions follow from
    // statics inside `deflection`.
    let lay = &beam.layout;
    let f1z = r.limit.f_c[lay.load][2];
    let wf = d.direction.wrench_w;
    let w_o = xl.rotation.inverse() * Vector3::new(wf[0], wf[1], wf[2]) * r.alpha_max;
    let w_d = w_o.dot(&lay.e_d);
    let ej = beam.young_modulus * beam.j_z;
    const SAMPLES: usize = 61;
    let xs: Vec<f64> = (0..SAMPLES)
        .map(|k| -0.5 * length + length * k as f64 / (SAMPLES - 1) as f64)
        .collect();
    let defl: Vec<f64> = xs
        .iter()
        .map(|&x| {
            crate::object::beam::deflection(
                ej,
                lay.x[1],
                lay.x[2],
                &[(lay.x[0], -f1z), (0.0, w_d)],
                x,
            )
            .0
        })
        .collect();
    let vmax = defl.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    if !vmax.is_finite() {
        return v;
    }
    let factor = exaggeration.unwrap_or_else(|| {
        if vmax > 0.0 {
            nice_floor(0.02 / vmax).max(1.0)
        } else {
            1.0
        }
    });
    v.exaggeration = factor;
    v.max_deflection = vmax;
    v.deformed_axis = xs
        .iter()
        .zip(&defl)
        .map(|(&x, &dv)| {
            let p = xl
                * nalgebra::Point3::from(Vector3::x() * x + lay.e_d.into_inner() * (dv * factor));
            [p.x, p.y, p.z]
        })
        .collect();
    v
}

/// The FE rod's axis at the limit state (docs/model.md section 11.2): the rod's own
/// nodal displacements under the limit's contact forces (finger on object, turned into
/// O by the undeformed contact frames, as C_obj is built), held at O's section, so the
/// deflection is relative to that section; in W through the limit pose, the deflection
/// multiplied by the stated factor.
fn fe_axis(
    v: &mut ObjectView,
    fe: &crate::object::fe_rod::FeContacts,
    grasp: &Grasp,
    limit: Option<(&ShowDirection, &AlphaMax)>,
    x_wo_limit: Option<&Isometry3<f64>>,
    exaggeration: Option<f64>,
    length: f64,
) {
    let (Some((_, r)), Some(xl)) = (limit, x_wo_limit) else {
        return;
    };
    let loads: Vec<crate::object::fe_rod::PointLoad> = grasp
        .object
        .x0_oc
        .iter()
        .zip(&r.limit.f_c)
        .map(|(x, f)| crate::object::fe_rod::PointLoad {
            point: x.translation.vector,
            force: x.rotation * Vector3::from(*f),
        })
        .collect();
    let u = fe.rod.nodal_displacements(&loads);
    const SAMPLES: usize = 61;
    let axis: Vec<(f64, Vector3<f64>)> = (0..SAMPLES)
        .map(|k| {
            let x = -0.5 * length + length * k as f64 / (SAMPLES - 1) as f64;
            (x, fe.rod.axis_motion(&u, x).fixed_rows::<3>(0).into_owned())
        })
        .collect();
    // Deflection: the transverse part (the axial one is drawn too, but is not bending).
    let vmax = axis.iter().fold(0.0f64, |m, (_, d)| m.max(d.y.hypot(d.z)));
    if !vmax.is_finite() {
        return;
    }
    let factor = exaggeration.unwrap_or_else(|| {
        if vmax > 0.0 {
            nice_floor(0.02 / vmax).max(1.0)
        } else {
            1.0
        }
    });
    v.exaggeration = factor;
    v.max_deflection = vmax;
    v.deformed_axis = axis
        .iter()
        .map(|(x, d)| {
            let p = xl * nalgebra::Point3::from(Vector3::x() * *x + d * factor);
            [p.x, p.y, p.z]
        })
        .collect();
}

#[cfg(test)]
mod tests {
    use super::nice_floor;

    #[test]
    fn nice_floor_is_a_one_two_five_value_not_above() {
        for (v, want) in [(0.0042, 0.002), (7.0, 5.0), (1.0, 1.0), (350.0, 200.0)] {
            let got = nice_floor(v);
            assert!((got - want).abs() <= 1e-12 * want, "{v}: {got} != {want}");
        }
    }
}
