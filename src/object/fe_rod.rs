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

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, SMatrix, Vector3, Vector6};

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

/// Cross-section of the rod, in the plane of O's y and z axes (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionShape {
    /// Solid circle of diameter `d` (m).
    Circle {
        /// Diameter (m).
        d: f64,
    },
    /// Tube of outer and inner diameters (m), inner < outer.
    Tube {
        /// Outer diameter (m).
        outer: f64,
        /// Inner diameter (m).
        inner: f64,
    },
    /// Solid rectangle: `width` along O's y, `height` along O's z (m).
    Rectangle {
        /// Size along y (m).
        width: f64,
        /// Size along z (m).
        height: f64,
    },
    /// A section given by its properties; its surface is not known, so contacts are
    /// not checked to lie on it.
    General {
        /// Area A (m^2).
        area: f64,
        /// Second moment about y, I_y = int z^2 dA (m^4): bending in the x-z plane.
        i_y: f64,
        /// Second moment about z, I_z = int y^2 dA (m^4): bending in the x-y plane.
        i_z: f64,
        /// Torsion constant J (m^4): twist rate = torque / (G J).
        j: f64,
        /// Largest distance of a fibre from the axis along y (m), for stresses.
        c_y: f64,
        /// Largest distance of a fibre from the axis along z (m), for stresses.
        c_z: f64,
    },
}

/// Section properties (SI): area (m^2), second moments and torsion constant (m^4),
/// extreme fibre distances (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProperties {
    /// Area A (m^2).
    pub area: f64,
    /// I_y = int z^2 dA (m^4).
    pub i_y: f64,
    /// I_z = int y^2 dA (m^4).
    pub i_z: f64,
    /// Torsion constant J (m^4).
    pub j: f64,
    /// Extreme fibre distance along y (m).
    pub c_y: f64,
    /// Extreme fibre distance along z (m).
    pub c_z: f64,
}

fn positive(field: &'static str, value: f64) -> Result<(), FeRodError> {
    match crate::analysis::validate::normal_positive_problem(value) {
        None => Ok(()),
        Some(problem) => Err(FeRodError::Size {
            field,
            value,
            problem,
        }),
    }
}

impl SectionShape {
    /// The section's properties, after checking its sizes (finite, > 0, a tube's
    /// inner diameter below its outer).
    ///
    /// Circle and tube: A = pi (D^4 - d^4) / 4 ... exact; J = I_y + I_z (polar moment,
    /// exact for round sections). Rectangle a x b (a >= b): I = a b^3 / 12 about the
    /// long axis; torsion constant J = a b^3 (1/3 - 0.21 (b / a) (1 - b^4 / (12 a^4)))
    /// (Roark's Formulas for Stress and Strain, 7th ed., table 10.7 case 4; within
    /// 0.5 % of the series solution).
    pub fn properties(&self) -> Result<SectionProperties, FeRodError> {
        use std::f64::consts::PI;
        match *self {
            SectionShape::Circle { d } => {
                positive("diameter", d)?;
                let i = PI * d.powi(4) / 64.0;
                Ok(SectionProperties {
                    area: PI * d * d / 4.0,
                    i_y: i,
                    i_z: i,
                    j: 2.0 * i,
                    c_y: 0.5 * d,
                    c_z: 0.5 * d,
                })
            }
            SectionShape::Tube { outer, inner } => {
                positive("diameter", outer)?;
                positive("inner_diameter", inner)?;
                if inner >= outer {
                    return Err(FeRodError::TubeInner { inner, outer });
                }
                let i = PI * (outer.powi(4) - inner.powi(4)) / 64.0;
                Ok(SectionProperties {
                    area: PI * (outer * outer - inner * inner) / 4.0,
                    i_y: i,
                    i_z: i,
                    j: 2.0 * i,
                    c_y: 0.5 * outer,
                    c_z: 0.5 * outer,
                })
            }
            SectionShape::Rectangle { width, height } => {
                positive("width", width)?;
                positive("height", height)?;
                let (a, b) = (width.max(height), width.min(height));
                let r = b / a;
                Ok(SectionProperties {
                    area: width * height,
                    i_y: width * height.powi(3) / 12.0,
                    i_z: height * width.powi(3) / 12.0,
                    j: a * b.powi(3) * (1.0 / 3.0 - 0.21 * r * (1.0 - r.powi(4) / 12.0)),
                    c_y: 0.5 * width,
                    c_z: 0.5 * height,
                })
            }
            SectionShape::General {
                area,
                i_y,
                i_z,
                j,
                c_y,
                c_z,
            } => {
                positive("area", area)?;
                positive("i_y", i_y)?;
                positive("i_z", i_z)?;
                positive("torsion_constant", j)?;
                positive("c_y", c_y)?;
                positive("c_z", c_z)?;
                Ok(SectionProperties {
                    area,
                    i_y,
                    i_z,
                    j,
                    c_y,
                    c_z,
                })
            }
        }
    }

