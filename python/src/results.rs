//! The typed results of the Python package: frozen classes over the library's own result
//! types, with NumPy arrays (float64, read-only) for vectors and matrices, a `__repr__`,
//! and `to_dict()` giving plain Python data (dicts, lists, floats) with the field names
//! of the command line's `--json` output, ready for `json.dumps`.
//!
//! Each class owns a copy of (or an `Arc` to) the library value it shows, so results
//! outlive the scenario that made them. Arrays are made on each attribute access from
//! the library's f64 values, bit for bit; they are read-only, since the result they
//! come from is immutable. Units are SI (m, N, N m, rad, J).

use std::sync::Arc;

use graspwell::analysis::{
    AlphaMax, Binding, LimitState as LibLimit, OptimalSqueeze, Preloaded, SqueezeStatus,
};
use graspwell::error::Error;
use graspwell::planner::{
    Candidate as LibCandidate, ContactReport, Counts as LibCounts, DirectionResult,
    InfeasibleCounts as LibInfeasibleCounts, PlanResult as LibPlan,
};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

use crate::{to_object, to_py, value_to_py};

/// `numpy.frombuffer`, imported once.
static FROMBUFFER: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// A read-only float64 NumPy array of `shape` (row-major) holding exactly `data`.
pub(crate) fn array<'py>(
    py: Python<'py>,
    data: &[f64],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    if shape.iter().product::<usize>() != data.len() {
        return Err(to_py(
            py,
            Error::Internal(format!(
                "{} values do not fill an array of shape {shape:?}",
                data.len()
            )),
        ));
    }
    // The bytes object is the array's immutable buffer (so the array is read-only);
    // native byte order, as float64 is.
    let bytes = PyBytes::new_with(py, std::mem::size_of_val(data), |b| {
        for (chunk, v) in b.chunks_exact_mut(8).zip(data) {
            chunk.copy_from_slice(&v.to_ne_bytes());
        }
        Ok(())
    })?;
    let a = FROMBUFFER
        .import(py, "numpy", "frombuffer")?
        .call1((bytes, intern!(py, "float64")))?;
    if shape.len() == 1 {
        Ok(a)
    } else {
        a.call_method1(intern!(py, "reshape"), (PyTuple::new(py, shape)?,))
    }
}

/// An (n, 3) array of 3-vectors.
fn rows3<'py>(py: Python<'py>, v: &[[f64; 3]]) -> PyResult<Bound<'py, PyAny>> {
    array(py, v.as_flattened(), &[v.len(), 3])
}

/// The name serde gives a unit enum variant (the JSON's): "friction", "no_squeeze", "+y".
fn serde_name<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        // A variant with data: its tag.
        Ok(serde_json::Value::Object(o)) => o.keys().next().cloned().unwrap_or_default(),
        Ok(other) => other.to_string(),
        Err(_) => String::new(),
    }
}

/// Python's `repr` of a value (strings quoted, floats and None as Python prints them).
pub(crate) fn r<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> String {
    use pyo3::IntoPyObjectExt;
    v.into_bound_py_any(py)
        .and_then(|o| o.repr().map(|s| s.to_string()))
        .unwrap_or_else(|_| "?".to_string())
}

/// One constraint of docs/model.md section 5: its kind and the contact or joint it
/// concerns. Equal constraints compare equal and hash alike.
#[pyclass(frozen, eq, hash, module = "graspwell._graspwell")]
#[derive(PartialEq, Eq, Hash)]
pub struct Constraint {
    kind: String,
    describe: &'static str,
    contact: Option<usize>,
    joint: Option<usize>,
}

impl Constraint {
    pub(crate) fn new(b: &Binding) -> Self {
        Constraint {
            kind: serde_name(&b.kind),
            describe: b.kind.describe(),
            contact: b.contact,
            joint: b.joint,
        }
    }
}

#[pymethods]
impl Constraint {
    /// Which constraint: "contact", "friction", "energy", "stress", "stability",
    /// "joint_limit", "effort", "uncontrollable" or "cap" (alpha_cap reached).
    #[getter]
    fn kind(&self) -> &str {
        &self.kind
    }
    /// The kind in words ("friction", "contact lost", "not reached", ...).
    #[getter]
    fn describe(&self) -> &'static str {
        self.describe
    }
    /// Contact index (contact, friction), in the scenario's contact order; else None.
    #[getter]
    fn contact(&self) -> Option<usize> {
        self.contact
    }
    /// Joint variable index (joint limit, effort), in the order of q; else None.
    #[getter]
    fn joint(&self) -> Option<usize> {
        self.joint
    }
    /// {"kind", "contact", "joint"}, as in the JSON.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("kind", &self.kind)?;
        d.set_item("contact", self.contact)?;
        d.set_item("joint", self.joint)?;
        Ok(d)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Constraint(kind={}, contact={}, joint={})",
            r(py, &self.kind),
            r(py, self.contact),
            r(py, self.joint)
        )
    }
}

