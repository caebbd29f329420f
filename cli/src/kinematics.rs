//! `graspwell kinematics`: forward kinematics and pad-centre Jacobians at one q.

use std::fmt::Write;

use nalgebra::{Matrix3xX, Vector3};
use serde::Serialize;

use super::input::{Configuration, Hand};
use super::to_json;
use graspwell::error::Result;
use graspwell::hand::{HandData, forward_kinematics, point_jacobian};

/// The JSON report of `graspwell kinematics --json` (format `graspwell.kinematics`,
/// every field in docs/output.md; schema also in README.md). SI units,
/// full f64 precision, frames in monogram notation (X_WT: pose of tip link T in W).
#[derive(Debug, Serialize)]
pub(crate) struct KinematicsReport {
    pub hand: String,
    /// The file named on the command line.
    pub file: String,
    pub urdf: String,
    pub n_q: usize,
    /// Names of the joint variables, in the order of q.
    pub joint_order: Vec<String>,
    /// The configuration used (rad or m), in `joint_order`.
    pub q: Vec<f64>,
    /// `"given"` (from `--q`) or `"mid_range"` (`--q` omitted).
    pub q_source: &'static str,
    /// Joint-limit warnings (the kinematics are computed regardless).
    pub warnings: Vec<String>,
    pub fingers: Vec<FingerKinematics>,
}

#[derive(Debug, Serialize)]
pub(crate) struct FingerKinematics {
    pub name: String,
    pub base: String,
    pub tip: String,
    /// X_WT, the pose of the tip link frame T in W.
    pub x_wt: Pose,
    /// The pad centre in T (m): the hand file's tip_offset, or the `--tips` point.
    pub p_tpad: [f64; 3],
    /// The pad centre in W (m).
    pub p_wpad: [f64; 3],
    /// d p_W,pad / d q (3 x n_q, rows x, y, z of W; m/rad for revolute columns,
    /// dimensionless for prismatic ones). Columns of joints not on the finger's chain
    /// are zero.
    pub jacobian: [Vec<f64>; 3],
}

#[derive(Debug, Serialize)]
pub(crate) struct Pose {
    /// p_WT (m).
    pub translation: [f64; 3],
    /// R_WT, row-major: `rotation[i][j]` is row i, column j.
    pub rotation: [[f64; 3]; 3],
    /// R_WT as a unit quaternion (w, x, y, z), sign chosen so that w >= 0.
    pub quaternion_wxyz: [f64; 4],
}

pub(crate) fn report(h: &Hand, c: &Configuration) -> KinematicsReport {
    let m = &h.model;
    let mut data = HandData::new(m);
    forward_kinematics(m, &mut data, &c.q);
    let mut jac = Matrix3xX::zeros(m.nq());
    let fingers = m
        .fingers
        .iter()
        .enumerate()
        .map(|(k, f)| {
            point_jacobian(m, &data, k, &Vector3::from(f.pad.p_tpad), &mut jac);
            let x = &data.x_wt[k];
            let r = x.rotation.to_rotation_matrix();
            let mut quat = *x.rotation.quaternion();
            if quat.w < 0.0 {
                quat = -quat;
            }
            let p = data.p_wpad[k];
            FingerKinematics {
                name: f.name.clone(),
                base: f.base_link.clone(),
                tip: f.tip_link.clone(),
                x_wt: Pose {
                    translation: x.translation.vector.into(),
                    rotation: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
                    quaternion_wxyz: [quat.w, quat.i, quat.j, quat.k],
                },
                p_tpad: f.pad.p_tpad,
                p_wpad: [p.x, p.y, p.z],
                jacobian: std::array::from_fn(|i| jac.row(i).iter().copied().collect()),
            }
        })
        .collect();
    KinematicsReport {
        hand: m.name.clone(),
        file: h.file.display().to_string(),
        urdf: h.urdf.display().to_string(),
        n_q: m.nq(),
        joint_order: m.joints.iter().map(|j| j.name.clone()).collect(),
        q: c.q.clone(),
        q_source: if c.mid_range { "mid_range" } else { "given" },
        warnings: c.warnings.clone(),
        fingers,
    }
}

