//! `graspwell._graspwell`: the PyO3 extension module behind the Python package `graspwell`
//! (python/graspwell). It exposes the library, not the command line: hands, scenarios,
//! preload, alpha_max (continuation and linear mode, docs/model.md sections 4 and 5), the
//! scenario's table, the optimal squeeze (section 6) and the planner.
//!
//! Objects crossing the boundary own what they use (an `Arc` of the loaded scenario or
//! hand model): nothing here borrows across calls. Results are the typed, frozen classes
//! of `results` (NumPy arrays for vectors and matrices, `to_dict()` with the field names
//! of the command line's `--json`); python/graspwell checks Python argument types,
//! shapes and dtypes before calling in. Library errors become the exceptions of
//! `graspwell.errors`, carrying the message, file and field.
//!
//! Every call that computes releases the GIL (`Python::detach`). The long ones re-attach
//! briefly to run Python's signal handlers (`Python::check_signals`, so Ctrl-C raises
//! `KeyboardInterrupt`): `alpha_max_all` between directions, `plan` after each batch of
//! candidates (with its progress callback; an exception from either stops the search
//! through the planner's cancel flag). The table (`Scenario.evaluate`) and the optimal
//! squeeze are one library call each, a few dozen alpha_max or one conic programme: a
//! signal that arrives meanwhile is handled as soon as they return. Units are SI
//! throughout (m, N, N m, rad, J).

mod results;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use graspwell::analysis::{
    AlphaMax, Direction, Preloaded, Workspace, alpha_max, alpha_max_linear, preload, result_label,
};
use graspwell::error::{Error, Source};
use graspwell::hand::{HandModel, load_hand as lib_load_hand};
use graspwell::io::{Scenario as LibScenario, load_scenario, load_task, parse_scenario};
use graspwell::planner::{MAX_THREADS, Planner};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use results::{AlphaMaxResult, PlanResult, Preload, SqueezeResult, Table, array};

/// A library error as the matching exception of `graspwell.errors`, with the
/// library's message and, where it has them, the file and the field.
pub(crate) fn to_py(py: Python<'_>, e: Error) -> PyErr {
    let message = e.to_string();
    let (class, file, field): (&str, Option<String>, Option<String>) = match &e {
        Error::Io { file, .. } => ("FileError", Some(file.display().to_string()), None),
        Error::Input { origin, field, .. } => (
            "InputError",
            match origin {
                Source::File(p) => Some(p.display().to_string()),
                _ => None,
            },
            Some(field.clone()),
        ),
        Error::Output { file, option, .. } => (
            "OutputError",
            Some(file.display().to_string()),
            Some(option.clone()),
        ),
        Error::Environment(_) => ("OutputError", None, None),
        Error::NonFinite { input, field, .. } => {
            ("InternalError", Some(input.clone()), Some(field.clone()))
        }
        Error::Internal(_) => ("InternalError", None, None),
        _ => ("AnalysisError", None, None),
    };
    let made = py
        .import("graspwell.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.call1((message.clone(), file, field)));
    match made {
        Ok(inst) => PyErr::from_value(inst),
        // graspwell.errors is part of the package; without it, still an exception.
        Err(_) => pyo3::exceptions::PyRuntimeError::new_err(message),
    }
}

/// Why a long call stopped: a library error, or a Python exception raised while it ran
/// (Ctrl-C's `KeyboardInterrupt`, another signal handler's, the progress callback's).
enum Stop {
    Lib(Error),
    Py(PyErr),
}

impl From<Error> for Stop {
    fn from(e: Error) -> Self {
        Stop::Lib(e)
    }
}

impl Stop {
    fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            Stop::Lib(e) => to_py(py, e),
            Stop::Py(e) => e,
        }
    }
}

/// From inside `Python::detach`: take the GIL back for a moment and run Python's signal
/// handlers (a no-op off the main thread). An exception they raise says how far the
/// call got (`what`: "graspwell.plan", "candidates"), see `mark_progress`.
fn check_signals(done: usize, total: usize, what: (&str, &str)) -> Result<(), Stop> {
    Python::attach(|py| {
        py.check_signals()
            .map_err(|e| Stop::Py(mark_progress(py, e, done, total, what)))
    })
}

