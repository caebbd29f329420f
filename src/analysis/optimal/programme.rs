//! The cone programme itself: affine rows over (y, alpha, t) in clarabel's standard
//! form, the objectives the module's outcomes need, and the solve.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    SupportedConeT::{NonnegativeConeT, SecondOrderConeT},
};
use nalgebra::DVector;

use super::super::constraints::rows::{Cone, Family, Form};
use super::super::constraints::{contact, energy, friction, joint};
use super::linearised::Linearised;

use crate::error::{Error, Result};

/// An affine expression c + a . x over the programme's variables, with `a` sparse:
/// (variable, coefficient) pairs in increasing variable order. A row touches y, one
/// alpha_j and t at most, so a dense `a` made the programme's size grow as the square
/// of the number of directions (6 GB for 20,000); sparse, it grows linearly. The
/// coefficients and their order are those the dense form had (same sums in the same
/// order), so the programme clarabel receives is the same.
#[derive(Debug, Clone)]
pub(super) struct Aff {
    c: f64,
    a: Vec<(usize, f64)>,
}

impl Aff {
    pub(super) fn zero(_nx: usize) -> Self {
        Aff {
            c: 0.0,
            a: Vec::new(),
        }
    }

    pub(super) fn var(nx: usize, k: usize, coef: f64, c: f64) -> Self {
        let mut e = Aff::zero(nx);
        e.set(k, coef);
        e.c = c;
        e
    }

    /// Set the coefficient of variable `k` to `v`.
    pub(super) fn set(&mut self, k: usize, v: f64) {
        match self.a.binary_search_by_key(&k, |&(j, _)| j) {
            Ok(i) => self.a[i].1 = v,
            Err(i) => self.a.insert(i, (k, v)),
        }
    }

    pub(super) fn axpy(&mut self, s: f64, o: &Aff) {
        self.c += s * o.c;
        let mut out = Vec::with_capacity(self.a.len() + o.a.len());
        let (mut i, mut j) = (0, 0);
        while i < self.a.len() || j < o.a.len() {
            let ki = self.a.get(i).map_or(usize::MAX, |e| e.0);
            let kj = o.a.get(j).map_or(usize::MAX, |e| e.0);
            if ki < kj {
                out.push(self.a[i]);
                i += 1;
            } else if kj < ki {
                // As the dense form: 0 + s y.
                out.push((kj, 0.0 + s * o.a[j].1));
                j += 1;
            } else {
                out.push((ki, self.a[i].1 + s * o.a[j].1));
                i += 1;
                j += 1;
            }
        }
        self.a = out;
    }

    pub(super) fn scaled(&self, s: f64) -> Aff {
        Aff {
            c: self.c * s,
            a: self.a.iter().map(|&(k, v)| (k, v * s)).collect(),
        }
    }
}