pub(crate) fn render(h: &Hand, c: &Configuration, json: bool) -> Result<String> {
    let r = report(h, c);
    if json {
        to_json(&graspwell::report::Versioned::new("kinematics", &r))
    } else {
        Ok(table(h, &r))
    }
}

/// Fixed-point with 6 decimals (1 um for lengths), wide enough for signs.
fn f6(v: f64) -> String {
    // No "-0.000000" for round-off around zero.
    let v = if v.abs() < 5e-7 { 0.0 } else { v };
    format!("{v:>10.6}")
}

fn vec3(v: &[f64; 3]) -> String {
    format!("{} {} {}", f6(v[0]), f6(v[1]), f6(v[2]))
}

// `write!` to a String cannot fail; the results are ignored on purpose.
fn table(h: &Hand, r: &KinematicsReport) -> String {
    let m = &h.model;
    let mut s = String::new();
    let _ = writeln!(s, "hand '{}' ({})", r.hand, r.file);
    let _ = writeln!(
        s,
        "units: m, rad; frames: W = URDF root, T = tip link; values rounded (use --json for full precision)"
    );
    let _ = writeln!(s);
    if r.q_source == "mid_range" {
        let _ = writeln!(
            s,
            "q (n_q = {}): --q not given, using the mid-range configuration",
            r.n_q
        );
    } else {
        let _ = writeln!(s, "q (n_q = {}), in the joint order:", r.n_q);
    }
    let name_w = r.joint_order.iter().map(|n| n.len()).max().unwrap_or(0);
    for (i, (name, v)) in r.joint_order.iter().zip(&r.q).enumerate() {
        let _ = writeln!(
            s,
            "  q[{i}] {name:<name_w$} = {} {}",
            f6(*v),
            super::input::unit(m.joints[i].kind)
        );
    }
    for (k, f) in r.fingers.iter().enumerate() {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "finger '{}' (base '{}', tip '{}')",
            f.name, f.base, f.tip
        );
        let x = &f.x_wt;
        let _ = writeln!(s, "  X_WT  p_WT (m)        {}", vec3(&x.translation));
        for (i, row) in x.rotation.iter().enumerate() {
            let label = if i == 0 { "R_WT" } else { "" };
            let _ = writeln!(s, "        {label:<16}{}", vec3(row));
        }
        let qt = x.quaternion_wxyz;
        let _ = writeln!(
            s,
            "        quat (w x y z)  {} {} {} {}",
            f6(qt[0]),
            f6(qt[1]),
            f6(qt[2]),
            f6(qt[3])
        );
        let point = if h.bare { "tip point" } else { "pad centre" };
        let _ = writeln!(
            s,
            "  {:<22}{}   (p_T = {})",
            format!("{point} p_W (m)"),
            vec3(&f.p_wpad),
            vec3(&f.p_tpad).trim_start()
        );
        // Only this finger's columns: the others are zero by construction. (A flag per
        // variable, not a search of `cols`: a chain can have 100,000 joints.)
        let mut cols: Vec<usize> = Vec::new();
        let mut listed = vec![false; r.n_q];
        for cj in &m.fingers[k].joints {
            if !std::mem::replace(&mut listed[cj.var], true) {
                cols.push(cj.var);
            }
        }
        if cols.is_empty() {
            let _ = writeln!(
                s,
                "  no movable joints: the {point} is fixed in W, its Jacobian is zero"
            );
            continue;
        }
        let _ = writeln!(
            s,
            "  Jacobian of the {point} in W, d p_W / d q (m/rad or m/m): {} of {} columns{}",
            cols.len(),
            r.n_q,
            if cols.len() < r.n_q {
                ", the others are zero"
            } else {
                ""
            }
        );
        let w = cols
            .iter()
            .map(|&v| r.joint_order[v].len())
            .max()
            .unwrap_or(0)
            .max(10);
        let mut head = String::from("       ");
        for &v in &cols {
            let _ = write!(head, " {:>w$}", r.joint_order[v]);
        }
        let _ = writeln!(s, "{}", head.trim_end());
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let mut line = format!("    {axis}  ");
            for &v in &cols {
                let _ = write!(line, " {:>w$}", f6(f.jacobian[i][v]).trim_start());
            }
            let _ = writeln!(s, "{line}");
        }
    }
    s
}
