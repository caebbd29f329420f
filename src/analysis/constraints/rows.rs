//! The cone programme's rows of a constraint family as plain data (docs/model.md
//! section 6): each family's file says which components of the contact forces enter,
//! with which coefficients and constants, in which cone; the programme
//! (`analysis::optimal::programme`) only turns them into affine rows over its
//! variables and stacks them.
//!
//! A family's rows are given in two levels, as the programme builds them: linear
//! [`Form`]s of the contact layout's components f (3 per point contact, 4 per soft one;
//! contact frames, N and N m), and [`Row`]s, each a constant plus a combination of the
//! family's forms. The two levels are kept (rather than one flattened combination of f
//! per row) so that the programme performs the same floating-point operations in the
//! same order as when each family's rows were written inline there, and clarabel gets
//! the same programme to the last bit.

/// A linear form of the layout's components f.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Form {
    /// coefficient times f_component (one component, scaled; the coefficient 1 is the
    /// component itself).
    Component(usize, f64),
    /// sum over (component, coefficient) of coefficient times f_component, in that order,
    /// added onto zero (the entries a family gives, zero coefficients left out by it).
    Sum(Vec<(usize, f64)>),
}

/// One row of a cone: its constant, then plus each (form, coefficient) term's
/// coefficient times the form, in order; the forms are indices into the family's
/// [`Family::forms`]. A row without a constant whose single term is (form, 1) is that
/// form itself.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Row {
    /// The constant (units of the row: N, N m, sqrt(J), or dimensionless); `None`: the
    /// row starts from zero.
    pub constant: Option<f64>,
    /// (index into the family's forms, coefficient), added in this order.
    pub terms: Vec<(usize, f64)>,
}

impl Row {
    /// The row that is form `k` itself.
    pub(crate) fn form(k: usize) -> Self {
        Row {
            constant: None,
            terms: vec![(k, 1.0)],
        }
    }

    /// The row c + sum of the terms.
    pub(crate) fn affine(c: f64, terms: Vec<(usize, f64)>) -> Self {
        Row {
            constant: Some(c),
            terms,
        }
    }
}

/// The cone a group of rows lies in (clarabel's standard form: the rows' values are
/// the slack).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Cone {
    /// Every row >= 0.
    Nonnegative,
    /// The first row >= the Euclidean norm of the others.
    SecondOrder,
}

/// A family's rows: its forms, and its groups of rows, each in one cone, in the order
/// the programme stacks them. An empty group adds no cone.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Family {
    /// The linear forms of the contact forces the rows combine.
    pub forms: Vec<Form>,
    /// (cone, rows) in order.
    pub groups: Vec<(Cone, Vec<Row>)>,
}