fn constraints<'py>(py: Python<'py>, bs: &[Binding]) -> PyResult<Bound<'py, PyList>> {
    PyList::new(py, bs.iter().map(Constraint::new))
}

/// The deformed state at alpha_max (docs/model.md section 5).
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct LimitState {
    s: LibLimit,
}

#[pymethods]
impl LimitState {
    /// Contact forces in the contact frames C_i (N), shape (n, 3): (f_x, f_y, f_z),
    /// z the inward normal.
    #[getter]
    fn f_c<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows3(py, &self.s.f_c)
    }
    /// Each contact's moment about its inward normal (N m), shape (n,): a soft-finger
    /// contact's m_n (docs/model.md section 11.3), 0 at a point contact.
    #[getter]
    fn m_n<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.s.m_n, &[self.s.m_n.len()])
    }
    /// Translation of O's origin from the preloaded pose, in the initial O frame (m),
    /// shape (3,).
    #[getter]
    fn displacement<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.s.displacement, &[3])
    }
    /// Rotation vector of R_O0O (rad), shape (3,).
    #[getter]
    fn rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.s.rotation, &[3])
    }
    /// Joint values q (rad or m), in the hand's joint order.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.s.q, &[self.s.q.len()])
    }
    /// Joint torques J^T f (N m, or N for prismatic joints), in the order of q.
    #[getter]
    fn torques<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.s.torques, &[self.s.torques.len()])
    }
    /// Elastic energy stored in the object (J).
    #[getter]
    fn energy(&self) -> f64 {
        self.s.energy
    }
    /// Work done by the disturbance along the path (J).
    #[getter]
    fn work(&self) -> f64 {
        self.s.work
    }
    /// Largest equilibrium residual |G f + w_ext,O| along the path (N and N m).
    #[getter]
    fn max_residual(&self) -> f64 {
        self.s.max_residual
    }
    /// The same relative to the load |w_ext| at that point.
    #[getter]
    fn max_residual_rel(&self) -> f64 {
        self.s.max_residual_rel
    }
    /// The JSON's `limit` object as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_object(py, &self.s)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "LimitState(contacts={}, joints={}, energy={}, work={})",
            self.s.f_c.len(),
            self.s.q.len(),
            r(py, self.s.energy),
            r(py, self.s.work)
        )
    }
}

/// One alpha_max evaluation (docs/model.md section 5): the largest disturbance
/// magnitude along a direction with every constraint holding, what binds, and the
/// state there.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct AlphaMaxResult {
    r: AlphaMax,
    label: String,
    mode: &'static str,
    binding: Py<Constraint>,
    limit: Py<LimitState>,
}

impl AlphaMaxResult {
    pub(crate) fn new(py: Python<'_>, r: AlphaMax, label: String, linear: bool) -> PyResult<Self> {
        Ok(AlphaMaxResult {
            binding: Py::new(py, Constraint::new(&r.binding))?,
            limit: Py::new(py, LimitState { s: r.limit.clone() })?,
            r,
            label,
            mode: if linear { "linear" } else { "continuation" },
        })
    }
}

#[pymethods]
impl AlphaMaxResult {
    /// The largest alpha with every constraint holding along the path (N for a unit
    /// force direction, N m for a unit moment).
    #[getter]
    fn alpha_max(&self) -> f64 {
        self.r.alpha_max
    }
    /// The binding constraint (kind "cap" when alpha_cap was reached first).
    #[getter]
    fn binding(&self, py: Python<'_>) -> Py<Constraint> {
        self.binding.clone_ref(py)
    }
    /// The binding constraint for people: "friction at contact 2 (f3)".
    #[getter]
    fn binding_label(&self) -> &str {
        &self.label
    }
    /// The contact the binding constraint concerns (contact lost, friction), or None.
    #[getter]
    fn contact(&self) -> Option<usize> {
        self.r.binding.contact
    }
    /// "continuation" (geometry updated along the path) or "linear" (closed form at the
    /// preloaded geometry).
    #[getter]
    fn mode(&self) -> &'static str {
        self.mode
    }
    /// Every constraint at (or within tolerance of) its bound at the limit.
    #[getter]
    fn active<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        constraints(py, &self.r.active)
    }
    /// The state at alpha_max.
    #[getter]
    fn limit(&self, py: Python<'_>) -> Py<LimitState> {
        self.limit.clone_ref(py)
    }
    /// Accepted continuation steps.
    #[getter]
    fn steps(&self) -> usize {
        self.r.steps
    }
    /// State evaluations in all.
    #[getter]
    fn evaluations(&self) -> usize {
        self.r.evaluations
    }
    /// For an uncontrollable direction, the unit wrench in W (force; moment about O's
    /// origin) no contact force resists, shape (6,); else None.
    #[getter]
    fn unresisted<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.r.unresisted.map(|u| array(py, &u, &[6])).transpose()
    }
    /// The JSON's fields (those of a `graspwell evaluate --json` cell: `binding_label`
    /// and the library's result), plus `mode`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = to_object(py, &self.r)?;
        d.set_item("binding_label", &self.label)?;
        d.set_item("mode", self.mode)?;
        Ok(d)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "AlphaMaxResult(alpha_max={}, binding={}, mode={}, steps={}, evaluations={})",
            r(py, self.r.alpha_max),
            r(py, &self.label),
            r(py, self.mode),
            self.r.steps,
            self.r.evaluations
        )
    }
}