    /// Why the contact frame `x0` (in O, z = inward normal) is not on this section's
    /// surface, `None` if it is (or if the surface is unknown: [`SectionShape::General`]).
    fn surface_problem(&self, contact: usize, x0: &Isometry3<f64>) -> Option<FeRodError> {
        let p = x0.translation.vector;
        let n = x0.rotation * Vector3::z();
        let (ry, rz) = (p.y, p.z);
        let rho = (ry * ry + rz * rz).sqrt();
        let round = |radius: f64| {
            if (rho - radius).abs() > SURFACE_TOL * radius {
                return Some(FeRodError::OffSurface {
                    contact,
                    distance: rho,
                    expected: format!("the circle of radius {radius} m"),
                });
            }
            let inward = Vector3::new(0.0, -ry, -rz) / rho;
            if (n - inward).norm() > SURFACE_TOL {
                return Some(FeRodError::NotInwardNormal { contact });
            }
            None
        };
        match *self {
            SectionShape::Circle { d } => round(0.5 * d),
            SectionShape::Tube { outer, .. } => round(0.5 * outer),
            SectionShape::Rectangle { width, height } => {
                let (hy, hz) = (0.5 * width, 0.5 * height);
                let tol = SURFACE_TOL * hy.max(hz);
                let on_y = (ry.abs() - hy).abs() <= tol && rz.abs() <= hz + tol;
                let on_z = (rz.abs() - hz).abs() <= tol && ry.abs() <= hy + tol;
                if !on_y && !on_z {
                    return Some(FeRodError::OffSurface {
                        contact,
                        distance: rho,
                        expected: format!("the rectangle {width} m x {height} m"),
                    });
                }
                // Inward normal of the face (at an edge either face's is accepted).
                let ok_y = on_y && (n - Vector3::new(0.0, -ry.signum(), 0.0)).norm() <= SURFACE_TOL;
                let ok_z = on_z && (n - Vector3::new(0.0, 0.0, -rz.signum())).norm() <= SURFACE_TOL;
                if !ok_y && !ok_z {
                    return Some(FeRodError::NotInwardNormal { contact });
                }
                None
            }
            SectionShape::General { .. } => None,
        }
    }
}

/// Elastic constants of the rod's material (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodMaterial {
    /// Young modulus E (Pa).
    pub young_modulus: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
}

impl RodMaterial {
    /// E and G given (Pa).
    pub fn new(young_modulus: f64, shear_modulus: f64) -> Self {
        RodMaterial {
            young_modulus,
            shear_modulus,
        }
    }

    /// E (Pa) and Poisson's ratio nu: G = E / (2 (1 + nu)) (isotropic).
    pub fn from_poisson(young_modulus: f64, poisson_ratio: f64) -> Result<Self, FeRodError> {
        if !(poisson_ratio.is_finite() && poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return Err(FeRodError::PoissonRatio {
                value: poisson_ratio,
            });
        }
        Ok(RodMaterial {
            young_modulus,
            shear_modulus: young_modulus / (2.0 * (1.0 + poisson_ratio)),
        })
    }

