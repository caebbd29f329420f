//! Studies over a scenario: the table of alpha_max per direction and object variant
//! (the paper's Table 1), sweeps of alpha_max against a parameter (Figure 4), and the
//! optimal squeeze of the scenario's grasp against a task.

use crate::analysis::Grasp;
use crate::analysis::{
    AlphaMax, Preloaded, UNCONTROLLABLE_REMEDY, Workspace, alpha_max, alpha_max_linear, preload,
    result_label,
};
use crate::analysis::{OptimalSqueeze, optimal_squeeze as cone_programme};
use crate::error::Result;
use crate::io::{Scenario, Task};
use crate::report::{DirectionInput, FORMAT_VERSION, GraspReport};

/// alpha_max for every direction (rows) and object variant (columns).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Table {
    /// Row labels.
    pub directions: Vec<String>,
    /// Column labels.
    pub variants: Vec<String>,
    /// `cells[row][col]`.
    pub cells: Vec<Vec<AlphaMax>>,
    /// The preload of each column: forces in contact frames (N), per contact.
    pub preload_forces: Vec<Vec<[f64; 3]>>,
    /// The preload of each column: per contact, the part of the pad's compression
    /// its finger could not follow (m, [`Preloaded::untracked`]).
    pub preload_untracked: Vec<Vec<f64>>,
    /// The placement and tracking tolerances of the first column's preload (m).
    pub tolerances: [f64; 2],
    /// The executable grasp of each column (variant): q, q_ref, torques, contact
    /// points, normals and forces, X_WO, and that column's alpha_max per direction.
    pub grasps: Vec<GraspReport>,
}

/// Preload the grasp of one variant and evaluate every direction of the scenario, on
/// `ws` (made for the scenario's grasp on the first call: every variant has the same
/// contacts and joints, so one workspace serves them all).
fn column<'s>(
    sc: &'s Scenario,
    young_modulus: Option<f64>,
    lambda: f64,
    mu_scale: f64,
    ws: &mut Option<Workspace>,
) -> Result<(Vec<AlphaMax>, Preloaded, Grasp<'s>)> {
    let (grasp, squeeze) = sc.grasp_with(young_modulus, lambda, mu_scale)?;
    let pre =
        preload(&grasp, &squeeze, &sc.q_start, &sc.settings).map_err(|e| sc.locate_error(e))?;
    let ws = ws.get_or_insert_with(|| Workspace::new(&grasp));
    let mut out = Vec::with_capacity(sc.directions.len());
    for d in &sc.directions {
        // A path that fails (it stalls on a degenerate grasp) is the scenario's fault,
        // like a preload that fails: name its file and field.
        let r = if sc.linear {
            alpha_max_linear(&grasp, &pre, &d.direction, &sc.settings, ws)
        } else {
            alpha_max(&grasp, &pre, &d.direction, &sc.settings, ws)
        }
        .map_err(|e| sc.locate_error(e))?;
        out.push(r);
    }
    Ok((out, pre, grasp))
}

/// The table of a scenario: every direction against every variant (each column the
/// scenario with its variant's overrides: Young modulus, squeeze, friction scale).
pub fn evaluate_table(sc: &Scenario) -> Result<Table> {
    let mut cols = Vec::new();
    let mut preload_forces = Vec::new();
    let mut preload_untracked = Vec::new();
    let mut tolerances = [0.0; 2];
    let mut grasps = Vec::with_capacity(sc.variants.len());
    let mut ws = None;
    for (k, v) in sc.variants.iter().enumerate() {
        let (c, pre, grasp) = column(
            sc,
            v.young_modulus,
            v.lambda.unwrap_or(sc.squeeze.lambda),
            v.mu_scale.unwrap_or(1.0),
            &mut ws,
        )?;
        let inputs: Vec<DirectionInput> = sc
            .directions
            .iter()
            .zip(&c)
            .map(|(d, r)| DirectionInput {
                name: &d.name,
                direction: &d.direction,
                alpha_max: r.alpha_max,
                binding: &r.binding,
                required: None,
            })
            .collect();
        grasps.push(GraspReport::new(&grasp, &pre, sc.linear, &inputs)?);
        preload_forces.push(pre.forces().chunks(3).map(|c| [c[0], c[1], c[2]]).collect());
        preload_untracked.push(pre.untracked.clone());
        if k == 0 {
            tolerances = [pre.ik_tolerance, pre.track_tolerance];
        }
        cols.push(c);
    }
    let cells = (0..sc.directions.len())
        .map(|r| cols.iter().map(|c| c[r].clone()).collect())
        .collect();
    Ok(Table {
        directions: sc.directions.iter().map(|d| d.name.clone()).collect(),
        variants: sc.variants.iter().map(|v| v.label.clone()).collect(),
        cells,
        preload_forces,
        preload_untracked,
        tolerances,
        grasps,
    })
}

/// A parameter that a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepParam {
    /// The beam's Young modulus (Pa).
    YoungModulus,
    /// The squeeze intensity lambda (N).
    Lambda,
    /// A factor on every contact's friction coefficient.
    MuScale,
}

impl SweepParam {
    /// The parameter named on the command line (`young_modulus` or `E`, `lambda`,
    /// `mu_scale`).
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "young_modulus" | "E" => Some(SweepParam::YoungModulus),
            "lambda" => Some(SweepParam::Lambda),
            "mu_scale" => Some(SweepParam::MuScale),
            _ => None,
        }
    }

    /// Its name in CSV headers and messages.
    pub fn name(self) -> &'static str {
        match self {
            SweepParam::YoungModulus => "young_modulus",
            SweepParam::Lambda => "lambda",
            SweepParam::MuScale => "mu_scale",
        }
    }

    /// Unit of the parameter, for axis labels.
    pub fn unit(self) -> &'static str {
        match self {
            SweepParam::YoungModulus => "Pa",
            SweepParam::Lambda => "N",
            SweepParam::MuScale => "-",
        }
    }
}