/// A placed and preloaded grasp (docs/model.md section 4).
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct Preload {
    p: Arc<Preloaded>,
}

impl Preload {
    pub(crate) fn new(p: Arc<Preloaded>) -> Self {
        Preload { p }
    }
    fn n(&self) -> usize {
        self.p.frames.len()
    }
    /// The moments about the normals of a vector stacked by the preload's layout.
    fn moments(&self, f: &[f64]) -> Vec<f64> {
        (0..self.n()).map(|i| self.p.layout.torsion(f, i)).collect()
    }
    /// The force components of the squeeze pattern, (f_x, f_y, f_z) per contact.
    fn hat_forces(&self) -> Vec<f64> {
        (0..self.n())
            .flat_map(|i| {
                let f = self.p.layout.force(&self.p.f_hat, i);
                [f.x, f.y, f.z]
            })
            .collect()
    }
    /// R_WO and p_WO; the contact frames' R_OC and p_OC, rotations row-major.
    fn poses(&self) -> ([f64; 3], [f64; 9], Vec<[f64; 3]>, Vec<f64>) {
        fn split(x: &nalgebra::Isometry3<f64>) -> ([f64; 3], [f64; 9]) {
            let p = x.translation.vector;
            let r = x.rotation.to_rotation_matrix();
            let m = r.matrix();
            let mut rm = [0.0; 9];
            for i in 0..3 {
                for j in 0..3 {
                    rm[3 * i + j] = m[(i, j)];
                }
            }
            ([p[0], p[1], p[2]], rm)
        }
        let (p_wo, r_wo) = split(&self.p.state.x_wo);
        let mut p_oc = Vec::with_capacity(self.n());
        let mut r_oc = Vec::with_capacity(9 * self.n());
        for f in &self.p.frames {
            let (p, r) = split(f);
            p_oc.push(p);
            r_oc.extend_from_slice(&r);
        }
        (p_wo, r_wo, p_oc, r_oc)
    }
}

