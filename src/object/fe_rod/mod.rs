//! A finite-element rod (docs/model.md section 11.2): a straight rod along O's x axis,
//! discretised in 3-D Euler-Bernoulli beam elements (axial, torsion and both bending
//! stiffnesses), held at the section through O's origin, loaded at surface points.
//!
//! The object is free; its pose X_WO is the analysis state, so the compliance C_obj
//! that the analysis needs is that of the contact points relative to O under the
//! contact loads. Holding the rod at O (all six degrees of freedom of the node at
//! x = 0 fixed) is statically determinate: the reaction at the hold is minus the sum
//! of the contact loads, which in equilibrium is the external wrench acting at O. The
//! deformation, the stored energy and the contact displacements relative to the
//! section at O are therefore those of the free rod under its actual loads.
//!
//! Node degrees of freedom, in O: (u_x, u_y, u_z, theta_x, theta_y, theta_z), m and
//! rad. A load F at a surface point p_OC (the contact, at axial position x) reaches the
//! axis point (x, 0, 0) through a rigid arm r = p_OC - (x, 0, 0) (the section is rigid
//! in its plane): a force F and a moment r x F. The surface point moves by
//! u + theta x r. Within an element, axial displacement and twist are interpolated
//! linearly, the deflections by cubic Hermite polynomials, so a load may sit anywhere
//! along the rod, also between nodes (consistent loads, interpolated displacements;
//! the compliance stays symmetric). On a contact layout ([`FeContacts`]) the mesh is
//! refined with a node at every contact section, where the elements are exact.
//!
//! The stiffness is assembled and factored once per rod (a block-tridiagonal Cholesky
//! factorisation, 6 x 6 blocks, O(elements)); the compliance of a contact layout is
//! computed once per layout. Nothing here runs in the analysis' inner loop.

use nalgebra::{DMatrix, Matrix6, SMatrix, Vector3, Vector6};

use crate::error::FeRodError;

/// Fewest elements a rod may have.
pub const ELEMENTS_MIN: usize = 2;
/// Most elements a rod may have: the condition of the stiffness grows as
/// elements^3, and the compliances' round-off reaches about 1e-8 relative at this
/// count (point loads at nodes are exact at any count, so more buys nothing).
pub const ELEMENTS_MAX: usize = 1000;
/// Default element count of the uniform mesh (before the nodes at the hold and the
/// contacts are added, which make point loads exact at any count).
pub const ELEMENTS_DEFAULT: usize = 16;

/// Relative tolerance of "on the surface" and "along the inward normal" for contacts.
const SURFACE_TOL: f64 = 1e-6;

mod contacts;
mod element;
mod section;
mod spec;
mod stress;

pub use contacts::FeContacts;
use element::arm;
pub use element::{
    element_interpolation, element_stiffness, element_stiffness_shear, shear_parameters,
};
use section::positive;
pub use section::{RodMaterial, SectionProperties, SectionShape};
pub use spec::{ACCURACY_MIN, POISSON_DEFAULT, RodSpec, relative_change};
pub use stress::{MATERIAL_ALLOWABLE_STRESS, SAFETY_FACTOR, StressSite, material_allowable_stress};

/// A point load on the rod: a force (N, in O) at the point `point` (m, in O), which
/// reaches the axis at x = point.x through a rigid arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLoad {
    /// Where the force acts (m, in O).
    pub point: Vector3<f64>,
    /// The force (N, in O).
    pub force: Vector3<f64>,
}

/// A finite-element rod held at the section through O's origin (see the module docs).
#[derive(Debug, Clone)]
pub struct FeRod {
    shape: SectionShape,
    section: SectionProperties,
    material: RodMaterial,
    length: f64,
    /// Node positions along x (m), increasing, from -length/2 to length/2; one is 0.
    nodes: Vec<f64>,
    /// Index of the held node (x = 0).
    hold: usize,
    /// Element stiffness per element (12 x 12).
    k_el: Vec<SMatrix<f64, 12, 12>>,
    /// Block-tridiagonal Cholesky factor: per free node its pivot block's Cholesky
    /// factor (lower) and the coupling to the next free node (zero across the hold).
    pivots: Vec<Matrix6<f64>>,
    couplings: Vec<Matrix6<f64>>,
    /// Allowable bending plus axial stress (Pa); infinite: no stress limit.
    allowable_stress: f64,
    /// Timoshenko shear coefficient k, `None` for Euler-Bernoulli elements.
    shear: Option<f64>,
}