/// An exception that stopped a long call, marked with how far the call got: its
/// `graspwell_progress` is (done, total) and, from Python 3.11 on, a note printed with
/// its traceback names them.
fn mark_progress(
    py: Python<'_>,
    e: PyErr,
    done: usize,
    total: usize,
    (call, unit): (&str, &str),
) -> PyErr {
    let v = e.value(py);
    // Best effort: an exception object that refuses attributes is raised as it is.
    let _ = v.setattr("graspwell_progress", (done, total));
    if v.hasattr("add_note").unwrap_or(false) {
        let _ = v.call_method1(
            "add_note",
            (format!("{call} stopped after {done} of {total} {unit}"),),
        );
    }
    e
}

/// A bad argument of a Python call, as `graspwell.errors.InputError` (a ValueError).
fn arg_error(field: &str, message: impl Into<String>) -> Error {
    Error::input(Source::Api, field, message.into())
}

/// A serde value as Python objects (dict, list, float, int, str, bool, None).
pub(crate) fn to_object<'py, T: serde::Serialize>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(v)
        .map_err(|e| to_py(py, Error::Internal(format!("cannot serialize: {e}"))))?;
    value_to_py(py, &value)
}

pub(crate) fn value_to_py<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_u64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(value_to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, value_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Pretty JSON and a newline: the command line's `--json` text.
fn to_json<T: serde::Serialize>(v: &T) -> Result<String, Error> {
    let mut s = serde_json::to_string_pretty(v)
        .map_err(|e| Error::Internal(format!("cannot serialize JSON: {e}")))?;
    s.push('\n');
    Ok(s)
}

/// A hand model (docs/model.md section 1): fingers, joint variables in the order of q,
/// their limits (rad or m) and default servo gains (N m/rad, N/m for prismatic).
#[pyclass(frozen, module = "graspwell._graspwell")]
struct Hand {
    model: Arc<HandModel>,
    path: PathBuf,
    urdf_path: PathBuf,
}

#[pymethods]
impl Hand {
    /// The URDF's robot name.
    #[getter]
    fn name(&self) -> String {
        self.model.name.clone()
    }
    /// The hand description file (or the bare URDF).
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }
    /// The URDF behind the hand.
    #[getter]
    fn urdf_path(&self) -> PathBuf {
        self.urdf_path.clone()
    }
    /// Finger names, in the hand's finger order.
    #[getter]
    fn fingers(&self) -> Vec<String> {
        self.model.fingers.iter().map(|f| f.name.clone()).collect()
    }
    /// Joint variable names, in the order of q.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.model.joints.iter().map(|j| j.name.clone()).collect()
    }
    /// Lower joint limits (rad or m), in the order of q, shape (n_q,).
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.model.joints.iter().map(|j| j.lower).collect();
        array(py, &v, &[v.len()])
    }
    /// Upper joint limits (rad or m), in the order of q, shape (n_q,).
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.model.joints.iter().map(|j| j.upper).collect();
        array(py, &v, &[v.len()])
    }
    /// Effort limits (N m or N), in the order of q, shape (n_q,).
    #[getter]
    fn effort<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self.model.joints.iter().map(|j| j.effort).collect();
        array(py, &v, &[v.len()])
    }
    /// Default servo gains k_p (N m/rad, N/m for prismatic), shape (n_q,); NaN for a
    /// bare URDF.
    #[getter]
    fn kp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, &self.model.kp, &[self.model.kp.len()])
    }
    /// The mid-range configuration (rad or m), shape (n_q,).
    fn mid_configuration<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = self.model.mid_configuration();
        array(py, &v, &[v.len()])
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Hand(name={}, fingers={}, joints={})",
            results::r(py, &self.model.name),
            results::r(py, self.fingers()),
            self.model.joints.len()
        )
    }
}

/// Load a hand: a hand description file (.toml), or a bare URDF with `tips`, a list of
/// (tip link, pad centre in the tip link frame, m); each tip becomes a finger named
/// after its link, mounted on the URDF root, with a point pad.
#[pyfunction]
#[pyo3(signature = (path, tips=None))]
fn load_hand(
    py: Python<'_>,
    path: PathBuf,
    tips: Option<Vec<(String, [f64; 3])>>,
) -> PyResult<Hand> {
    py.detach(|| load_hand_inner(&path, tips))
        .map_err(|e| to_py(py, e))
}