#[pymethods]
impl Preload {
    /// Joint values at placement, before the squeeze (rad or m), in the order of q.
    #[getter]
    fn q_placed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.p.q_placed, &[self.p.q_placed.len()])
    }
    /// Joint values at the end of the preload (rad or m): the posture holding the object.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.p.state.q, &[self.p.state.q.len()])
    }
    /// Servo set-points held during the disturbance ramp, q_ref = q + C_q J^T f (rad or m).
    #[getter]
    fn q_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.p.q_ref, &[self.p.q_ref.len()])
    }
    /// Contact forces in the contact frames (N), shape (n, 3); a soft contact's moment
    /// about its normal is `m_n`.
    #[getter]
    fn f_c<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.p.forces(), &[self.n(), 3])
    }
    /// Each contact's moment about its inward normal (N m), shape (n,): a soft-finger
    /// contact's m_n (docs/model.md section 11.3), 0 at a point contact.
    #[getter]
    fn m_n<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.moments(&self.p.f_c), &[self.n()])
    }
    /// The unit squeeze pattern f_hat, its forces, shape (n, 3) (largest normal
    /// component 1); a soft contact's internal torsion is `m_n_hat`.
    #[getter]
    fn f_hat<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.hat_forces(), &[self.n(), 3])
    }
    /// The squeeze pattern's moment about each normal (N m per N of squeeze), shape
    /// (n,): 0 at a point contact.
    #[getter]
    fn m_n_hat<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.moments(&self.p.f_hat), &[self.n()])
    }
    /// Object position p_WO after the preload (m), shape (3,).
    #[getter]
    fn p_wo<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.poses().0, &[3])
    }
    /// Object rotation R_WO after the preload, shape (3, 3).
    #[getter]
    fn r_wo<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.poses().1, &[3, 3])
    }
    /// Contact frame origins p_OC in O after the preload (m), shape (n, 3).
    #[getter]
    fn p_oc<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows3(py, &self.poses().2)
    }
    /// Contact frame rotations R_OC (z the inward normal), shape (n, 3, 3).
    #[getter]
    fn r_oc<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.poses().3, &[self.n(), 3, 3])
    }
    /// Per contact, the pad compression its finger could not follow (m), shape (n,).
    #[getter]
    fn untracked<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.p.untracked, &[self.p.untracked.len()])
    }
    /// Rank of the grasp matrix G (6, or 5 for two point contacts).
    #[getter]
    fn g_rank(&self) -> usize {
        self.p.g_rank
    }
    /// Largest |G f| of the preload forces (N; N m): internal forces carry none.
    #[getter]
    fn net_wrench(&self) -> f64 {
        self.p.net_wrench
    }
    /// Placement (inverse kinematics) tolerance used (m).
    #[getter]
    fn ik_tolerance(&self) -> f64 {
        self.p.ik_tolerance
    }
    /// Preload tracking tolerance used (m).
    #[getter]
    fn track_tolerance(&self) -> f64 {
        self.p.track_tolerance
    }
    /// Every field as Python data (lists for the arrays).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        #[derive(serde::Serialize)]
        struct D<'a> {
            q_placed: &'a [f64],
            q: &'a [f64],
            q_ref: &'a [f64],
            f_c: Vec<&'a [f64]>,
            m_n: Vec<f64>,
            f_hat: Vec<&'a [f64]>,
            m_n_hat: Vec<f64>,
            p_wo: [f64; 3],
            r_wo: Vec<&'a [f64]>,
            p_oc: Vec<[f64; 3]>,
            r_oc: Vec<Vec<&'a [f64]>>,
            untracked: &'a [f64],
            g_rank: usize,
            net_wrench: f64,
            ik_tolerance: f64,
            track_tolerance: f64,
        }
        let (p_wo, r_wo, p_oc, r_oc) = self.poses();
        let p = &self.p;
        let (forces, hat) = (p.forces(), self.hat_forces());
        to_object(
            py,
            &D {
                q_placed: &p.q_placed,
                q: &p.state.q,
                q_ref: &p.q_ref,
                f_c: forces.chunks(3).collect(),
                m_n: self.moments(&p.f_c),
                f_hat: hat.chunks(3).collect(),
                m_n_hat: self.moments(&p.f_hat),
                p_wo,
                r_wo: r_wo.chunks(3).collect(),
                p_oc,
                r_oc: r_oc.chunks(9).map(|r| r.chunks(3).collect()).collect(),
                untracked: &p.untracked,
                g_rank: p.g_rank,
                net_wrench: p.net_wrench,
                ik_tolerance: p.ik_tolerance,
                track_tolerance: p.track_tolerance,
            },
        )
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Preload(contacts={}, joints={}, g_rank={}, net_wrench={})",
            self.n(),
            self.p.state.q.len(),
            self.p.g_rank,
            r(py, self.p.net_wrench)
        )
    }
}

/// The scenario's table: alpha_max per direction (rows) and object variant (columns),
/// the paper's Table 1.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct Table {
    directions: Vec<String>,
    variants: Vec<String>,
    cells: Vec<Vec<Py<AlphaMaxResult>>>,
    alpha: Vec<f64>,
    preload_forces: Vec<Vec<[f64; 3]>>,
    preload_untracked: Vec<Vec<f64>>,
    mode: &'static str,
    lambda: f64,
    json: String,
}

impl Table {
    pub(crate) fn new(
        py: Python<'_>,
        t: graspwell::study::Table,
        labels: Vec<Vec<String>>,
        linear: bool,
        lambda: f64,
        json: String,
    ) -> PyResult<Self> {
        let alpha = t.cells.iter().flatten().map(|c| c.alpha_max).collect();
        let mut cells = Vec::with_capacity(t.cells.len());
        for (row, lrow) in t.cells.into_iter().zip(labels) {
            let mut out = Vec::with_capacity(row.len());
            for (c, l) in row.into_iter().zip(lrow) {
                out.push(Py::new(py, AlphaMaxResult::new(py, c, l, linear)?)?);
            }
            cells.push(out);
        }
        Ok(Table {
            directions: t.directions,
            variants: t.variants,
            cells,
            alpha,
            preload_forces: t.preload_forces,
            preload_untracked: t.preload_untracked,
            mode: if linear { "linear" } else { "continuation" },
            lambda,
            json,
        })
    }
}