impl FeRod {
    /// The same rod with the allowable stress `stress` (Pa, finite and > 0): the
    /// analysis' `stress` constraint (docs/model.md section 11.2).
    pub fn with_allowable_stress(mut self, stress: f64) -> Result<Self, FeRodError> {
        if let Some(problem) = crate::analysis::validate::normal_positive_problem(stress) {
            return Err(FeRodError::AllowableStress {
                value: stress,
                problem,
            });
        }
        self.allowable_stress = stress;
        Ok(self)
    }

    /// The same rod in Timoshenko elements (docs/model.md section 11.2, "Shear"): shear
    /// deformation with the section's shear coefficient for Poisson's ratio
    /// nu = E / (2 G) - 1 ([`SectionShape::shear_coefficient`]).
    pub fn with_shear(mut self) -> Result<Self, FeRodError> {
        let nu = self.material.young_modulus / (2.0 * self.material.shear_modulus) - 1.0;
        self.shear = Some(self.shape.shear_coefficient(nu));
        self.factor()?;
        Ok(self)
    }

    /// The Timoshenko shear coefficient in use, `None` for Euler-Bernoulli elements.
    pub fn shear_coefficient(&self) -> Option<f64> {
        self.shear
    }

    /// Allowable stress (Pa); infinite when there is no stress limit.
    pub fn allowable_stress(&self) -> f64 {
        self.allowable_stress
    }

    /// A rod of `length` (m) centred on O's origin along O's x, of section `shape` and
    /// material `material`, in `elements` equal elements (a node is added at x = 0,
    /// where the rod is held, when the count is odd). Errors name what is wrong.
    pub fn new(
        length: f64,
        shape: SectionShape,
        material: RodMaterial,
        elements: usize,
    ) -> Result<Self, FeRodError> {
        positive("length", length)?;
        let section = shape.properties()?;
        material.check()?;
        if !(ELEMENTS_MIN..=ELEMENTS_MAX).contains(&elements) {
            return Err(FeRodError::Elements { got: elements });
        }
        let mut nodes: Vec<f64> = (0..=elements)
            .map(|k| length * (k as f64 / elements as f64 - 0.5))
            .collect();
        if elements % 2 == 0 {
            nodes[elements / 2] = 0.0;
        } else {
            nodes.insert(elements.div_ceil(2), 0.0);
        }
        let mut rod = FeRod {
            shape,
            section,
            material,
            length,
            nodes,
            hold: 0,
            k_el: Vec::new(),
            pivots: Vec::new(),
            couplings: Vec::new(),
            allowable_stress: f64::INFINITY,
            shear: None,
        };
        rod.factor()?;
        Ok(rod)
    }

    /// The same rod with a node added at each axial position of `xs` (m, within the
    /// rod) that is not within 1e-9 of the length of an existing node. Point loads at
    /// nodes are solved exactly: for a prismatic Euler-Bernoulli rod the response to
    /// a point load is cubic (bending) or linear (axial, twist) between loads, which
    /// the elements represent exactly, so the nodal values are those of beam theory
    /// whatever the element count (docs/model.md section 11.2).
    pub fn with_nodes_at(&self, xs: &[f64]) -> Result<Self, FeRodError> {
        let mut nodes = self.nodes.clone();
        let tol = 1e-9 * self.length;
        for &x in xs {
            let x = x.clamp(-0.5 * self.length, 0.5 * self.length);
            if nodes.iter().all(|&n| (n - x).abs() > tol) {
                nodes.push(x);
            }
        }
        nodes.sort_by(f64::total_cmp);
        let mut rod = FeRod {
            nodes,
            k_el: Vec::new(),
            pivots: Vec::new(),
            couplings: Vec::new(),
            ..self.clone()
        };
        rod.factor()?;
        Ok(rod)
    }