fn load_hand_inner(path: &Path, tips: Option<Vec<(String, [f64; 3])>>) -> Result<Hand, Error> {
    let is_toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    match tips {
        None => {
            if !is_toml && path.extension().is_some() {
                return Err(arg_error(
                    "tips",
                    format!(
                        "{} is not a hand description file (.toml): for a bare URDF name its fingertips with tips=[(link, (x, y, z)), ...]",
                        path.display()
                    ),
                ));
            }
            let h = lib_load_hand(path)?;
            Ok(Hand {
                model: Arc::new(h.model),
                path: h.path,
                urdf_path: h.urdf_path,
            })
        }
        Some(_) if is_toml => Err(arg_error(
            "tips",
            format!(
                "{} is a hand description file, which names its fingers itself; tips are for a bare URDF",
                path.display()
            ),
        )),
        Some(tips) => {
            if tips.is_empty() {
                return Err(arg_error("tips", "give at least one fingertip link"));
            }
            let robot = graspwell::hand::read_urdf(path)?;
            let tree = graspwell::hand::urdf_tree(&robot, &Source::from(path))?;
            let root = tree.root.to_string();
            for (i, (link, p)) in tips.iter().enumerate() {
                if !tree.links.contains(link.as_str()) {
                    return Err(arg_error(
                        &format!("tips[{i}]"),
                        format!("link '{link}' is not in {}", path.display()),
                    ));
                }
                if p.iter()
                    .any(|v| !v.is_finite() || v.abs() > graspwell::hand::MAX_LENGTH)
                {
                    return Err(arg_error(
                        &format!("tips[{i}]"),
                        format!(
                            "pad centre {p:?} m must be finite and within +-{} m",
                            graspwell::hand::MAX_LENGTH
                        ),
                    ));
                }
            }
            let model = graspwell::hand::hand_from_tips(&robot, &root, path, &tips, "tips")?;
            Ok(Hand {
                model: Arc::new(model),
                path: path.to_path_buf(),
                urdf_path: path.to_path_buf(),
            })
        }
    }
}

/// A loaded, validated scenario (a grasp to analyse): hand, object, contacts, gains,
/// squeeze, settings, directions and object variants. Preloads are computed once per
/// variant and kept.
#[pyclass(frozen, module = "graspwell._graspwell")]
struct Scenario {
    sc: Arc<LibScenario>,
    preloads: Mutex<HashMap<usize, Arc<Preloaded>>>,
}

impl Scenario {
    fn new(sc: LibScenario) -> Self {
        Scenario {
            sc: Arc::new(sc),
            preloads: Mutex::new(HashMap::new()),
        }
    }

    fn variant_index(&self, variant: Option<usize>) -> Result<usize, Error> {
        let v = variant.unwrap_or(0);
        if v >= self.sc.variants.len() {
            return Err(arg_error(
                "variant",
                format!(
                    "{v} is out of range: {} has {} object variant(s)",
                    self.sc.path.display(),
                    self.sc.variants.len()
                ),
            ));
        }
        Ok(v)
    }

    /// The preload of variant `v`, computed on first use.
    fn preloaded(&self, v: usize) -> Result<Arc<Preloaded>, Error> {
        if let Some(p) = self.cache().get(&v) {
            return Ok(p.clone());
        }
        let sc = &self.sc;
        let (grasp, squeeze) = sc.variant_grasp(v)?;
        let pre =
            preload(&grasp, &squeeze, &sc.q_start, &sc.settings).map_err(|e| sc.locate_error(e))?;
        let pre = Arc::new(pre);
        self.cache().insert(v, pre.clone());
        Ok(pre)
    }

    fn cache(&self) -> std::sync::MutexGuard<'_, HashMap<usize, Arc<Preloaded>>> {
        // A panic cannot happen while the lock is held (inserts and lookups only).
        self.preloads.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The direction named by index or given as a 3-vector (force, N per unit alpha)
    /// or 6-vector (force; moment about O's origin), in W.
    fn direction(
        &self,
        index: Option<usize>,
        vector: Option<Vec<f64>>,
    ) -> Result<Direction, Error> {
        let d = match (index, vector) {
            (Some(i), None) => match self.sc.directions.get(i) {
                Some(d) => d.direction,
                None => {
                    return Err(arg_error(
                        "direction",
                        format!(
                            "index {i} is out of range: {} has {} direction(s)",
                            self.sc.path.display(),
                            self.sc.directions.len()
                        ),
                    ));
                }
            },
            (None, Some(v)) if v.len() == 3 => Direction::force([v[0], v[1], v[2]]),
            (None, Some(v)) if v.len() == 6 => {
                Direction::wrench([v[0], v[1], v[2], v[3], v[4], v[5]])
            }
            (None, Some(v)) => {
                return Err(arg_error(
                    "direction",
                    format!(
                        "has {} components: give 3 (a force) or 6 (a wrench)",
                        v.len()
                    ),
                ));
            }
            _ => return Err(arg_error("direction", "give an index or a vector")),
        };
        if let Some(m) =
            graspwell::analysis::validate::direction_problem(&d, self.sc.settings.alpha_cap)
        {
            return Err(arg_error("direction", m));
        }
        Ok(d)
    }