#[pymethods]
impl Table {
    /// Row labels: the scenario's direction names.
    #[getter]
    fn directions(&self) -> Vec<String> {
        self.directions.clone()
    }
    /// Column labels: the object variants.
    #[getter]
    fn variants(&self) -> Vec<String> {
        self.variants.clone()
    }
    /// `cells[row][col]`: the alpha_max result of each direction and variant.
    #[getter]
    fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(
            py,
            self.cells
                .iter()
                .map(|r| PyList::new(py, r.iter().map(|c| c.clone_ref(py))))
                .collect::<PyResult<Vec<_>>>()?,
        )
    }
    /// The preload forces of each column, in the contact frames (N), shape
    /// (variants, n, 3).
    #[getter]
    fn preload_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.preload_forces.first().map_or(0, Vec::len);
        let flat: Vec<f64> = self
            .preload_forces
            .iter()
            .flat_map(|c| c.as_flattened().iter().copied())
            .collect();
        array(py, &flat, &[self.preload_forces.len(), n, 3])
    }
    /// Per column and contact, the pad compression its finger could not follow (m),
    /// shape (variants, n).
    #[getter]
    fn preload_untracked<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.preload_untracked.first().map_or(0, Vec::len);
        let flat: Vec<f64> = self.preload_untracked.concat();
        array(py, &flat, &[self.preload_untracked.len(), n])
    }
    /// "continuation" or "linear".
    #[getter]
    fn mode(&self) -> &'static str {
        self.mode
    }
    /// The squeeze lambda (N).
    #[getter]
    fn squeeze_lambda(&self) -> f64 {
        self.lambda
    }
    /// alpha_max of every cell, shape (directions, variants).
    fn alpha_max<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(
            py,
            &self.alpha,
            &[self.directions.len(), self.variants.len()],
        )
    }
    /// The text of `graspwell evaluate --json [--linear]` for the same scenario and mode.
    fn to_json(&self) -> &str {
        &self.json
    }
    /// That JSON as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Table(directions={}, variants={}, mode={})",
            r(py, &self.directions),
            r(py, &self.variants),
            r(py, self.mode)
        )
    }
}

fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        to_py(
            py,
            Error::Internal(format!("cannot parse our own JSON: {e}")),
        )
    })?;
    value_to_py(py, &v)
}

/// The optimal internal forces of fixed contacts (docs/model.md section 6).
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct SqueezeResult {
    r: OptimalSqueeze,
    directions: Vec<String>,
    json: String,
}

impl SqueezeResult {
    pub(crate) fn new(r: OptimalSqueeze, directions: Vec<String>, json: String) -> Self {
        SqueezeResult {
            r,
            directions,
            json,
        }
    }
}

#[pymethods]
impl SqueezeResult {
    /// How the solve ended: "optimal", "almost_optimal", "capped" (the margin reached
    /// its ceiling), "unbounded", "infeasible" or "solver_failed".
    #[getter]
    fn status(&self) -> String {
        serde_name(&self.r.status)
    }
    /// Whether margin, alpha and f_int hold a solution.
    #[getter]
    fn has_solution(&self) -> bool {
        self.r.status.has_solution()
    }
    /// Why there is no squeeze with a positive margin (infeasible), or the solver's
    /// status (solver_failed); else None.
    #[getter]
    fn infeasibility(&self) -> Option<String> {
        match &self.r.status {
            SqueezeStatus::Infeasible(i) => Some(i.to_string()),
            SqueezeStatus::SolverFailed(s) => Some(s.clone()),
            _ => None,
        }
    }
    /// The task's direction names, in order (the entries of `alpha`).
    #[getter]
    fn directions(&self) -> Vec<String> {
        self.directions.clone()
    }
    /// The optimal worst-case margin t = min_j alpha_j / s_j (dimensionless).
    #[getter]
    fn margin(&self) -> f64 {
        self.r.margin
    }
    /// Squeeze intensity lambda: the largest normal component of f_int (N).
    #[getter]
    fn squeeze_lambda(&self) -> f64 {
        self.r.lambda
    }
    /// Elastic energy of the object under f_int alone (J).
    #[getter]
    fn energy(&self) -> f64 {
        self.r.energy
    }
    /// The internal forces f_int in the contact frames (N), shape (n, 3).
    #[getter]
    fn f_int<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.r.f_int, &[self.r.f_int.len() / 3, 3])
    }
    /// Their null-space coordinates y (N).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.r.y, &[self.r.y.len()])
    }
    /// The programme's alpha_j per task direction (N for a unit force direction).
    #[getter]
    fn alpha<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.r.alpha, &[self.r.alpha.len()])
    }
    /// The closed-form largest alpha per task direction with f_int (>= alpha).
    #[getter]
    fn alpha_linear<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.r.alpha_linear, &[self.r.alpha_linear.len()])
    }
    /// What limits alpha_linear along each direction.
    #[getter]
    fn binding<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        constraints(py, &self.r.binding)
    }
    /// Interior-point iterations of the main programme.
    #[getter]
    fn iterations(&self) -> u32 {
        self.r.solver.iterations
    }
    /// The text of `graspwell optimize-squeeze --json`.
    fn to_json(&self) -> &str {
        &self.json
    }
    /// That JSON as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "SqueezeResult(status={}, margin={}, squeeze_lambda={})",
            r(py, self.status()),
            r(py, self.r.margin),
            r(py, self.r.lambda)
        )
    }
}

/// alpha_max of a planned grasp along one task direction, against its requirement.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct DirectionMargin {
    d: DirectionResult,
}

