//! Typed errors of the library.
//!
//! Every error caused by what a user supplied (a file, a field in it, a command-line
//! argument) is an [`Error::Input`] or one of the more specific input variants, and
//! names where the bad value came from, the field and what is wrong. The CLI maps
//! [`Error::exit_code`] to the process exit code: 2 for bad input, 4 for an environment
//! that refused a write (stdout closed or full, a disk full), 1 for an internal failure.

use std::path::PathBuf;

/// Where an input came from: a file, or the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A file (scenario, task, hand description, URDF, plan result).
    File(PathBuf),
    /// A command-line argument.
    CommandLine,
    /// Input built in code by a library user (no file behind it).
    Api,
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Source::File(p) => write!(f, "{}", p.display()),
            Source::CommandLine => write!(f, "command line"),
            Source::Api => write!(f, "input"),
        }
    }
}

impl From<&std::path::Path> for Source {
    fn from(p: &std::path::Path) -> Self {
        Source::File(p.to_path_buf())
    }
}

/// Every failure of the library: bad input (naming its source and field), a typed
/// physical or numerical cause of an analysis that cannot proceed, an output or
/// environment failure, or a bug. Each variant carries what a message or a caller needs
/// (the contact, the finger, the amounts, in SI units).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{}: cannot read file: {message}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// What the operating system or the reader said.
        message: String,
    },

    /// A value in a file or on the command line is malformed or out of range.
    #[error("{origin}: {field}: {message}")]
    Input {
        /// Where the value came from.
        origin: Source,
        /// The field (`contact[2].kp`, `--steps`, ...).
        field: String,
        /// What is wrong with it.
        message: String,
    },

    /// Inverse kinematics could not place a pad centre on its target.
    #[error(
        "finger '{finger}': target ({:.6}, {:.6}, {:.6}) m is unreachable within the joint limits (residual {residual:.3e} m)",
        target[0], target[1], target[2]
    )]
    Unreachable {
        /// The finger's name.
        finger: String,
        /// Where the pad centre had to go, in W (m).
        target: [f64; 3],
        /// Distance left between the pad centre and the target (m).
        residual: f64,
    },

    /// Placement: inverse kinematics could not put one or more pads on their contacts
    /// within the joint limits. Every contact was tried; each one missed is listed.
    #[error("{}", misses_text(misses))]
    ContactsUnreachable {
        /// Each contact missed, in contact order.
        misses: Vec<Miss>,
    },

    /// Preload: a finger cannot follow the object as the squeeze deforms it (the pads'
    /// material points could not be kept on the deformed contacts).
    #[error(
        "cannot follow the object during the preload (lambda = {lambda:.3} N): {}",
        misses_text(misses)
    )]
    CannotFollow {
        /// The squeeze intensity at which following failed (N).
        lambda: f64,
        /// Each contact that could not be followed.
        misses: Vec<Miss>,
    },

    /// A finger can neither move nor comply along a direction at its contact: its
    /// joints do not move the pad's contact point along it (its pad Jacobian has rank
    /// 1 or 2 there: a planar or two-joint finger, or a singular posture) and its pad
    /// and structure are rigid along it, so the series compliance C (docs/model.md
    /// section 1) is singular and the contact force along it is undetermined.
    #[error(
        "finger '{finger}' (contact {contact}) can neither move nor comply along ({:.3}, {:.3}, {:.3}) in W ({} of the contact): its joints do not move the pad along it and its pad and structure are rigid along it (compliance {compliance:.3e} m/N against {largest:.3e} m/N along its most compliant direction); fix: give the finger a nonzero pad_compliance.{} or a structural_compliance (m/N) in the hand file, or a contact the finger's joints can move along",
        direction_w[0], direction_w[1], direction_w[2], rigid_axis_name(direction_c), rigid_axis_field(direction_c)
    )]
    RigidFinger {
        /// Contact index (in the grasp's contact order).
        contact: usize,
        /// The finger touching it.
        finger: String,
        /// The rigid direction, a unit vector in W.
        direction_w: [f64; 3],
        /// The same direction in the contact frame C (z: inward normal).
        direction_c: [f64; 3],
        /// The compliance along it (m/N): the smallest eigenvalue of the contact's
        /// 3 x 3 block of C.
        compliance: f64,
        /// The largest eigenvalue of that block (m/N).
        largest: f64,
    },

    /// An explicit squeeze pattern has a net wrench: it is not an internal force.
    #[error(
        "the squeeze pattern is not internal: it has a net wrench ({:.1} % of its size lies outside null(G))",
        100.0 * outside
    )]
    PatternNotInternal {
        /// |f - P_null f| / |f|: the share of the pattern outside null(G).
        outside: f64,
    },

    /// The squeeze pattern pulls (normal component <= 0) at a contact.
    #[error(
        "no squeezing grasp on these contacts: the squeeze pattern pulls at contact {contact} (finger '{finger}'), normal component {normal:.3e}"
    )]
    PatternPulls {
        /// Contact index (in the grasp's contact order).
        contact: usize,
        /// The finger touching it.
        finger: String,
        /// Normal component of the unit pattern (largest push 1).
        normal: f64,
    },

    /// The squeeze pattern leaves the friction cone at a contact.
    #[error(
        "no squeezing grasp on these contacts: the squeeze pattern leaves the friction cone at contact {contact} (finger '{finger}'): tangential {tangential:.3e} > mu {mu} x normal {normal:.3e}"
    )]
    PatternOutsideCone {
        /// Contact index (in the grasp's contact order).
        contact: usize,
        /// The finger touching it.
        finger: String,
        /// Tangential magnitude of the unit pattern at the contact.
        tangential: f64,
        /// Normal component of the unit pattern at the contact.
        normal: f64,
        /// The contact's friction coefficient.
        mu: f64,
    },

    /// The squeeze pattern (the default one: the inward normals projected onto null(G),
    /// or an explicit one after projection) pushes nowhere.
    #[error(
        "no squeezing grasp on these contacts: the squeeze pattern has no push (no positive normal component)"
    )]
    NoPush,

    /// The squeeze bends the object beyond what f64 represents, or so far that its
    /// deformed contacts admit no squeezing pattern.
    #[error(
        "the squeeze deforms the object without bound: at lambda = {lambda:e} N (preload increment {increment} of {steps}) {} (lower the squeeze, or stiffen the object)",
        if *frames_finite { "the deformed contacts admit no squeezing pattern" } else { "the contact frames are no longer finite" }
    )]
    SqueezeUnbounded {
        /// The squeeze intensity reached (N).
        lambda: f64,
        /// The preload increment at which it failed (1-based).
        increment: usize,
        /// The preload's number of increments.
        steps: usize,
        /// Whether the deformed frames were still finite.
        frames_finite: bool,
    },

    /// The preload's fixed point (frames carrying the forces that deform them) does not
    /// settle: the deformation is of the order of the grasp's own geometry.
    #[error(
        "the object deforms too much under the squeeze: its contact frames do not settle at lambda = {lambda:.3} N (the deformation changes the forces that cause it by as much as they are)"
    )]
    FramesUnsettled {
        /// The squeeze intensity (N).
        lambda: f64,
    },

    /// The preload alone stores more elastic energy in the object than E_max.
    #[error("the preload stores {energy:.6e} J in the object, above E_max = {e_max:.6e} J")]
    PreloadEnergy {
        /// Energy stored by the preload (J).
        energy: f64,
        /// The object's limit (J).
        e_max: f64,
    },

    /// The object model cannot be built from its data (a beam layout the model does not
    /// cover, a compliance that is not symmetric PSD, ...).
    #[error("{0}")]
    Object(#[from] ObjectError),

    /// The contact compliance C = C_obj + C_tip + J C_q J^T is not positive definite
    /// (its Cholesky factorisation fails at a pivot of this contact).
    #[error(
        "the contact compliance C = C_obj + C_tip + J C_q J^T is not positive definite: its factorisation fails at contact {contact}, direction {axis} (0, 1: tangents, 2: normal), (3: the moment about the normal of a soft contact), which has no compliance independent of the directions before it (a pad without compliance on a finger with fewer than 3 joints, or a zero, negative or non-finite entry)"
    )]
    ComplianceNotPositiveDefinite {
        /// Contact index at whose pivot the factorisation fails.
        contact: usize,
        /// 0, 1 (tangents x, y), 2 (normal z) of the contact frame, or 3 (a soft contact's
        /// moment about the normal).
        axis: usize,
    },

    /// The grasp stiffness K_O = G K G^T is not positive definite on range(G).
    #[error("the grasp stiffness K_O is not positive definite: unstable")]
    GraspStiffnessNotPositiveDefinite,

    /// The geometric stiffness of the load cancels the grasp stiffness (I - P Gamma T
    /// is singular).
    #[error("the geometric stiffness cancels the grasp stiffness: unstable")]
    GeometricStiffnessCancels,

    /// The continuation's step control cannot meet its tolerance.
    #[error(
        "the continuation stalls at alpha = {alpha:e} after {steps} steps: step control cannot meet step_tolerance (a grasp without squeeze or stiffness, or forces beyond the range of f64)"
    )]
    Stalled {
        /// The load factor reached (N for a unit force direction).
        alpha: f64,
        /// Steps taken.
        steps: usize,
    },

    /// The grasp matrix at the preloaded state has another rank than the preload found.
    #[error(
        "the grasp matrix at the preloaded state has rank {rank}, the preload found {preload_rank}"
    )]
    RankChanged {
        /// Rank of G at the preloaded state.
        rank: usize,
        /// Rank the preload found.
        preload_rank: usize,
    },

    /// An output file named on the command line (`--out`, `--csv`, `--plot`) cannot be
    /// written there: checked before any computation, so a bad path costs nothing.
    #[error("{option} {}: {message}", file.display())]
    Output {
        /// The command-line option that names the file.
        option: String,
        /// The file as given.
        file: PathBuf,
        /// Why it cannot be written.
        message: String,
    },

    /// The environment refused a write that the command line asked for: stdout closed
    /// (a pipe whose reader left) or full (`/dev/full`), a disk full while writing an
    /// output file. Not a bug and not bad input: exit code 4.
    #[error("{0}")]
    Environment(String),

    /// A computed quantity that would reach the output is not finite. The last line of
    /// defence behind input validation: the value is never printed, and the error names
    /// the output field and the input that produced it.
    #[error(
        "{input}: the result's {field} came out as {value}, not a finite number; it is not printed (the input leads to a degenerate computation)"
    )]
    NonFinite {
        /// The input file(s) of the run.
        input: String,
        /// Where in the output, e.g. `cells[0][1].alpha_max`.
        field: String,
        /// The value computed (NaN or an infinity).
        value: f64,
    },

    /// Placement: a link of the hand (not the pad link of a finger in contact)
    /// intersects the object at the placed configuration.
    #[error("link '{link}' of the hand intersects the object")]
    Collision {
        /// The URDF link.
        link: String,
    },

    /// A bug: something the library should never produce.
    #[error("internal error: {0}")]
    Internal(String),
}