    fn check(&self) -> Result<(), FeRodError> {
        for (field, v) in [
            ("young_modulus", self.young_modulus),
            ("shear_modulus", self.shear_modulus),
        ] {
            if let Some(problem) = crate::analysis::validate::normal_positive_problem(v) {
                return Err(FeRodError::Modulus {
                    field,
                    value: v,
                    problem,
                });
            }
        }
        Ok(())
    }
}

/// The 12 x 12 stiffness of one Euler-Bernoulli element of length `l` (m) along x,
/// degrees of freedom (u_x, u_y, u_z, theta_x, theta_y, theta_z) at each end
/// (docs/model.md section 11.2, (F1)).
pub fn element_stiffness(
    sec: &SectionProperties,
    mat: &RodMaterial,
    l: f64,
) -> SMatrix<f64, 12, 12> {
    let mut k = SMatrix::<f64, 12, 12>::zeros();
    let ea = mat.young_modulus * sec.area / l;
    let gj = mat.shear_modulus * sec.j / l;
    let mut put = |a: usize, b: usize, v: f64| {
        k[(a, b)] += v;
        if a != b {
            k[(b, a)] += v;
        }
    };
    // Axial and torsion: two-node bars.
    for (d, s) in [(0, ea), (3, gj)] {
        put(d, d, s);
        put(d + 6, d + 6, s);
        put(d, d + 6, -s);
    }
    // Bending: (v, theta_z) with E I_z, theta_z = v'; (w, theta_y) with E I_y,
    // theta_y = -w' (the sign flips the coupling terms).
    for (t, r, ei, sgn) in [
        (1, 5, mat.young_modulus * sec.i_z, 1.0),
        (2, 4, mat.young_modulus * sec.i_y, -1.0),
    ] {
        let c = ei / (l * l * l);
        let (t1, r1, t2, r2) = (t, r, t + 6, r + 6);
        put(t1, t1, 12.0 * c);
        put(t2, t2, 12.0 * c);
        put(t1, t2, -12.0 * c);
        put(r1, r1, 4.0 * l * l * c);
        put(r2, r2, 4.0 * l * l * c);
        put(r1, r2, 2.0 * l * l * c);
        put(t1, r1, sgn * 6.0 * l * c);
        put(t1, r2, sgn * 6.0 * l * c);
        put(t2, r1, -sgn * 6.0 * l * c);
        put(t2, r2, -sgn * 6.0 * l * c);
    }
    k
}

/// Interpolation at fraction `xi` in [0, 1] of an element of length `l`: the 6 x 12
/// matrix mapping the element's nodal degrees of freedom to (u, theta) at that axis
/// point (linear for u_x and theta_x, cubic Hermite for the deflections, their
/// derivatives for the bending rotations).
pub fn element_interpolation(xi: f64, l: f64) -> SMatrix<f64, 6, 12> {
    let mut n = SMatrix::<f64, 6, 12>::zeros();
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let h = [
        1.0 - 3.0 * x2 + 2.0 * x3,
        l * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
    ];
    let dh = [
        (6.0 * x2 - 6.0 * xi) / l,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / l,
        3.0 * x2 - 2.0 * xi,
    ];
    for d in [0, 3] {
        n[(d, d)] = 1.0 - xi;
        n[(d, d + 6)] = xi;
    }
    // v = h0 v1 + h1 tz1 + h2 v2 + h3 tz2, theta_z = v'.
    for (row, f) in [(1, &h), (5, &dh)] {
        n[(row, 1)] = f[0];
        n[(row, 5)] = f[1];
        n[(row, 7)] = f[2];
        n[(row, 11)] = f[3];
    }
    // w = h0 w1 - h1 ty1 + h2 w2 - h3 ty2, theta_y = -w'.
    for (row, f, s) in [(2, &h, 1.0), (4, &dh, -1.0)] {
        n[(row, 2)] = s * f[0];
        n[(row, 4)] = -s * f[1];
        n[(row, 8)] = s * f[2];
        n[(row, 10)] = -s * f[3];
    }
    n
}

