//! `graspwell hand`: a summary of a validated hand, as a table or JSON.

use std::fmt::Write;

use serde::Serialize;

use super::input::{Hand, unit};
use super::{finite, num, to_json};
use graspwell::error::Result;
use graspwell::hand::{HandModel, JointKind};

/// The JSON report of `graspwell hand --json` (format `graspwell.hand`, every field in
/// docs/output.md; schema also in README.md). SI units; `null`
/// stands for an unbounded limit, a missing effort limit or a missing gain.
#[derive(Debug, Serialize)]
pub(crate) struct HandReport {
    pub name: String,
    /// The file named on the command line.
    pub file: String,
    pub urdf: String,
    /// True for a bare URDF with `--tips` (no pad data, no gains).
    pub bare_urdf: bool,
    pub n_q: usize,
    /// Names of the joint variables, in the order of q.
    pub joint_order: Vec<String>,
    /// The joint variables, in the order of q.
    pub joints: Vec<JointReport>,
    pub fingers: Vec<FingerReport>,
}

#[derive(Debug, Serialize)]
pub(crate) struct JointReport {
    /// Position in q.
    pub index: usize,
    pub name: String,
    pub kind: JointKind,
    /// Limits (rad or m); null when unbounded (continuous joint).
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    /// URDF effort limit (N m or N); null when the URDF gives none.
    pub effort: Option<f64>,
    /// URDF velocity limit (rad/s or m/s).
    pub velocity: f64,
    /// Default servo gain k_p (in `kp_unit`); null for a bare URDF.
    pub kp: Option<f64>,
    /// Unit of the joint value and limits: "rad" (revolute) or "m" (prismatic).
    pub unit: &'static str,
    /// Unit of `effort`: "N m" (revolute) or "N" (prismatic).
    pub effort_unit: &'static str,
    /// Unit of `kp`: "N m/rad" (revolute) or "N/m" (prismatic).
    pub kp_unit: &'static str,
    /// The finger whose servo drives this joint.
    pub finger: Option<String>,
}

#[derive(Debug, Serialize)]
pub(crate) struct FingerReport {
    pub name: String,
    pub base: String,
    pub tip: String,
    pub pad: PadReport,
    /// The finger's structural compliance c_s (m/N, 0: rigid links).
    pub structural_compliance: f64,
    /// The contact model of its pad (docs/model.md section 11.3): `{"model": "point"}`
    /// or `{"model": "soft", "torsional_compliance": rad/(N m), "friction_length": m}`.
    pub contact: graspwell::contact::ContactModel,
    /// Movable URDF joints of the chain from W to the tip, base to tip.
    pub joints: Vec<ChainJointReport>,
}

#[derive(Debug, Serialize)]
pub(crate) struct PadReport {
    /// Pad centre in the tip link frame T (m).
    pub tip_offset: [f64; 3],
    /// m.
    pub radius: f64,
    /// m/N.
    pub compliance_normal: f64,
    /// m/N.
    pub compliance_tangential: f64,
    pub mu: f64,
}

#[derive(Debug, Serialize)]
pub(crate) struct ChainJointReport {
    /// URDF name of this joint.
    pub name: String,
    pub kind: JointKind,
    /// The entry of q that drives it: `joint value = multiplier * q[q_index] + offset`.
    pub q_index: usize,
    pub multiplier: f64,
    pub offset: f64,
    /// For a mimic joint, the name of the joint variable it follows; else null.
    pub mimics: Option<String>,
}

/// The finger that owns (holds the servo of) each variable, if any.
fn owners(model: &HandModel) -> Vec<Option<usize>> {
    let mut owner = vec![None; model.nq()];
    for (k, f) in model.fingers.iter().enumerate() {
        for &v in &f.own_vars {
            owner[v].get_or_insert(k);
        }
    }
    owner
}

pub(crate) fn report(h: &Hand) -> HandReport {
    let m = &h.model;
    let owner = owners(m);
    HandReport {
        name: m.name.clone(),
        file: h.file.display().to_string(),
        urdf: h.urdf.display().to_string(),
        bare_urdf: h.bare,
        n_q: m.nq(),
        joint_order: m.joints.iter().map(|j| j.name.clone()).collect(),
        joints: m
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| JointReport {
                index: i,
                name: j.name.clone(),
                kind: j.kind,
                lower: finite(j.lower),
                upper: finite(j.upper),
                effort: finite(j.effort),
                velocity: j.velocity,
                kp: finite(m.kp[i]),
                unit: unit(j.kind),
                effort_unit: effort_unit(j.kind),
                kp_unit: gain_unit(j.kind),
                finger: owner[i].map(|k| m.fingers[k].name.clone()),
            })
            .collect(),
        fingers: m
            .fingers
            .iter()
            .map(|f| FingerReport {
                name: f.name.clone(),
                base: f.base_link.clone(),
                tip: f.tip_link.clone(),
                pad: PadReport {
                    tip_offset: f.pad.p_tpad,
                    radius: f.pad.radius,
                    compliance_normal: f.pad.c_normal,
                    compliance_tangential: f.pad.c_tangential,
                    mu: f.pad.mu,
                },
                structural_compliance: f.structural_compliance,
                contact: f.contact,
                joints: f
                    .joints
                    .iter()
                    .map(|cj| ChainJointReport {
                        name: cj.name.clone(),
                        kind: cj.kind,
                        q_index: cj.var,
                        multiplier: cj.multiplier,
                        offset: cj.offset,
                        mimics: (m.joints[cj.var].name != cj.name)
                            .then(|| m.joints[cj.var].name.clone()),
                    })
                    .collect(),
            })
            .collect(),
    }
}