/// One contact that inverse kinematics could not reach.
#[derive(Debug, Clone, PartialEq)]
pub struct Miss {
    /// Contact index (in the grasp's contact order).
    pub contact: usize,
    /// The finger touching it.
    pub finger: String,
    /// Where the pad point had to go, in W (m).
    pub target: [f64; 3],
    /// Distance left between the pad point and the target (m).
    pub residual: f64,
}

fn misses_text(misses: &[Miss]) -> String {
    let each: Vec<String> = misses
        .iter()
        .map(|m| {
            format!(
                "finger '{}' (contact {}): target ({:.6}, {:.6}, {:.6}) m, residual {:.3e} m",
                m.finger, m.contact, m.target[0], m.target[1], m.target[2], m.residual
            )
        })
        .collect();
    format!(
        "{} unreachable within the joint limits: {}",
        if misses.len() == 1 {
            "a contact is"
        } else {
            "contacts are"
        },
        each.join("; ")
    )
}

/// Why a beam's contact layout is not one the beam model covers (two supports on one
/// side, the load between them on the other).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// Not exactly three contacts.
    #[error(
        "the beam model needs exactly three contacts (two supports on one side, one load between them on the other), got {got}"
    )]
    ContactCount {
        /// The number of contacts given.
        got: usize,
    },
    /// A normal with a component along the beam axis.
    #[error("contact {contact}'s normal is not perpendicular to the beam axis (x of O)")]
    NormalAlongAxis {
        /// The contact.
        contact: usize,
    },
    /// Normals that are not +n, +n, -n.
    #[error(
        "the beam model covers two contacts on one side and one on the opposite side (normals +n, +n, -n); this layout is not that"
    )]
    NotTwoAgainstOne,
    /// The load contact outside the supports' span.
    #[error(
        "the load contact (x = {x_load} m) must lie strictly between the two supports (x = {} m and {} m)",
        x_supports[0], x_supports[1]
    )]
    LoadNotBetween {
        /// Axial position of the load contact in O (m).
        x_load: f64,
        /// Axial positions of the supports in O (m).
        x_supports: [f64; 2],
    },
}