/// The rigid arm of a surface point: A = [I, -[r]x] (3 x 6), so that the point moves by
/// A (u; theta) = u + theta x r and a force F there loads the axis point with
/// A^T F = (F; r x F).
fn arm(r: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    let mut a = SMatrix::<f64, 3, 6>::zeros();
    a.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    a.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-r.cross_matrix()));
    a
}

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
            .map(|w| element_stiffness(&self.section, &self.material, w[1] - w[0]))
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

/// Whether every contact pushes to one side: the inward normals' components across the
/// axis (in O's y-z plane) all lie in an open half-plane (their largest angular gap
/// exceeds pi), or some normal has none. Such contacts cannot squeeze the rod: no
/// combination of pushes (f_z >= 0) cancels across the axis.
fn one_sided(x0_oc: &[Isometry3<f64>]) -> bool {
    let mut angles: Vec<f64> = Vec::with_capacity(x0_oc.len());
    for x in x0_oc {
        let n = x.rotation * Vector3::z();
        if n.y.hypot(n.z) < 1e-9 {
            return true;
        }
        angles.push(n.z.atan2(n.y));
    }
    angles.sort_by(f64::total_cmp);
    let mut gap: f64 = angles[0] + 2.0 * std::f64::consts::PI - angles[angles.len() - 1];
    for w in angles.windows(2) {
        gap = gap.max(w[1] - w[0]);
    }
    gap > std::f64::consts::PI + 1e-9
}

/// An FE rod on a contact layout: the compliances the analysis uses, computed once.
#[derive(Debug, Clone)]
pub struct FeContacts {
    /// The rod.
    pub rod: FeRod,
    /// Displacement of contact point i per unit force at contact j, 3n x 3n, O
    /// components (m/N).
    pub c_o: DMatrix<f64>,
    /// Rotation vector of contact i's section per unit force at contact j, 3n x 3n, O
    /// components (rad/N).
    pub t_o: DMatrix<f64>,
}

impl FeContacts {
    /// The rod `rod` on contacts `x0_oc` (undeformed frames in O, z = inward normal),
    /// its mesh refined with a node at every contact section
    /// ([`FeRod::with_nodes_at`]), so that the compliances are beam theory's.
    /// Errors: fewer than two contacts, a contact off the rod's length or surface, a
    /// normal that is not the surface's inward normal, contacts that all push to one
    /// side, compliances that overflow.
    pub fn new(rod: FeRod, x0_oc: &[Isometry3<f64>]) -> Result<Self, FeRodError> {
        if x0_oc.len() < 2 {
            return Err(FeRodError::ContactCount { got: x0_oc.len() });
        }
        let half = 0.5 * rod.length;
        for (i, x0) in x0_oc.iter().enumerate() {
            let p = x0.translation.vector;
            if !p.iter().all(|v| v.is_finite()) {
                return Err(FeRodError::OffRod {
                    contact: i,
                    x: p.x,
                    half_length: half,
                });
            }
            if p.x.abs() > half * (1.0 + 1e-12) {
                return Err(FeRodError::OffRod {
                    contact: i,
                    x: p.x,
                    half_length: half,
                });
            }
            if let Some(e) = rod.shape.surface_problem(i, x0) {
                return Err(e);
            }
        }
        if one_sided(x0_oc) {
            return Err(FeRodError::OneSided);
        }
        let points: Vec<Vector3<f64>> = x0_oc.iter().map(|x| x.translation.vector).collect();
        let xs: Vec<f64> = points.iter().map(|p| p.x).collect();
        let rod = rod.with_nodes_at(&xs)?;
        let (c_o, t_o) = rod.point_compliance(&points);
        if c_o.iter().chain(t_o.iter()).any(|v| !v.is_finite()) {
            return Err(FeRodError::Overflow);
        }
        Ok(FeContacts { rod, c_o, t_o })
    }