/// One point of a sweep: the parameter value and alpha_max for every direction.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepPoint {
    /// The parameter's value (its unit: [`SweepParam::unit`]).
    pub value: f64,
    /// alpha_max per direction, in the scenario's order.
    pub results: Vec<AlphaMax>,
}

/// alpha_max for every direction of the scenario at each value of `param`.
pub fn sweep(sc: &Scenario, param: SweepParam, values: &[f64]) -> Result<Vec<SweepPoint>> {
    let mut out = Vec::with_capacity(values.len());
    sweep_with(sc, param, values, |value, results| {
        out.push(SweepPoint {
            value,
            results: results.to_vec(),
        })
    })?;
    Ok(out)
}

/// [`sweep`], handing each point to `f` (the value, then alpha_max for every direction)
/// instead of keeping it: a caller that keeps only what it prints (a CSV row, a plotted
/// value) needs memory for that, not for every limit state of every point. One
/// workspace serves the whole sweep. Stops at the first value that fails.
pub fn sweep_with(
    sc: &Scenario,
    param: SweepParam,
    values: &[f64],
    mut f: impl FnMut(f64, &[AlphaMax]),
) -> Result<()> {
    let mut ws = None;
    for &v in values {
        let (e, lambda, mu) = match param {
            SweepParam::YoungModulus => (Some(v), sc.squeeze.lambda, 1.0),
            SweepParam::Lambda => (None, v, 1.0),
            SweepParam::MuScale => (None, sc.squeeze.lambda, v),
        };
        let (results, _, _) = column(sc, e, lambda, mu, &mut ws)?;
        f(v, &results);
    }
    Ok(())
}

/// The report of a table as `graspwell evaluate --json` prints it (and the Python
/// package returns it): format `graspwell.evaluate` and its version, the scenario,
/// units, mode, the cells with their binding constraint's label (and, for an
/// uncontrollable direction, the remedy), the preload's forces and untracked
/// compression, the tolerances used, and the executable grasp of each variant
/// (`grasps`). Serialise it with serde; `docs/output.md` documents every field.
#[derive(serde::Serialize)]
pub struct TableReport<'a> {
    format: &'static str,
    version: u32,
    scenario: String,
    units: &'static str,
    mode: &'static str,
    lambda: f64,
    directions: &'a [String],
    variants: &'a [String],
    /// cells[row][col] with the binding constraint's label added.
    cells: Vec<Vec<CellReport<'a>>>,
    preload_forces: &'a [Vec<[f64; 3]>],
    /// Per column and contact, the pad compression its finger could not follow (m).
    preload_untracked: &'a [Vec<f64>],
    /// Placement (IK) tolerance used (m).
    ik_tolerance: f64,
    /// Preload tracking tolerance used (m).
    track_tolerance: f64,
    /// One executable grasp per variant, in `variants` order.
    grasps: &'a [GraspReport],
}

/// One cell of a [`TableReport`]: alpha_max and its limit state, with a label.
#[derive(serde::Serialize)]
pub struct CellReport<'a> {
    binding_label: String,
    #[serde(flatten)]
    result: &'a AlphaMax,
}

impl<'a> TableReport<'a> {
    /// The report of table `t` of scenario `sc`.
    pub fn new(sc: &Scenario, t: &'a Table) -> Self {
        TableReport {
            format: "graspwell.evaluate",
            version: FORMAT_VERSION,
            scenario: sc.path.display().to_string(),
            units: "SI: alpha_max in N per unit force direction (N m for moments), forces N, q rad, energy and work J",
            mode: if sc.linear { "linear" } else { "continuation" },
            lambda: sc.squeeze.lambda,
            directions: &t.directions,
            variants: &t.variants,
            cells: t
                .cells
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|c| CellReport {
                            binding_label: match c.unresisted {
                                Some(_) => format!(
                                    "{}; {UNCONTROLLABLE_REMEDY}",
                                    result_label(c, sc.e_max, &sc.hand.model, &sc.fingers)
                                ),
                                None => result_label(c, sc.e_max, &sc.hand.model, &sc.fingers),
                            },
                            result: c,
                        })
                        .collect()
                })
                .collect(),
            preload_forces: &t.preload_forces,
            preload_untracked: &t.preload_untracked,
            ik_tolerance: t.tolerances[0],
            track_tolerance: t.tolerances[1],
            grasps: &t.grasps,
        }
    }
}

/// The optimal internal forces (docs/model.md section 6) of the scenario's own grasp
/// (its first variant's object, its squeeze) against `task`: the task checked against
/// the scenario, the grasp placed and preloaded, then the cone programme. What
/// `graspwell optimize-squeeze` and the Python package's `optimize_squeeze` report.
pub fn optimize_squeeze(sc: &Scenario, task: &Task) -> Result<OptimalSqueeze> {
    crate::io::check_task(sc, task)?;
    let grasp = sc.grasp(None)?;
    let pre =
        preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).map_err(|e| sc.locate_error(e))?;
    let mut ws = Workspace::new(&grasp);
    cone_programme(&grasp, &pre, &task.directions, &sc.settings, &mut ws)
}