#[pymethods]
impl DirectionMargin {
    /// The task direction's name.
    #[getter]
    fn name(&self) -> &str {
        &self.d.name
    }
    /// alpha_max (N for a unit force direction).
    #[getter]
    fn alpha_max(&self) -> f64 {
        self.d.alpha_max
    }
    /// The required magnitude s_j (same units).
    #[getter]
    fn required(&self) -> f64 {
        self.d.required
    }
    /// alpha_max / s_j: at least 1 when the grasp withstands the requirement.
    #[getter]
    fn margin(&self) -> f64 {
        self.d.margin
    }
    /// The binding constraint.
    #[getter]
    fn binding(&self) -> Constraint {
        Constraint::new(&self.d.binding)
    }
    /// The binding constraint in words.
    #[getter]
    fn limit(&self) -> &str {
        &self.d.limit
    }
    /// The JSON's fields as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_object(py, &self.d)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "DirectionMargin(name={}, alpha_max={}, required={}, margin={}, limit={})",
            r(py, &self.d.name),
            r(py, self.d.alpha_max),
            r(py, self.d.required),
            r(py, self.d.margin),
            r(py, &self.d.limit)
        )
    }
}

/// A contact of a planned grasp, in O.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct Contact {
    c: ContactReport,
}

#[pymethods]
impl Contact {
    /// The finger touching it.
    #[getter]
    fn finger(&self) -> &str {
        &self.c.finger
    }
    /// Beam: the axial position in O (m); else None.
    #[getter]
    fn x(&self) -> Option<f64> {
        self.c.x
    }
    /// Beam: the side touched ("+y", "-y", "+z", "-z": the outward normal in O); else
    /// None.
    #[getter]
    fn side(&self) -> Option<String> {
        self.c.side.as_ref().map(serde_name)
    }
    /// An object with a shape: the surface coordinates (a dict as in the JSON); else None.
    #[getter]
    fn surface<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.c
            .surface
            .as_ref()
            .map(|s| to_object(py, s))
            .transpose()
    }
    /// The undeformed contact point p_OC (m, in O), shape (3,).
    #[getter]
    fn p_oc<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.c.p_oc, &[3])
    }
    /// The inward unit normal z_C in O (the direction the finger pushes), shape (3,).
    #[getter]
    fn normal_oc<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.c.normal_oc, &[3])
    }
    /// The JSON's fields as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_object(py, &self.c)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Contact(finger={}, x={}, side={}, p_oc={})",
            r(py, &self.c.finger),
            r(py, self.c.x),
            r(py, self.side()),
            r(py, self.c.p_oc.to_vec())
        )
    }
}

/// A feasible, fully evaluated grasp design of the planner: contacts, gains, squeeze,
/// and its alpha_max per task direction.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct Candidate {
    c: LibCandidate,
}

#[pymethods]
impl Candidate {
    /// Position in the planner's evaluation order (ties in score go to the earlier).
    #[getter]
    fn index(&self) -> usize {
        self.c.index
    }
    /// "global" (sampling), "refine" (local refinement) or "single".
    #[getter]
    fn phase(&self) -> String {
        serde_name(&self.c.phase)
    }
    /// The worst-case margin min_j alpha_max_j / s_j (dimensionless).
    #[getter]
    fn score(&self) -> f64 {
        self.c.score
    }
    /// Index of the task direction that gives the score.
    #[getter]
    fn worst(&self) -> usize {
        self.c.worst
    }
    /// Squeeze intensity lambda (N).
    #[getter]
    fn squeeze_lambda(&self) -> f64 {
        self.c.lambda
    }
    /// Elastic energy stored in the object at the end of the preload (J).
    #[getter]
    fn energy(&self) -> f64 {
        self.c.energy
    }
    /// Its contacts, in the scenario's contact order.
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.c.contacts.iter().map(|c| Contact { c: c.clone() }))
    }
    /// The hand's joint variable names, in the order of q (the entries of `kp`).
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.c.gains.iter().map(|g| g.joint.clone()).collect()
    }
    /// Servo gains of every joint variable (N m/rad, N/m for prismatic), in q order.
    #[getter]
    fn kp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.c.gains.iter().map(|g| g.kp).collect();
        array(py, &v, &[v.len()])
    }
    /// The factors on the scenario's gains, in q order.
    #[getter]
    fn gain_scale<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.c.gains.iter().map(|g| g.scale).collect();
        array(py, &v, &[v.len()])
    }
    /// One result per task direction, in the task's order.
    #[getter]
    fn directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(
            py,
            self.c
                .directions
                .iter()
                .map(|d| DirectionMargin { d: d.clone() }),
        )
    }
    /// alpha_max per task direction, shape (m,).
    #[getter]
    fn alpha_max<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.c.directions.iter().map(|d| d.alpha_max).collect();
        array(py, &v, &[v.len()])
    }
    /// alpha_max / s_j per task direction, shape (m,).
    #[getter]
    fn margins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.c.directions.iter().map(|d| d.margin).collect();
        array(py, &v, &[v.len()])
    }
    /// Contact forces at the end of the preload, in the contact frames (N), shape (n, 3).
    #[getter]
    fn preload_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows3(py, &self.c.preload_forces)
    }
    /// The JSON's candidate as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_object(py, &self.c)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        let fingers: Vec<&str> = self.c.contacts.iter().map(|c| c.finger.as_str()).collect();
        format!(
            "Candidate(score={}, squeeze_lambda={}, contacts={}, index={})",
            r(py, self.c.score),
            r(py, self.c.lambda),
            r(py, fingers),
            self.c.index
        )
    }
}