    /// C_obj in the undeformed contact frames: block (i, j) = R0_OCi^T C_O,ij R0_OCj
    /// (m/N).
    pub fn c_obj(&self, x0_oc: &[Isometry3<f64>]) -> DMatrix<f64> {
        let n = x0_oc.len();
        let mut c = DMatrix::zeros(3 * n, 3 * n);
        for i in 0..n {
            let ri = x0_oc[i].rotation.to_rotation_matrix();
            for j in 0..n {
                let rj = x0_oc[j].rotation.to_rotation_matrix();
                let b = ri.matrix().transpose()
                    * self.c_o.fixed_view::<3, 3>(3 * i, 3 * j)
                    * rj.matrix();
                c.view_mut((3 * i, 3 * j), (3, 3)).copy_from(&b);
            }
        }
        (&c + c.transpose()) * 0.5
    }

    /// Deformed contact frames X_OC (into `out`) under contact forces `f_o` (N, in O):
    /// the point moves by sum_j C_O,ij F_j, the frame turns with its section by the
    /// rotation vector sum_j T_ij F_j. No allocation.
    pub fn deformed_frames(
        &self,
        x0_oc: &[Isometry3<f64>],
        f_o: &[Vector3<f64>],
        out: &mut [Isometry3<f64>],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            let (mut d, mut th) = (Vector3::zeros(), Vector3::zeros());
            for (j, f) in f_o.iter().enumerate() {
                d += self.c_o.fixed_view::<3, 3>(3 * i, 3 * j) * f;
                th += self.t_o.fixed_view::<3, 3>(3 * i, 3 * j) * f;
            }
            let x0 = &x0_oc[i];
            let r = nalgebra::UnitQuaternion::from_scaled_axis(th) * x0.rotation;
            *o = Isometry3::from_parts((x0.translation.vector + d).into(), r);
        }
    }

    /// Change of the contact points (m, in O) for a change `df_o` of the contact forces
    /// (N, in O): linear, so exact.
    pub fn points_jvp(&self, df_o: &[Vector3<f64>], out: &mut [Vector3<f64>]) {
        for (i, o) in out.iter_mut().enumerate() {
            let mut d = Vector3::zeros();
            for (j, f) in df_o.iter().enumerate() {
                d += self.c_o.fixed_view::<3, 3>(3 * i, 3 * j) * f;
            }
            *o = d;
        }
    }

    /// Stored energy 1/2 sum_ij F_i^T C_O,ij F_j (J) for contact forces in O (N).
    pub fn energy_o(&self, f_o: &[Vector3<f64>]) -> f64 {
        let f = DVector::from_iterator(3 * f_o.len(), f_o.iter().flat_map(|v| v.iter().copied()));
        0.5 * f.dot(&(&self.c_o * &f))
    }
}

/// Poisson's ratio used when a scenario gives none (isotropic metals are 0.27 to 0.34;
/// it sets G = E / (2 (1 + nu)), which only the torsion stiffness uses).
pub const POISSON_DEFAULT: f64 = 0.3;

/// An FE rod as a scenario describes it, before its Young modulus (one per table
/// column) is chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct RodSpec {
    /// Length (m).
    pub length: f64,
    /// Section.
    pub shape: SectionShape,
    /// Poisson's ratio (G = E / (2 (1 + nu))).
    pub poisson_ratio: f64,
    /// Element count.
    pub elements: usize,
    /// Allowable stress (Pa) for every Young modulus; `None`: see `material_stress`.
    pub allowable_stress: Option<f64>,
    /// (Young modulus, allowable stress) of named materials (Pa, Pa), used when
    /// `allowable_stress` is `None`; a modulus not listed has no stress limit.
    pub material_stress: Vec<(f64, f64)>,
}