    /// Assemble and factor the stiffness of the free nodes (all but the hold), a
    /// block-tridiagonal matrix: S_0 = D_0, S_k = D_k - E_{k-1}^T S_{k-1}^-1 E_{k-1}.
    fn factor(&mut self) -> Result<(), FeRodError> {
        self.hold = self
            .nodes
            .iter()
            .position(|&x| x == 0.0)
            .expect("a node at 0");
        self.k_el = self
            .nodes
            .windows(2)
            .map(|w| {
                let l = w[1] - w[0];
                match self.shear {
                    None => element_stiffness(&self.section, &self.material, l),
                    Some(k) => {
                        let (py, pz) = shear_parameters(&self.section, &self.material, l, k);
                        element_stiffness_shear(&self.section, &self.material, l, py, pz)
                    }
                }
            })
            .collect();
        let nn = self.nodes.len();
        let free: Vec<usize> = (0..nn).filter(|&i| i != self.hold).collect();
        let mut pivots = Vec::with_capacity(free.len());
        let mut couplings = Vec::with_capacity(free.len());
        let mut prev: Option<(Matrix6<f64>, Matrix6<f64>)> = None; // (L_{k-1}, E_{k-1})
        for (k, &i) in free.iter().enumerate() {
            let mut d = Matrix6::zeros();
            if i > 0 {
                d += self.k_el[i - 1].fixed_view::<6, 6>(6, 6);
            }
            if i + 1 < nn {
                d += self.k_el[i].fixed_view::<6, 6>(0, 0);
            }
            if let Some((l, e)) = &prev {
                // E^T S^-1 E = (L^-1 E)^T (L^-1 E).
                let y = l.solve_lower_triangular(e).ok_or(FeRodError::Singular)?;
                d -= y.transpose() * y;
            }
            let chol = d.cholesky().ok_or(FeRodError::Singular)?;
            let l = chol.l();
            if l.iter().any(|v| !v.is_finite()) {
                return Err(FeRodError::Singular);
            }
            // Coupling to the next free node: the element between them, unless the
            // hold lies between (then the two halves are independent).
            let e = match free.get(k + 1) {
                Some(&j) if j == i + 1 => self.k_el[i].fixed_view::<6, 6>(0, 6).into_owned(),
                _ => Matrix6::zeros(),
            };
            pivots.push(l);
            couplings.push(e);
            prev = Some((l, e));
        }
        self.pivots = pivots;
        self.couplings = couplings;
        Ok(())
    }

    /// Free-node index of node `i` (`None` for the hold).
    fn free_index(&self, i: usize) -> Option<usize> {
        use std::cmp::Ordering::*;
        match i.cmp(&self.hold) {
            Less => Some(i),
            Equal => None,
            Greater => Some(i - 1),
        }
    }

    /// Solve K u = b in place over the free nodes (6 per free node, ordered by x).
    fn solve_in_place(&self, b: &mut [Vector6<f64>]) {
        let m = self.pivots.len();
        // Forward: y_k = L_k^-1 (b_k - E_{k-1}^T S_{k-1}^-1 y'_{k-1}), with the
        // factor S_k = L_k L_k^T; keep z_k = L_k^-1 (...).
        for k in 0..m {
            if k > 0 {
                let zprev = b[k - 1];
                let lprev = &self.pivots[k - 1];
                // S_{k-1}^-1 b'_{k-1} = L^-T z_{k-1}; contributes -E^T L^-T z.
                let w = lprev.tr_solve_lower_triangular(&zprev).expect("factored");
                b[k] -= self.couplings[k - 1].transpose() * w;
            }
            b[k] = self.pivots[k]
                .solve_lower_triangular(&b[k])
                .expect("factored");
        }
        // Backward: x_k = L_k^-T (z_k - L_k^-1 E_k x_{k+1}).
        for k in (0..m).rev() {
            let mut z = b[k];
            if k + 1 < m {
                let ex = self.couplings[k] * b[k + 1];
                z -= self.pivots[k]
                    .solve_lower_triangular(&ex)
                    .expect("factored");
            }
            b[k] = self.pivots[k]
                .tr_solve_lower_triangular(&z)
                .expect("factored");
        }
    }