/// Infeasible candidates by reason.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct InfeasibleCounts {
    c: LibInfeasibleCounts,
}

#[pymethods]
impl InfeasibleCounts {
    /// Inverse kinematics could not reach a contact.
    #[getter]
    fn unreachable(&self) -> usize {
        self.c.unreachable
    }
    /// A finger was singular at its contact.
    #[getter]
    fn singular(&self) -> usize {
        self.c.singular
    }
    /// The preload stored more than E_max.
    #[getter]
    fn energy(&self) -> usize {
        self.c.energy
    }
    /// The object model does not cover the contact layout.
    #[getter]
    fn layout(&self) -> usize {
        self.c.layout
    }
    /// No squeezing grasp on these contacts.
    #[getter]
    fn no_squeeze(&self) -> usize {
        self.c.no_squeeze
    }
    /// The grasp stiffness was not positive definite.
    #[getter]
    fn unstable(&self) -> usize {
        self.c.unstable
    }
    /// A link of the hand intersected the object.
    #[getter]
    fn collision(&self) -> usize {
        self.c.collision
    }
    /// Any other failure.
    #[getter]
    fn other(&self) -> usize {
        self.c.other
    }
    /// {reason: count}, as in the JSON.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_object(py, &self.c)
    }
    fn __repr__(&self) -> PyResult<String> {
        let v = serde_json::to_value(self.c).unwrap_or_default();
        let parts: Vec<String> = v
            .as_object()
            .map(|o| o.iter().map(|(k, n)| format!("{k}={n}")).collect())
            .unwrap_or_default();
        Ok(format!("InfeasibleCounts({})", parts.join(", ")))
    }
}

/// What the planner evaluated.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct Counts {
    c: LibCounts,
}

#[pymethods]
impl Counts {
    /// Candidates evaluated: global_phase + refine_phase = feasible + pruned + infeasible.
    #[getter]
    fn evaluated(&self) -> usize {
        self.c.evaluated
    }
    /// Of these, from the global sampling (the JSON's `global`).
    #[getter]
    fn global_phase(&self) -> usize {
        self.c.global
    }
    /// Of these, from the local refinement (the JSON's `refine`).
    #[getter]
    fn refine_phase(&self) -> usize {
        self.c.refine
    }
    /// Feasible and evaluated along every direction.
    #[getter]
    fn feasible(&self) -> usize {
        self.c.feasible
    }
    /// Feasible so far, stopped early as dominated.
    #[getter]
    fn pruned(&self) -> usize {
        self.c.pruned
    }
    /// Infeasible in all.
    #[getter]
    fn infeasible(&self) -> usize {
        self.c.infeasible
    }
    /// The infeasible ones by reason.
    #[getter]
    fn by_reason(&self) -> InfeasibleCounts {
        InfeasibleCounts {
            c: self.c.by_reason,
        }
    }
    /// alpha_max evaluations the candidates needed (each up to the direction at which
    /// it was pruned, or all): the same for any thread count; directions that grouped
    /// batches ran further before their own batch's threshold was known are not counted.
    #[getter]
    fn alpha_max_evaluations(&self) -> usize {
        self.c.alpha_max_evaluations
    }
    /// The JSON's `counts` as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_object(py, &self.c)
    }
    fn __repr__(&self) -> String {
        format!(
            "Counts(evaluated={}, feasible={}, pruned={}, infeasible={})",
            self.c.evaluated, self.c.feasible, self.c.pruned, self.c.infeasible
        )
    }
}

/// The planner's result: the best design, the ranking, the counts.
#[pyclass(frozen, module = "graspwell._graspwell")]
pub struct PlanResult {
    r: Arc<LibPlan>,
    best: Option<Py<Candidate>>,
    json: String,
    out_json: String,
}

impl PlanResult {
    pub(crate) fn new(
        py: Python<'_>,
        r: LibPlan,
        json: String,
        out_json: String,
    ) -> PyResult<Self> {
        let best = r
            .best
            .as_ref()
            .map(|c| Py::new(py, Candidate { c: c.clone() }))
            .transpose()?;
        Ok(PlanResult {
            r: Arc::new(r),
            best,
            json,
            out_json,
        })
    }
}