impl RodSpec {
    /// The rod of Young modulus `young_modulus` (Pa).
    pub fn rod(&self, young_modulus: f64) -> Result<FeRod, FeRodError> {
        let mat = RodMaterial::from_poisson(young_modulus, self.poisson_ratio)?;
        let rod = FeRod::new(self.length, self.shape, mat, self.elements)?;
        let named = self
            .material_stress
            .iter()
            .find(|(e, _)| *e == young_modulus)
            .map(|(_, s)| *s);
        match self.allowable_stress.or(named) {
            Some(s) => rod.with_allowable_stress(s),
            None => Ok(rod),
        }
    }

    /// The object model of the rod of Young modulus `young_modulus` (Pa) on `x0_oc`.
    pub fn object(
        &self,
        x0_oc: Vec<Isometry3<f64>>,
        young_modulus: f64,
    ) -> Result<super::ObjectModel, crate::error::ObjectError> {
        super::ObjectModel::fe(x0_oc, self.rod(young_modulus)?)
    }
}

/// Named materials' allowable stresses (Pa): a documented strength over a safety
/// factor of 1.5 (docs/model.md section 11.2, "Stress"):
///
/// - wood: modulus of rupture 100 MPa, clear hardwood at 12 % moisture (US Forest
///   Products Laboratory, Wood Handbook FPL-GTR-190, 2010, table 5-3a: e.g. sugar maple
///   109 MPa, white oak 105 MPa, northern red oak 99 MPa);
/// - aluminium: 0.2 % yield strength 276 MPa of 6061-T6 (ASM Handbook vol. 2; Aluminum
///   Association, Aluminum Standards and Data);
/// - steel: yield strength 235 MPa of structural steel S235 (EN 10025-2).
pub const MATERIAL_ALLOWABLE_STRESS: [(&str, f64); 3] = [
    ("wood", 100.0e6 / 1.5),
    ("aluminium", 276.0e6 / 1.5),
    ("steel", 235.0e6 / 1.5),
];

/// The safety factor behind [`MATERIAL_ALLOWABLE_STRESS`].
pub const SAFETY_FACTOR: f64 = 1.5;

/// Allowable stress of a named material (Pa); `aluminum` is accepted for `aluminium`.
pub fn material_allowable_stress(name: &str) -> Option<f64> {
    let key = if name == "aluminum" {
        "aluminium"
    } else {
        name
    };
    MATERIAL_ALLOWABLE_STRESS
        .iter()
        .find(|(n, _)| *n == key)
        .map(|(_, s)| *s)
}

/// Where the largest stress acts: the section of a contact, or the section at O.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StressSite {
    /// The largest bending plus axial stress (Pa).
    pub stress: f64,
    /// Axial position of the section (m, in O).
    pub x: f64,
    /// The contact whose section it is, `None` for the section at O.
    pub contact: Option<usize>,
}

impl FeContacts {
    /// Largest normal stress |N| / A + bending stress in the rod (Pa) and its section,
    /// for contact forces `f_c` (N, 3n, components in the frames `frames`, in O) applied
    /// at the undeformed contact points (small strains). No allocation.
    ///
    /// The hold at O is statically determinate, so the internal forces at a section x
    /// (on one side of O) are the resultant of the contact loads beyond it, as in the FE
    /// solution (tests/fe_rod.rs compares them with the element end forces K_e u_e).
    /// Between loads N is constant and the moments are linear in x, so the stress,
    /// convex along an element, is largest at a loaded section: a contact's or O's.
    /// Bending stress: |M| c / I for a round section (I_y = I_z), |M_y| c_z / I_y +
    /// |M_z| c_y / I_z otherwise (the corner of a rectangle; an upper bound for a
    /// general section).
    pub fn max_stress(
        &self,
        x0_oc: &[Isometry3<f64>],
        frames: &[Isometry3<f64>],
        f_c: &[f64],
    ) -> StressSite {
        let mut best = StressSite {
            stress: 0.0,
            x: 0.0,
            contact: None,
        };
        for k in 0..Self::sections(x0_oc.len()) {
            let (stress, x, contact) = self.stress_at(k, x0_oc, frames, f_c);
            if stress > best.stress {
                best = StressSite { stress, x, contact };
            }
        }
        best
    }