/// Rows of A x + s = b, s in the cones (clarabel's standard form): a row holding the
/// affine expression e(x) = c + a . x as its slack has b = c, A = -a.
#[derive(Default)]
pub(super) struct Rows {
    ii: Vec<usize>,
    jj: Vec<usize>,
    vv: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Rows {
    pub(super) fn push(&mut self, e: &Aff, homogeneous: bool) {
        let r = self.b.len();
        for &(j, v) in &e.a {
            if v != 0.0 {
                self.ii.push(r);
                self.jj.push(j);
                self.vv.push(-v);
            }
        }
        self.b.push(if homogeneous { 0.0 } else { e.c });
    }

    pub(super) fn nonneg(&mut self, es: &[Aff], homogeneous: bool) {
        if es.is_empty() {
            return;
        }
        for e in es {
            self.push(e, homogeneous);
        }
        self.cones.push(NonnegativeConeT(es.len()));
    }

    pub(super) fn soc(&mut self, es: &[Aff], homogeneous: bool) {
        for e in es {
            self.push(e, homogeneous);
        }
        self.cones.push(SecondOrderConeT(es.len()));
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Goal {
    /// Maximise t.
    Margin,
    /// Minimise the total internal normal force with t >= t_min.
    LeastSqueeze { t_min: f64 },
    /// Maximise t over the recession cone (constants zero, t <= 1).
    Recession,
    /// Is there an internal force satisfying the constraints at alpha = 0?
    Squeeze,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Config {
    pub(super) goal: Goal,
    pub(super) energy: bool,
    pub(super) effort: bool,
    /// The FE rod's stress limit (when the rod has one).
    pub(super) stress: bool,
}

pub(super) struct Problem<'a> {
    pub(super) lin: &'a Linearised,
    /// The fixed internal force, if any.
    pub(super) fixed: Option<DVector<f64>>,
    pub(super) min_push: f64,
    pub(super) max_push: Option<f64>,
    /// Number of y variables (0 with a fixed force).
    pub(super) ny: usize,
    /// The task directions in this programme (indices into `lin`'s).
    pub(super) dirs: Vec<usize>,
}

pub(super) struct Solved {
    pub(super) status: SolverStatus,
    pub(super) x: Vec<f64>,
    pub(super) iterations: u32,
    pub(super) time: f64,
}

impl Problem<'_> {
    pub(super) fn nd(&self) -> usize {
        self.dirs.len()
    }

    pub(super) fn nx(&self) -> usize {
        self.ny + self.nd() + 1
    }

    pub(super) fn t_index(&self) -> usize {
        self.ny + self.nd()
    }

    /// The contact wrenches f = f_const + N y + alpha_j df_1,j (one affine expression
    /// per component of the layout); `dir` None: the internal force alone (alpha = 0).
    pub(super) fn forces(&self, dir: Option<usize>) -> Vec<Aff> {
        let nx = self.nx();
        let m = self.lin.layout.dim();
        (0..m)
            .map(|k| {
                let mut e = Aff::zero(nx);
                if let Some(f) = &self.fixed {
                    e.c = f[k];
                }
                for l in 0..self.ny {
                    e.set(l, self.lin.basis[(k, l)]);
                }
                if let Some(j) = dir {
                    e.set(self.ny + j, self.lin.df[self.dirs[j]][k]);
                }
                e
            })
            .collect()
    }

    /// The force constraints of one state (docs/model.md section 5 items 1, 2, 3, 5, and
    /// the FE rod's stress, section 11.2) into `rows`; `floor` (N) on the normal forces.
    /// Each family's file gives its rows; this only assembles them, in a fixed order:
    /// contact, friction per contact, energy, stress, effort.
    pub(super) fn force_rows(
        &self,
        f: &[Aff],
        floor: f64,
        cfg: &Config,
        rows: &mut Rows,
        hom: bool,
    ) {
        let lin = self.lin;
        let lay = &lin.layout;
        self.assemble(&contact::rows(lay, &lin.mu, floor), f, rows, hom);
        for i in 0..lin.n {
            let cone = friction::rows(lay.model(i), lin.mu[i], lay.offset(i));
            self.assemble(&cone, f, rows, hom);
        }
        if cfg.energy
            && let Some((_, fac)) = &lin.energy
        {
            self.assemble(&energy::rows(fac, lin.e_max), f, rows, hom);
        }
        if cfg.stress
            && let Some(st) = &lin.stress
        {
            self.assemble(&st.rows(), f, rows, hom);
        }
        if cfg.effort {
            self.assemble(&joint::effort_rows(&lin.j, &lin.efforts), f, rows, hom);
        }
    }

    /// A family's rows (plain data over the layout's components) as affine rows over
    /// the programme's variables, `f` the state's contact forces, into `rows`.
    fn assemble(&self, family: &Family, f: &[Aff], rows: &mut Rows, hom: bool) {
        let nx = self.nx();
        let forms: Vec<Aff> = family
            .forms
            .iter()
            .map(|form| match form {
                Form::Component(k, s) if *s == 1.0 => f[*k].clone(),
                Form::Component(k, s) => f[*k].scaled(*s),
                Form::Sum(terms) => {
                    let mut e = Aff::zero(nx);
                    for &(k, s) in terms {
                        e.axpy(s, &f[k]);
                    }
                    e
                }
            })
            .collect();
        for (cone, group) in &family.groups {
            let es: Vec<Aff> = group
                .iter()
                .map(|row| match (row.constant, row.terms.as_slice()) {
                    (None, &[(t, 1.0)]) => forms[t].clone(),
                    (c, terms) => {
                        let mut e = Aff::zero(nx);
                        if let Some(c) = c {
                            e.c = c;
                        }
                        for &(t, s) in terms {
                            e.axpy(s, &forms[t]);
                        }
                        e
                    }
                })
                .collect();
            match cone {
                Cone::Nonnegative => rows.nonneg(&es, hom),
                Cone::SecondOrder => rows.soc(&es, hom),
            }
        }
    }

    pub(super) fn build(&self, cfg: &Config) -> (Vec<f64>, Rows) {
        let lin = self.lin;
        let nx = self.nx();
        let ti = self.t_index();
        let hom = cfg.goal == Goal::Recession;
        let mut rows = Rows::default();
        let free = self.fixed.is_none();

        // The internal force alone (alpha = 0), with the floor and ceiling on its
        // normal forces (N).
        let f0 = self.forces(None);
        let floor = if free { self.min_push } else { 0.0 };
        self.force_rows(&f0, floor, cfg, &mut rows, hom);
        if free && let Some(cap) = self.max_push {
            self.assemble(
                &contact::ceiling_rows(&lin.layout, cap),
                &f0,
                &mut rows,
                hom,
            );
        }

        // Linear rows in (alpha, t); the flag keeps the constant on the recession cone.
        let mut lin_rows: Vec<(Aff, bool)> = Vec::new();
        if cfg.goal == Goal::Squeeze {
            // No direction: keep alpha and t bounded, 0 <= alpha_j, t <= 1.
            for k in self.ny..nx {
                lin_rows.push((Aff::var(nx, k, 1.0, 0.0), false));
                lin_rows.push((Aff::var(nx, k, -1.0, 1.0), false));
            }
        } else {
            for (j, &dj) in self.dirs.iter().enumerate() {
                let fj = self.forces(Some(j));
                self.force_rows(&fj, 0.0, cfg, &mut rows, hom);
                let aj = self.ny + j;
                // Margin: alpha_j - s_j t >= 0.
                let mut m = Aff::var(nx, aj, 1.0, 0.0);
                m.set(ti, -lin.required[dj]);
                lin_rows.push((m, false));
                // Ceiling and joint limits: alpha_j <= min(alpha_cap, joint bound), the
                // joint bound being the first alpha at which q_k + alpha dq_1,j,k
                // reaches a limit (one row: they all bound alpha_j alone). On the
                // recession cone the ceiling is dropped and a joint bound leaves
                // alpha_j <= 0.
                let jb = lin.joint_bound[dj];
                if !hom {
                    lin_rows.push((Aff::var(nx, aj, -1.0, lin.alpha_cap.min(jb)), false));
                } else if jb.is_finite() {
                    lin_rows.push((Aff::var(nx, aj, -1.0, 0.0), false));
                }
            }
            // t >= 0.
            lin_rows.push((Aff::var(nx, ti, 1.0, 0.0), false));
            match cfg.goal {
                // The recession cone's normalisation t <= 1 keeps its constant.
                Goal::Recession => lin_rows.push((Aff::var(nx, ti, -1.0, 1.0), true)),
                Goal::LeastSqueeze { t_min } => {
                    lin_rows.push((Aff::var(nx, ti, 1.0, -t_min), false))
                }
                _ => {}
            }
        }
        for (e, keep) in &lin_rows {
            rows.push(e, hom && !keep);
        }
        if !lin_rows.is_empty() {
            rows.cones.push(NonnegativeConeT(lin_rows.len()));
        }

        let mut q = vec![0.0; nx];
        match cfg.goal {
            Goal::Margin | Goal::Recession => q[ti] = -1.0,
            Goal::LeastSqueeze { .. } => {
                for (l, ql) in q.iter_mut().enumerate().take(self.ny) {
                    *ql = (0..lin.n)
                        .map(|i| lin.basis[(lin.layout.offset(i) + 2, l)])
                        .sum();
                }
            }
            Goal::Squeeze => {}
        }
        (q, rows)
    }

    pub(super) fn solve(&self, cfg: Config) -> Result<Solved> {
        let nx = self.nx();
        let (q, rows) = self.build(&cfg);
        let m = rows.b.len();
        let p = CscMatrix::<f64>::zeros((nx, nx));
        let a = CscMatrix::new_from_triplets(m, nx, rows.ii, rows.jj, rows.vv);
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &q, &a, &rows.b, &rows.cones, settings)
            .map_err(|e| Error::Internal(format!("the cone programme is malformed: {e}")))?;
        solver.solve();
        let sol = &solver.solution;
        Ok(Solved {
            status: sol.status,
            x: sol.x.clone(),
            iterations: sol.iterations,
            time: sol.solve_time,
        })
    }

    pub(super) fn internal_force(&self, x: &[f64]) -> DVector<f64> {
        let mut f = match &self.fixed {
            Some(f) => f.clone(),
            None => DVector::zeros(self.lin.layout.dim()),
        };
        for l in 0..self.ny {
            f.axpy(x[l], &self.lin.basis.column(l), 1.0);
        }
        f
    }
}

pub(super) fn solved(s: SolverStatus) -> bool {
    matches!(s, SolverStatus::Solved | SolverStatus::AlmostSolved)
}

pub(super) fn infeasible(s: SolverStatus) -> bool {
    matches!(
        s,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
    )
}