#[pymethods]
impl PlanResult {
    /// The scenario file.
    #[getter]
    fn scenario(&self) -> std::path::PathBuf {
        self.r.scenario.clone()
    }
    /// The seed used.
    #[getter]
    fn seed(&self) -> u64 {
        self.r.seed
    }
    /// Candidates budgeted.
    #[getter]
    fn budget(&self) -> usize {
        self.r.budget
    }
    /// Whether the search was cancelled before spending its budget.
    #[getter]
    fn interrupted(&self) -> bool {
        self.r.interrupted
    }
    /// Whether this is the result of a finished run.
    #[getter]
    fn complete(&self) -> bool {
        self.r.complete
    }
    /// The task's direction names, in order.
    #[getter]
    fn directions(&self) -> Vec<String> {
        self.r.directions.iter().map(|d| d.name.clone()).collect()
    }
    /// The task's direction wrenches in W (force N per unit alpha; moment about O's
    /// origin), shape (m, 6).
    #[getter]
    fn wrenches<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self.r.directions.iter().flat_map(|d| d.wrench).collect();
        array(py, &flat, &[self.r.directions.len(), 6])
    }
    /// The task's required magnitudes s_j, shape (m,).
    #[getter]
    fn required<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.r.directions.iter().map(|d| d.required).collect();
        array(py, &v, &[v.len()])
    }
    /// The best design, or None when no candidate was feasible (see `no_feasible`).
    #[getter]
    fn best(&self, py: Python<'_>) -> Option<Py<Candidate>> {
        self.best.as_ref().map(|c| c.clone_ref(py))
    }
    /// The ranked list of the best candidates, best first.
    #[getter]
    fn top<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.r.top.iter().map(|c| Candidate { c: c.clone() }))
    }
    /// What the search evaluated, with the infeasible candidates by reason.
    #[getter]
    fn counts(&self) -> Counts {
        Counts { c: self.r.counts }
    }
    /// The first infeasible candidate of each reason met: (reason, candidate index,
    /// message) tuples.
    #[getter]
    fn infeasible_examples(&self) -> Vec<(String, usize, String)> {
        self.r
            .infeasible_examples
            .iter()
            .map(|e| (serde_name(&e.reason), e.index, e.message.clone()))
            .collect()
    }
    /// Why no grasp is feasible (the reason and, for people, what to change), when
    /// `best` is None; else None.
    #[getter]
    fn no_feasible(&self) -> Option<(String, String)> {
        self.r
            .no_feasible
            .as_ref()
            .map(|n| (serde_name(&n.reason), n.message.clone()))
    }
    /// The best grasp's worst-case margin min_j alpha_max_j / s_j, or None.
    #[getter]
    fn score(&self) -> Option<f64> {
        self.r.best.as_ref().map(|c| c.score)
    }
    /// The best grasp's squeeze lambda (N), or None.
    #[getter]
    fn squeeze_lambda(&self) -> Option<f64> {
        self.r.best.as_ref().map(|c| c.lambda)
    }
    /// The best grasp's alpha_max per task direction, shape (m,) (empty without one).
    fn alpha_max<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self
            .r
            .best
            .iter()
            .flat_map(|c| c.directions.iter().map(|d| d.alpha_max))
            .collect();
        array(py, &v, &[v.len()])
    }
    /// The best grasp's margins alpha_max_j / s_j per task direction (empty without one).
    fn margins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self
            .r
            .best
            .iter()
            .flat_map(|c| c.directions.iter().map(|d| d.margin))
            .collect();
        array(py, &v, &[v.len()])
    }
    /// The text `graspwell plan --json` prints for the same inputs and options.
    fn to_json(&self) -> &str {
        &self.json
    }
    /// The text of the file `graspwell plan --out` (and `batch`) writes.
    fn out_file_json(&self) -> &str {
        &self.out_json
    }
    /// The JSON of `to_json()` as Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "PlanResult(score={}, squeeze_lambda={}, evaluated={}, feasible={}, budget={}, seed={}, interrupted={})",
            r(py, self.score()),
            r(py, self.squeeze_lambda()),
            self.r.counts.evaluated,
            self.r.counts.feasible,
            self.r.budget,
            self.r.seed,
            r(py, self.r.interrupted)
        )
    }
}

/// Register the result classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Constraint>()?;
    m.add_class::<LimitState>()?;
    m.add_class::<AlphaMaxResult>()?;
    m.add_class::<Preload>()?;
    m.add_class::<Table>()?;
    m.add_class::<SqueezeResult>()?;
    m.add_class::<DirectionMargin>()?;
    m.add_class::<Contact>()?;
    m.add_class::<Candidate>()?;
    m.add_class::<InfeasibleCounts>()?;
    m.add_class::<Counts>()?;
    m.add_class::<PlanResult>()?;
    Ok(())
}