/// Why a finite-element rod (src/object/fe_rod.rs, docs/model.md section 11.2)
/// cannot be built on its data and contact layout.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeRodError {
    /// A length or section size (m, m^2, m^4) is not a finite normal number > 0.
    #[error("rod {field} {} {problem}", crate::analysis::validate::show(*value))]
    Size {
        /// The quantity: length, diameter, inner_diameter, width, height, area, ...
        field: &'static str,
        /// Its value (SI).
        value: f64,
        /// What is wrong.
        problem: &'static str,
    },
    /// A tube's inner diameter is not below its outer diameter (m).
    #[error("tube inner diameter {inner} m must be below its outer diameter {outer} m")]
    TubeInner {
        /// Inner diameter (m).
        inner: f64,
        /// Outer diameter (m).
        outer: f64,
    },
    /// A modulus (Pa) is not a finite normal number > 0.
    #[error("rod {field} {} Pa {problem}", crate::analysis::validate::show(*value))]
    Modulus {
        /// young_modulus or shear_modulus.
        field: &'static str,
        /// Its value (Pa).
        value: f64,
        /// What is wrong.
        problem: &'static str,
    },
    /// Poisson's ratio outside (-1, 0.5).
    #[error("Poisson's ratio {value} must lie in (-1, 0.5)")]
    PoissonRatio {
        /// The value given.
        value: f64,
    },
    /// Element count outside the allowed range.
    #[error(
        "element count {got} must lie in [{}, {}]",
        crate::object::fe_rod::ELEMENTS_MIN,
        crate::object::fe_rod::ELEMENTS_MAX
    )]
    Elements {
        /// The count given.
        got: usize,
    },
    /// No element count up to the largest meets the target accuracy.
    #[error(
        "accuracy {accuracy:e} is not reached by {elements} elements (relative change of the compliance {reached:e} on doubling); ask for at least {reached:e}"
    )]
    AccuracyNotReached {
        /// The target (relative).
        accuracy: f64,
        /// The change reached at the largest count tried (relative).
        reached: f64,
        /// The largest count tried.
        elements: usize,
    },
    /// Fewer than two contacts: a rod cannot be squeezed by one.
    #[error("a rod needs at least two contacts, got {got}")]
    ContactCount {
        /// The number of contacts.
        got: usize,
    },
    /// A contact lies beyond the rod's ends.
    #[error("contact {contact} at x = {x} m is off the rod (|x| <= {half_length} m)")]
    OffRod {
        /// Contact index.
        contact: usize,
        /// Its axial position (m, in O).
        x: f64,
        /// Half the rod's length (m).
        half_length: f64,
    },
    /// A contact point is not on the section's surface.
    #[error(
        "contact {contact} is {distance} m from the rod's axis, not on its surface ({expected})"
    )]
    OffSurface {
        /// Contact index.
        contact: usize,
        /// Distance of the point from the axis (m).
        distance: f64,
        /// The surface it should lie on.
        expected: String,
    },
    /// A contact normal is not the surface's inward normal at the contact point.
    #[error("contact {contact}'s normal is not the rod surface's inward normal there")]
    NotInwardNormal {
        /// Contact index.
        contact: usize,
    },
    /// The contacts all push to one side of the axis: they cannot squeeze the rod.
    #[error(
        "the contacts all push the rod to one side (their normals lie in a half-plane across the axis): they cannot squeeze it and hold it still"
    )]
    OneSided,
    /// An allowable stress (Pa) that is not a finite normal number > 0.
    #[error("allowable stress {} Pa {problem}", crate::analysis::validate::show(*value))]
    AllowableStress {
        /// The value given (Pa).
        value: f64,
        /// What is wrong.
        problem: &'static str,
    },
    /// The stiffness cannot be factored (stiffnesses that underflow or overflow).
    #[error(
        "the rod's stiffness matrix cannot be factored: its stiffnesses leave the range of f64"
    )]
    Singular,
    /// The compliances are not finite (stiffness too small).
    #[error("the rod's compliances at the contacts are not finite: its stiffness is too small")]
    Overflow,
}