pub(crate) fn render(h: &Hand, json: bool) -> Result<String> {
    let r = report(h);
    if json {
        to_json(&graspwell::report::Versioned::new("hand", &r))
    } else {
        Ok(table(&r))
    }
}

fn kind_name(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

fn effort_unit(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "N m",
        JointKind::Prismatic => "N",
    }
}

fn gain_unit(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "N m/rad",
        JointKind::Prismatic => "N/m",
    }
}

fn limits(j: &JointReport) -> String {
    match (j.lower, j.upper) {
        (None, None) => "unbounded".into(),
        (lo, hi) => format!(
            "[{}, {}] {}",
            num(lo.unwrap_or(f64::NEG_INFINITY)),
            num(hi.unwrap_or(f64::INFINITY)),
            unit(j.kind)
        ),
    }
}

/// One chain joint as (fixed-width columns, the rest).
fn joint_row(
    r: &HandReport,
    f: &FingerReport,
    cj: &ChainJointReport,
    name_w: usize,
) -> (String, String) {
    let var = &r.joints[cj.q_index];
    let kind = format!(
        "q[{}] {:<name_w$}  {:<9}",
        cj.q_index,
        cj.name,
        kind_name(cj.kind)
    );
    if let Some(src) = &cj.mimics {
        return (
            kind,
            format!(
                "mimics '{}': value = {} * q[{}] + {} {} (no gain of its own)",
                src,
                num(cj.multiplier),
                cj.q_index,
                num(cj.offset),
                unit(cj.kind)
            ),
        );
    }
    let effort = var.effort.map_or("none".to_string(), |e| {
        format!("{} {}", num(e), effort_unit(var.kind))
    });
    let kp = match (&var.finger, var.kp) {
        (Some(owner), Some(kp)) if owner != &f.name => {
            format!("{} {} (finger '{owner}')", num(kp), gain_unit(var.kind))
        }
        (_, Some(kp)) => format!("{} {}", num(kp), gain_unit(var.kind)),
        (_, None) => "none".into(),
    };
    (
        format!("{kind}  limits {:<24} effort {:<10}", limits(var), effort),
        format!("kp {kp}"),
    )
}

// `write!` to a String cannot fail; the results are ignored on purpose.
fn table(r: &HandReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "hand '{}'", r.name);
    let _ = writeln!(s, "  file: {}", r.file);
    if r.bare_urdf {
        let _ = writeln!(
            s,
            "  bare URDF: fingers from --tips, mounted on the URDF root; no pads, gains or friction"
        );
    } else {
        let _ = writeln!(s, "  URDF: {}", r.urdf);
    }
    let _ = writeln!(
        s,
        "  {} finger{}, {} joint variable{} (n_q)",
        r.fingers.len(),
        if r.fingers.len() == 1 { "" } else { "s" },
        r.n_q,
        if r.n_q == 1 { "" } else { "s" }
    );
    let name_w = r
        .fingers
        .iter()
        .flat_map(|f| f.joints.iter().map(|j| j.name.len()))
        .max()
        .unwrap_or(0);
    for f in &r.fingers {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "finger '{}': base link '{}', tip link '{}'",
            f.name, f.base, f.tip
        );
        let p = &f.pad;
        let o = p.tip_offset;
        if r.bare_urdf {
            let _ = writeln!(
                s,
                "  tip point: ({}, {}, {}) m in '{}'",
                num(o[0]),
                num(o[1]),
                num(o[2]),
                f.tip
            );
        } else {
            let _ = writeln!(
                s,
                "  pad: centre ({}, {}, {}) m in '{}', radius {} m",
                num(o[0]),
                num(o[1]),
                num(o[2]),
                f.tip,
                num(p.radius)
            );
            let _ = writeln!(
                s,
                "       compliance normal {:e} m/N, tangential {:e} m/N; mu {}",
                p.compliance_normal,
                p.compliance_tangential,
                num(p.mu)
            );
        }
        if f.structural_compliance != 0.0 {
            let _ = writeln!(
                s,
                "  structural compliance {:e} m/N",
                f.structural_compliance
            );
        } else {
            let _ = writeln!(s, "  structural compliance 0 m/N (rigid links)");
        }
        if let graspwell::contact::ContactModel::Soft {
            torsional_compliance,
            friction_length,
        } = f.contact
        {
            let _ = writeln!(
                s,
                "  soft-finger contact: torsional compliance {:e} rad/(N m), friction length {} m",
                torsional_compliance,
                num(friction_length)
            );
        }
        if f.joints.is_empty() {
            let _ = writeln!(s, "  no movable joints (the tip is fixed in W)");
            continue;
        }
        let _ = writeln!(s, "  joints, base to tip:");
        let rows: Vec<(String, String)> = f
            .joints
            .iter()
            .map(|cj| joint_row(r, f, cj, name_w))
            .collect();
        for (head, rest) in rows {
            let _ = writeln!(s, "    {head}  {rest}");
        }
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "joint order of q (n_q = {}):", r.n_q);
    if r.joints.is_empty() {
        let _ = writeln!(s, "  (none: no finger has a movable joint)");
    }
    for j in &r.joints {
        let _ = writeln!(
            s,
            "  q[{}] {}{}",
            j.index,
            j.name,
            j.finger
                .as_ref()
                .map_or(String::new(), |f| format!("  (finger '{f}')"))
        );
    }
    s
}