    fn alpha_max_inner(
        &self,
        dirs: &[Direction],
        linear: bool,
        v: usize,
    ) -> Result<Vec<(AlphaMax, String)>, Stop> {
        let sc = &self.sc;
        let pre = self.preloaded(v)?;
        let (grasp, _) = sc.variant_grasp(v)?;
        let mut ws = Workspace::new(&grasp);
        let mut out = Vec::with_capacity(dirs.len());
        for (k, d) in dirs.iter().enumerate() {
            if k > 0 {
                check_signals(k, dirs.len(), ("graspwell alpha_max_all", "directions"))?;
            }
            let r = if linear {
                alpha_max_linear(&grasp, &pre, d, &sc.settings, &mut ws)
            } else {
                alpha_max(&grasp, &pre, d, &sc.settings, &mut ws)
            }
            .map_err(|e| sc.locate_error(e))?;
            let label = result_label(&r, sc.e_max, &sc.hand.model, &sc.fingers);
            out.push((r, label));
        }
        Ok(out)
    }
}

#[pymethods]
impl Scenario {
    /// Load and validate a scenario file (.toml).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
        py.detach(|| load_scenario(&path))
            .map(Scenario::new)
            .map_err(|e| to_py(py, e))
    }

    /// Parse scenario TOML text; `path` names it in messages and relative paths in it
    /// (the hand file) are resolved against its folder.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: String, path: PathBuf) -> PyResult<Scenario> {
        py.detach(|| parse_scenario(&text, &path))
            .map(Scenario::new)
            .map_err(|e| to_py(py, e))
    }

    /// Build a scenario from JSON text of the scenario file's tables (what
    /// `graspwell.Scenario.from_dict` sends); converted to TOML and parsed as a file
    /// `path` would be.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: String, path: PathBuf) -> PyResult<Scenario> {
        let r = py.detach(|| {
            let v: toml::Value = serde_json::from_str(&text)
                .map_err(|e| arg_error("data", format!("not a table of the scenario file: {e}")))?;
            let t = toml::to_string(&v)
                .map_err(|e| arg_error("data", format!("cannot be written as TOML: {e}")))?;
            parse_scenario(&t, &path)
        });
        r.map(Scenario::new).map_err(|e| to_py(py, e))
    }

    /// The scenario file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.sc.path.clone()
    }
    /// Direction names, in the file's order.
    #[getter]
    fn directions(&self) -> Vec<String> {
        self.sc.directions.iter().map(|d| d.name.clone()).collect()
    }
    /// Object variant labels (the table's columns).
    #[getter]
    fn variants(&self) -> Vec<String> {
        self.sc.variants.iter().map(|v| v.label.clone()).collect()
    }
    /// The finger of each contact, by name.
    #[getter]
    fn contact_fingers(&self) -> Vec<String> {
        self.sc
            .fingers
            .iter()
            .map(|&k| self.sc.hand.model.fingers[k].name.clone())
            .collect()
    }
    /// Whether the scenario asks for linear mode.
    #[getter]
    fn linear(&self) -> bool {
        self.sc.linear
    }
    /// The squeeze lambda (N).
    #[getter]
    fn squeeze_lambda(&self) -> f64 {
        self.sc.squeeze.lambda
    }
    /// The scenario's hand.
    #[getter]
    fn hand(&self) -> Hand {
        Hand {
            model: Arc::new(self.sc.hand.model.clone()),
            path: self.sc.hand.path.clone(),
            urdf_path: self.sc.hand.urdf_path.clone(),
        }
    }

    /// Place and preload the grasp of object variant `variant` (docs/model.md section
    /// 4): the posture q, set-points q_ref, contact forces and frames after the squeeze.
    #[pyo3(signature = (variant=None))]
    fn preload(&self, py: Python<'_>, variant: Option<usize>) -> PyResult<Preload> {
        py.detach(|| self.variant_index(variant).and_then(|v| self.preloaded(v)))
            .map(Preload::new)
            .map_err(|e| to_py(py, e))
    }

    /// alpha_max along one direction (an index into the scenario's directions, or a
    /// force 3-vector / wrench 6-vector in W) for object variant `variant`, by
    /// continuation or (linear=True) in closed form (docs/model.md section 5).
    #[pyo3(signature = (index=None, vector=None, linear=None, variant=None))]
    fn alpha_max(
        &self,
        py: Python<'_>,
        index: Option<usize>,
        vector: Option<Vec<f64>>,
        linear: Option<bool>,
        variant: Option<usize>,
    ) -> PyResult<AlphaMaxResult> {
        let linear = linear.unwrap_or(self.sc.linear);
        let mut r = py
            .detach(|| {
                let d = self.direction(index, vector)?;
                let v = self.variant_index(variant)?;
                self.alpha_max_inner(&[d], linear, v)
            })
            .map_err(|e| e.into_py(py))?;
        let (a, label) = r.swap_remove(0);
        AlphaMaxResult::new(py, a, label, linear)
    }

    /// alpha_max along every direction of the scenario for one variant, in one call
    /// (the Rust loop, checking for Ctrl-C between directions): a list of results as
    /// `alpha_max` returns.
    #[pyo3(signature = (linear=None, variant=None))]
    fn alpha_max_all<'py>(
        &self,
        py: Python<'py>,
        linear: Option<bool>,
        variant: Option<usize>,
    ) -> PyResult<Bound<'py, PyList>> {
        let linear = linear.unwrap_or(self.sc.linear);
        let r = py
            .detach(|| {
                let v = self.variant_index(variant)?;
                let dirs: Vec<Direction> = self.sc.directions.iter().map(|d| d.direction).collect();
                self.alpha_max_inner(&dirs, linear, v)
            })
            .map_err(|e| e.into_py(py))?;
        let out = r
            .into_iter()
            .map(|(a, label)| AlphaMaxResult::new(py, a, label, linear))
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, out)
    }

    /// The scenario's table (every direction against every object variant, the
    /// paper's Table 1); its `to_json()` is the text of `graspwell evaluate --json
    /// [--linear]`.
    #[pyo3(signature = (linear=false))]
    fn evaluate(&self, py: Python<'_>, linear: bool) -> PyResult<Table> {
        let (t, labels, linear, json) = py
            .detach(|| {
                let mut sc = (*self.sc).clone();
                sc.linear |= linear;
                if sc.directions.is_empty() {
                    return Err(Error::input(
                        Source::File(sc.path.clone()),
                        "direction",
                        "no [[direction]] entries: give at least one force or wrench direction",
                    ));
                }
                let t = graspwell::study::evaluate_table(&sc)?;
                let json = to_json(&graspwell::study::TableReport::new(&sc, &t))?;
                let labels = t
                    .cells
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|c| result_label(c, sc.e_max, &sc.hand.model, &sc.fingers))
                            .collect()
                    })
                    .collect();
                Ok((t, labels, sc.linear, json))
            })
            .map_err(|e| to_py(py, e))?;
        Table::new(py, t, labels, linear, self.sc.squeeze.lambda, json)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Scenario({})",
            results::r(py, self.sc.path.display().to_string())
        )
    }
}