/// Why an object model cannot be built from its data.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObjectError {
    /// Rolling at the contacts (docs/model.md 11.4) cannot be used on this object.
    #[error("rolling at the contacts: {problem}")]
    Rolling {
        /// Why not.
        problem: String,
    },
    /// The beam model does not cover the contact layout.
    #[error("{0}")]
    Layout(#[from] LayoutError),
    /// A beam's Young modulus (Pa) is not finite, not > 0, or subnormal.
    #[error("Young modulus {} Pa {problem}", crate::analysis::validate::show(*value))]
    YoungModulus {
        /// The value given (Pa).
        value: f64,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A beam's second moment of area (m^4) is not finite, not > 0, or subnormal.
    #[error("second moment of area {} m^4 {problem}", crate::analysis::validate::show(*value))]
    SecondMoment {
        /// The value given (m^4).
        value: f64,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// E J_z is so small that the beam's compliances L^3 / (E J_z) overflow.
    #[error(
        "bending stiffness E J_z = {young_modulus:e} Pa x {j_z:e} m^4 is too small: the beam's compliances are not finite"
    )]
    BendingStiffness {
        /// E (Pa).
        young_modulus: f64,
        /// J_z (m^4).
        j_z: f64,
    },
    /// A compliance matrix of the wrong size for the contacts.
    #[error("compliance must be {expected} x {expected} for {} contacts, got {rows} x {cols}", expected / 3)]
    MatrixShape {
        /// 3 n for n contacts.
        expected: usize,
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
    },
    /// A compliance matrix with a NaN or an infinity.
    #[error("compliance has a non-finite entry")]
    MatrixNonFinite,
    /// A compliance matrix that is not symmetric.
    #[error("compliance is not symmetric (largest |C - C^T| {asymmetry:.3e} m/N)")]
    MatrixNotSymmetric {
        /// Largest |C - C^T| entry (m/N).
        asymmetry: f64,
    },
    /// A compliance matrix with a negative eigenvalue.
    #[error(
        "compliance is not positive semi-definite (smallest eigenvalue {min_eigenvalue:.3e} m/N)"
    )]
    MatrixNotPositiveSemiDefinite {
        /// Its smallest eigenvalue (m/N).
        min_eigenvalue: f64,
    },
    /// Contact stiffnesses given for another number of contacts.
    #[error("expected one stiffness per contact ({expected}), got {got}")]
    StiffnessCount {
        /// One per contact.
        expected: usize,
        /// Given.
        got: usize,
    },
    /// A rigid direction of a contact stiffness coupled to another.
    #[error("contact {contact}: a rigid (infinite) direction must have zero coupling terms")]
    RigidCoupling {
        /// The contact.
        contact: usize,
    },
    /// A contact stiffness entry that is negative, NaN, or infinite off the diagonal.
    #[error("contact {contact}: entry ({row}, {col}) = {value} is not allowed")]
    StiffnessEntry {
        /// The contact.
        contact: usize,
        /// Row in the contact frame (0, 1 tangents, 2 normal).
        row: usize,
        /// Column in the contact frame.
        col: usize,
        /// The entry (N/m).
        value: f64,
    },
    /// A contact stiffness that is not symmetric positive definite.
    #[error("contact {contact}: stiffness is not symmetric positive definite")]
    StiffnessNotPositiveDefinite {
        /// The contact.
        contact: usize,
    },
    /// A finite-element rod cannot be built (section, material, mesh or layout).
    #[error("{0}")]
    FeRod(#[from] FeRodError),
}

impl Error {
    /// Build an [`Error::Input`].
    pub fn input(
        source: impl Into<Source>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Error::Input {
            origin: source.into(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// Process exit code for this error: 2 for bad input (the user can fix it), 4 for
    /// the environment (stdout or a disk refused a write), 1 for an internal failure.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Internal(_) => 1,
            Error::Environment(_) => 4,
            _ => 2,
        }
    }
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// "normal", "tangential" or "oblique": how a rigid direction (unit, contact frame) lies.
fn rigid_axis_name(d: &[f64; 3]) -> &'static str {
    if d[2].abs() > 0.99 {
        "the normal"
    } else if d[2].abs() < 0.01 {
        "a tangent"
    } else {
        "oblique"
    }
}

/// The pad compliance field that would make a rigid direction (contact frame) compliant.
fn rigid_axis_field(d: &[f64; 3]) -> &'static str {
    if d[2].abs() > 0.99 {
        "normal"
    } else if d[2].abs() < 0.01 {
        "tangential"
    } else {
        "normal and .tangential"
    }
}