    /// Number of sections whose stress [`FeContacts::stress_at`] evaluates for `n`
    /// contacts: each contact's, and O's from either side.
    pub fn sections(n: usize) -> usize {
        n + 2
    }

    /// Stress (Pa) at section `k` (< [`FeContacts::sections`]), its axial position (m)
    /// and contact (`None` for O's): the internal forces at the section on its O side,
    /// from the contact loads at it and beyond (see [`FeContacts::max_stress`]). A
    /// contact at O has no section of its own (its load goes into the hold): 0. No
    /// allocation.
    pub fn stress_at(
        &self,
        k: usize,
        x0_oc: &[Isometry3<f64>],
        frames: &[Isometry3<f64>],
        f_c: &[f64],
    ) -> (f64, f64, Option<usize>) {
        let n = x0_oc.len();
        let (s, side, contact) = match k {
            k if k < n => {
                let x = x0_oc[k].translation.vector.x;
                (x, x.signum(), Some(k))
            }
            k if k == n => (0.0, 1.0, None),
            _ => (0.0, -1.0, None),
        };
        if contact.is_some() && s == 0.0 {
            return (0.0, s, contact);
        }
        let (mut nf, mut m) = (Vector3::zeros(), Vector3::zeros());
        for j in 0..n {
            let p = x0_oc[j].translation.vector;
            if p.x * side > 0.0 && p.x * side >= s * side {
                let f =
                    frames[j].rotation * Vector3::new(f_c[3 * j], f_c[3 * j + 1], f_c[3 * j + 2]);
                nf += f;
                m += (p - Vector3::new(s, 0.0, 0.0)).cross(&f);
            }
        }
        (self.section_stress(nf.x, m.y, m.z), s, contact)
    }

    /// |N| / A plus the bending stress of moments `m_y`, `m_z` (N m) (Pa).
    pub fn section_stress(&self, n: f64, m_y: f64, m_z: f64) -> f64 {
        let s = &self.rod.section;
        let round = matches!(
            self.rod.shape,
            SectionShape::Circle { .. } | SectionShape::Tube { .. }
        );
        let bending = if round {
            m_y.hypot(m_z) * s.c_y / s.i_z
        } else {
            m_y.abs() * s.c_z / s.i_y + m_z.abs() * s.c_y / s.i_z
        };
        n.abs() / s.area + bending
    }

    /// The resultant (force; moment about the axis point of node `node`, N and N m, in
    /// O) of the loads at node `node` and beyond it (away from O), from the FE solution
    /// `u`: the end forces K_e u_e of the element on the node's O side, at its outer end
    /// (a cross-check of the statics of [`FeContacts::max_stress`]). `node` must not be
    /// the hold.
    pub fn element_end_forces(&self, u: &[Vector6<f64>], node: usize) -> Vector6<f64> {
        let rod = &self.rod;
        let right = node > rod.hold;
        let e = if right { node - 1 } else { node };
        let mut ue = SMatrix::<f64, 12, 1>::zeros();
        ue.fixed_view_mut::<6, 1>(0, 0).copy_from(&u[e]);
        ue.fixed_view_mut::<6, 1>(6, 0).copy_from(&u[e + 1]);
        let f = rod.k_el[e] * ue;
        f.fixed_rows::<6>(if right { 6 } else { 0 }).into_owned()
    }
}