/// The optimal internal forces of the scenario's own grasp against a task file
/// (docs/model.md section 6); its `to_json()` is the text of `graspwell
/// optimize-squeeze --json`.
#[pyfunction]
fn optimize_squeeze(py: Python<'_>, scenario: &Scenario, task: PathBuf) -> PyResult<SqueezeResult> {
    py.detach(|| {
        let sc = &scenario.sc;
        let task = load_task(&task)?;
        let r = graspwell::study::optimize_squeeze(sc, &task)?;
        let json = to_json(&graspwell::report::Versioned::new("optimize_squeeze", &r))?;
        let names = task.directions.iter().map(|d| d.name.clone()).collect();
        Ok(SqueezeResult::new(r, names, json))
    })
    .map_err(|e| to_py(py, e))
}

/// Run the planner on a scenario (with its `[search]` table) against a task file, with
/// the options of `graspwell plan`; the result's `to_json()` is the text of `plan
/// --json` and `out_file_json()` that of the file `plan --out` (and `batch`) writes.
/// The search runs without the GIL; after each batch of candidates it takes the GIL
/// back to run Python's signal handlers and then `progress(done, total,
/// best_score_or_None)`. Ctrl-C (`KeyboardInterrupt`), or an exception raised by
/// `progress`, stops the search and is raised.
#[pyfunction]
#[pyo3(signature = (scenario, task, budget=None, seed=None, threads=None, top=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn plan(
    py: Python<'_>,
    scenario: &Scenario,
    task: PathBuf,
    budget: Option<usize>,
    seed: Option<u64>,
    threads: Option<usize>,
    top: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<PlanResult> {
    let check = || -> Result<(), Error> {
        if budget == Some(0) {
            return Err(arg_error("budget", "must be at least 1 candidate"));
        }
        if threads == Some(0) {
            return Err(arg_error("threads", "must be at least 1"));
        }
        if let Some(t) = threads.filter(|&t| t > MAX_THREADS) {
            return Err(arg_error(
                "threads",
                format!(
                    "{t} is more than {MAX_THREADS} (the result does not depend on the thread count)"
                ),
            ));
        }
        if top == Some(0) {
            return Err(arg_error("top", "must be at least 1"));
        }
        Ok(())
    };
    check().map_err(|e| to_py(py, e))?;
    let cancel = Arc::new(AtomicBool::new(false));
    // The first Python exception of the callback or of a signal handler (Ctrl-C).
    // With the candidates done and budgeted when it was raised.
    let raised: Mutex<Option<(PyErr, usize, usize)>> = Mutex::new(None);
    let result = py.detach(|| -> Result<_, Error> {
        let sc = &scenario.sc;
        let task = load_task(&task)?;
        graspwell::io::check_task(sc, &task)?;
        let mut planner = Planner::from_scenario(sc, &task.directions)?;
        if let Some(b) = budget {
            planner = planner.budget(b);
        }
        if let Some(t) = threads {
            planner = planner.threads(t);
        }
        if let Some(s) = seed {
            planner = planner.seed(s);
        }
        if let Some(k) = top {
            planner = planner.top(k);
        }
        let flag = cancel.clone();
        let raised_ref = &raised;
        let progress_ref = progress.as_ref();
        planner = planner
            .cancel_flag(cancel.clone())
            .on_progress(move |done, total, best| {
                if flag.load(Ordering::SeqCst) {
                    return;
                }
                Python::attach(|py| {
                    let outcome = py.check_signals().and_then(|()| match progress_ref {
                        Some(f) => f
                            .call1(py, (done, total, best.map(|c| c.score)))
                            .map(|_| ()),
                        None => Ok(()),
                    });
                    if let Err(e) = outcome {
                        flag.store(true, Ordering::SeqCst);
                        let mut slot = raised_ref.lock().unwrap_or_else(|p| p.into_inner());
                        slot.get_or_insert((e, done, total));
                    }
                });
            });
        let r = planner.run()?;
        // The CLI's own reports (graspwell::report): `plan --json` and the `--out`
        // file, with the best grasp's executable report, byte for byte.
        let grasp = graspwell::report::best_grasp(sc, &task.directions, &r)?;
        let texts = (
            to_json(&graspwell::report::PlanReport::new(&r, grasp.as_ref()))?,
            to_json(&graspwell::report::PlanOutFile::ended(&r, grasp.as_ref()))?,
        );
        Ok((r, texts))
    });
    if let Some((e, done, total)) = raised.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(mark_progress(
            py,
            e,
            done,
            total,
            ("graspwell.plan", "candidates"),
        ));
    }
    let (r, (json, out_json)) = result.map_err(|e| to_py(py, e))?;
    // A signal that arrived after the last batch.
    py.check_signals()?;
    if cancel.load(Ordering::SeqCst) {
        return Err(PyKeyboardInterrupt::new_err("the plan was interrupted"));
    }
    PlanResult::new(py, r, json, out_json)
}

/// The extension module.
#[pymodule]
fn _graspwell(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Hand>()?;
    m.add_class::<Scenario>()?;
    m.add_function(wrap_pyfunction!(load_hand, m)?)?;
    m.add_function(wrap_pyfunction!(optimize_squeeze, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    results::register(m)?;
    m.add("MAX_THREADS", MAX_THREADS)?;
    Ok(())
}