    /// The element containing axial position `x` and the fraction along it.
    fn locate(&self, x: f64) -> (usize, f64) {
        let ne = self.nodes.len() - 1;
        let e = match self.nodes.partition_point(|&n| n <= x) {
            0 => 0,
            k => (k - 1).min(ne - 1),
        };
        let (a, b) = (self.nodes[e], self.nodes[e + 1]);
        (e, ((x - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// Nodal displacements (u; theta) of every node (m, rad, in O; zero at the hold)
    /// under the point loads `loads`. Allocates: for set-up and checks, not the inner
    /// loop.
    pub fn nodal_displacements(&self, loads: &[PointLoad]) -> Vec<Vector6<f64>> {
        let mut b = vec![Vector6::zeros(); self.pivots.len()];
        for ld in loads {
            let (e, xi) = self.locate(ld.point.x);
            let l = self.nodes[e + 1] - self.nodes[e];
            let r = Vector3::new(0.0, ld.point.y, ld.point.z);
            let g: SMatrix<f64, 12, 1> =
                element_interpolation(xi, l).transpose() * (arm(&r).transpose() * ld.force);
            for (end, node) in [(0, e), (1, e + 1)] {
                if let Some(k) = self.free_index(node) {
                    b[k] += g.fixed_view::<6, 1>(6 * end, 0);
                }
            }
        }
        self.solve_in_place(&mut b);
        let mut u = vec![Vector6::zeros(); self.nodes.len()];
        for (i, ui) in u.iter_mut().enumerate() {
            if let Some(k) = self.free_index(i) {
                *ui = b[k];
            }
        }
        u
    }

    /// (u; theta) of the axis point at `x` (m, rad, in O) from nodal displacements.
    pub fn axis_motion(&self, u: &[Vector6<f64>], x: f64) -> Vector6<f64> {
        let (e, xi) = self.locate(x);
        let l = self.nodes[e + 1] - self.nodes[e];
        let mut ue = SMatrix::<f64, 12, 1>::zeros();
        ue.fixed_view_mut::<6, 1>(0, 0).copy_from(&u[e]);
        ue.fixed_view_mut::<6, 1>(6, 0).copy_from(&u[e + 1]);
        element_interpolation(xi, l) * ue
    }

    /// Displacement (m, in O) of the surface point `point` (in O) and the rotation
    /// vector of its section (rad, in O), from nodal displacements `u`.
    pub fn surface_motion(
        &self,
        u: &[Vector6<f64>],
        point: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let m = self.axis_motion(u, point.x);
        let r = Vector3::new(0.0, point.y, point.z);
        (arm(&r) * m, m.fixed_rows::<3>(3).into_owned())
    }

    /// Strain energy 1/2 u^T K u of nodal displacements `u` (J), summed element by
    /// element.
    pub fn strain_energy(&self, u: &[Vector6<f64>]) -> f64 {
        let mut e = 0.0;
        for (k, ke) in self.k_el.iter().enumerate() {
            let mut ue = SMatrix::<f64, 12, 1>::zeros();
            ue.fixed_view_mut::<6, 1>(0, 0).copy_from(&u[k]);
            ue.fixed_view_mut::<6, 1>(6, 0).copy_from(&u[k + 1]);
            e += 0.5 * (ue.transpose() * ke * ue)[(0, 0)];
        }
        e
    }

    /// Compliance of the surface points `points` (m, in O): the 3n x 3n matrices
    /// (displacement of point i per unit force at point j, m/N, O components) and
    /// (rotation vector of point i's section per unit force at point j, rad/N). One
    /// solve per column: 3n solves, O(elements) each.
    pub fn point_compliance(&self, points: &[Vector3<f64>]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = points.len();
        let mut c = DMatrix::zeros(3 * n, 3 * n);
        let mut t = DMatrix::zeros(3 * n, 3 * n);
        for (j, pj) in points.iter().enumerate() {
            for a in 0..3 {
                let u = self.nodal_displacements(&[PointLoad {
                    point: *pj,
                    force: Vector3::ith(a, 1.0),
                }]);
                for (i, pi) in points.iter().enumerate() {
                    let (d, th) = self.surface_motion(&u, pi);
                    for r in 0..3 {
                        c[(3 * i + r, 3 * j + a)] = d[r];
                        t[(3 * i + r, 3 * j + a)] = th[r];
                    }
                }
            }
        }
        // Symmetric by Maxwell-Betti up to round-off (tests/fe_rod.rs checks it);
        // C_obj is symmetrised when it is expressed in contact frames.
        (c, t)
    }

    /// Section shape.
    pub fn shape(&self) -> &SectionShape {
        &self.shape
    }
    /// Section properties.
    pub fn section(&self) -> &SectionProperties {
        &self.section
    }
    /// Material constants.
    pub fn material(&self) -> &RodMaterial {
        &self.material
    }
    /// Length (m).
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Node positions along x (m, in O).
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }
    /// Number of elements.
    pub fn elements(&self) -> usize {
        self.nodes.len() - 1
    }
}
