//! Errors and warnings about a robot description, each naming the file, the
//! joint and the field, what is wrong and what would be valid.

pub use projdyn_input::{one_line, shortened, Location};

/// A value rounded to 10 significant digits, so messages show `-0.04`, not `-0.04000000000000001`.
fn rounded(value: f64) -> f64 {
    format!("{value:.9e}").parse().unwrap_or(value)
}

/// What is wrong with a robot description.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file could not be read.
    #[error("{0}")]
    Io(String),
    /// YAML syntax, a wrong type, or an unknown, duplicated or missing field.
    #[error("{0}")]
    Yaml(String),
    /// An expression that does not parse.
    #[error("malformed expression `{}`: {reason}", shortened(text))]
    MalformedExpression {
        /// The expression as written.
        text: String,
        /// What the parser expected.
        reason: String,
    },
    /// An expression names a parameter that is not defined.
    #[error(
        "unknown parameter `{name}` in `{}` (defined: {defined})",
        shortened(text)
    )]
    UnknownParameter {
        /// The unknown name.
        name: String,
        /// The expression as written.
        text: String,
        /// The names that are defined, comma separated, with `pi`.
        defined: String,
    },
    /// Parameters that are defined in terms of each other.
    #[error("circular parameter definition: {cycle}")]
    CircularParameter {
        /// The cycle, as `a -> b -> a`.
        cycle: String,
    },
    /// Parameters defined through a chain longer than expressions allow.
    #[error(
        "parameters refer to each other more than 64 deep ({chain}); define them more directly"
    )]
    ParameterChain {
        /// The start and the end of the chain.
        chain: String,
    },
    /// A number that is NaN or infinite.
    #[error("is not finite ({value}); every number must be finite")]
    NonFinite {
        /// The value as evaluated.
        value: f64,
    },
    /// A robot without joints.
    #[error("has no joints; a robot needs at least one joint")]
    NoJoints,
    /// More joints than [`crate::chain::MAX_JOINTS`].
    #[error("has {count} joints; projdyn generates chains of at most {} joints (beyond that the generated code grows too large to compile and call at control rates)", crate::chain::MAX_JOINTS)]
    TooManyJoints {
        /// The joints given.
        count: usize,
    },
    /// Two joints with the same name.
    #[error("duplicate joint name `{name}` (also joint {first})")]
    DuplicateJoint {
        /// The repeated name.
        name: String,
        /// The 1-based index of its first use.
        first: usize,
    },
    /// A name that cannot be used as a Rust identifier.
    #[error("`{name}` is not a valid name: {reason}")]
    InvalidName {
        /// The name as written.
        name: String,
        /// Why it is not valid.
        reason: String,
    },
    /// A negative link mass.
    #[error("is negative ({mass} kg); a mass must be zero or positive")]
    NegativeMass {
        /// The mass as given.
        mass: f64,
    },
    /// An inertia matrix given in full that is not symmetric.
    #[error("is not symmetric (entry ({row}, {col}) = {} but ({col}, {row}) = {})", rounded(*upper), rounded(*lower))]
    AsymmetricInertia {
        /// 1-based row of the upper entry.
        row: usize,
        /// 1-based column of the upper entry.
        col: usize,
        /// The upper entry.
        upper: f64,
        /// The mirrored entry.
        lower: f64,
    },
    /// An inertia matrix with a negative eigenvalue.
    #[error("is not positive semi-definite (eigenvalue {})", rounded(*eigenvalue))]
    NotPositiveSemiDefinite {
        /// The most negative eigenvalue.
        eigenvalue: f64,
    },
    /// A link's inertia with a negative eigenvalue that is negligible where
    /// it ends up (a warning): merged into a moving body whose inertia is
    /// positive semi-definite to rounding, or fixed to the base.
    #[error("is not positive semi-definite (eigenvalue {}); accepted: {carrier}", rounded(*eigenvalue))]
    NegligibleIndefiniteInertia {
        /// The most negative eigenvalue of the link's own inertia.
        eigenvalue: f64,
        /// Where it went and why that is harmless.
        carrier: String,
    },
    /// Principal moments that break the triangle inequality (an error only when strict).
    #[error("breaks the triangle inequality: principal moments [{}, {}, {}], {} > {} (the sum of the other two)", rounded(moments[0]), rounded(moments[1]), rounded(moments[2]), rounded(*larger), rounded(*sum_of_others))]
    TriangleInequality {
        /// The principal moments, ascending.
        moments: [f64; 3],
        /// The moment that is too large.
        larger: f64,
        /// The sum of the other two.
        sum_of_others: f64,
    },
    /// A lower limit above the upper limit.
    #[error("is inverted (lower {lower} > upper {upper})")]
    InvertedLimits {
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
    /// A velocity or effort limit that is not positive.
    #[error("must be positive (got {value})")]
    NonPositiveLimit {
        /// The value as given.
        value: f64,
    },
    /// A gravity vector, tool row or other field with the wrong length.
    #[error("has {got} entries; expected {expected}")]
    WrongLength {
        /// Entries found.
        got: usize,
        /// Entries expected.
        expected: String,
    },
    /// Joint armature or a friction coefficient below zero.
    #[error("must be zero or positive (got {value})")]
    NegativeCoefficient {
        /// The value as given.
        value: f64,
    },
    /// A URDF file that is not well-formed XML.
    #[error("{0}")]
    Xml(String),
    /// An XML file whose root element is not `<robot>`.
    #[error("the root element is `<{found}>`; a URDF file has `<robot>`")]
    NotUrdf {
        /// The root element's name.
        found: String,
    },
    /// A URDF that still holds xacro macros.
    #[error("`xacro:{element}` is a xacro macro; expand the file first (`xacro robot.urdf.xacro > robot.urdf`)")]
    XacroNotExpanded {
        /// The macro element's name.
        element: String,
    },
    /// A required attribute is missing.
    #[error("missing attribute `{attribute}`")]
    MissingAttribute {
        /// The attribute's name.
        attribute: String,
    },
    /// A required child element is missing.
    #[error("missing element `<{element}>`")]
    MissingElement {
        /// The element's name.
        element: String,
    },
    /// Two links or two joints with the same name.
    #[error("{what} name `{name}` is used twice")]
    DuplicateName {
        /// `link` or `joint`.
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// An attribute that is not the expected count of numbers.
    #[error("`{text}` is not {expected} number(s) separated by spaces")]
    MalformedNumbers {
        /// The attribute as written.
        text: String,
        /// How many numbers it must hold.
        expected: usize,
    },
    /// A `floating` or `planar` joint.
    #[error("`{kind}` joints are not supported: projdyn models fixed-base chains of revolute, continuous, prismatic and fixed joints")]
    UnsupportedJoint {
        /// The joint type.
        kind: String,
    },
    /// A joint type URDF does not define.
    #[error("unknown joint type `{kind}`; expected revolute, continuous, prismatic or fixed")]
    UnknownJointType {
        /// The type as written.
        kind: String,
    },
    /// A joint that names a link the file does not define.
    #[error("no link is named `{name}`")]
    UnknownLink {
        /// The missing link.
        name: String,
    },
    /// A movable joint whose axis has no direction.
    #[error("the axis is zero; a movable joint needs a direction")]
    ZeroAxis,
    /// A chain's axis that is not a unit vector.
    #[error("has norm {norm}; a chain's joint axis is a unit vector")]
    NotUnit {
        /// Its norm.
        norm: f64,
    },
    /// A chain's rotation that is not one (R R^T off I, or a reflection).
    #[error("is not a rotation (R R^T is {deviation:.3e} off the identity, det {det:.6}); it must be orthonormal with determinant +1")]
    NotARotation {
        /// Largest entry of R R^T - I.
        deviation: f64,
        /// Its determinant.
        det: f64,
    },
    /// A joint whose diagonal entry of M is zero everywhere.
    #[error("the joint moves no mass and has no armature (its diagonal entry of M(q) is zero), so M is singular and M^-1 divides by zero; give its link (or one beyond it) a mass or inertia that the joint moves, or the joint an armature")]
    MovesNothing,
    /// A `mimic` joint on the chain's path.
    #[error("a mimic joint on the path to the tip is not supported; its variable would depend on another joint's")]
    MimicOnPath,
    /// A link that is the child of two joints.
    #[error("link `{link}` is already the child of joint `{first}`; a URDF is a tree")]
    SeveralParents {
        /// The link.
        link: String,
        /// The first joint that has it as its child.
        first: String,
    },
    /// A URDF without links.
    #[error("has no links")]
    NoLinks,
    /// Joints that form a cycle.
    #[error("link `{link}` cannot be reached from the root: the joints form a cycle")]
    Cycle {
        /// A link on the cycle.
        link: String,
    },
    /// More than one link without a parent joint.
    #[error("has several root links ({roots}); a URDF is one tree")]
    SeveralRoots {
        /// The roots, quoted, comma separated.
        roots: String,
    },
    /// A tip link the file does not define.
    #[error("tip link `{tip}` not found; the leaf links are {leaves}")]
    TipNotFound {
        /// The tip as given.
        tip: String,
        /// The leaf links, quoted, comma separated.
        leaves: String,
    },
    /// No tip given, and more than one leaf link to choose from.
    #[error("the URDF has several leaf links ({leaves}); name the tip (`tip:` in the robot file, `--tip LINK` on the command line)")]
    NoTip {
        /// The leaf links, quoted, comma separated.
        leaves: String,
    },
    /// An override naming a joint that is not on the chain.
    #[error("`{name}` is not a movable joint of the chain; the chain's joints are {joints}")]
    UnknownOverride {
        /// The name as given.
        name: String,
        /// The chain's joints, quoted, comma separated.
        joints: String,
    },
    /// An angle beyond a full turn: probably degrees.
    #[error("is {value} rad, more than a full turn; degrees? ({value} degrees is {} rad)", rounded(value.to_radians()))]
    LikelyDegrees {
        /// The angle as given.
        value: f64,
    },
    /// A length over 10 m: probably millimetres.
    #[error("is {value} m; millimetres? ({value} mm is {} m)", rounded(value / 1000.0))]
    LikelyMillimetres {
        /// The length as given.
        value: f64,
    },
    /// A link mass over 1000 kg: probably grams.
    #[error("is {mass} kg; grams? ({mass} g is {} kg)", rounded(mass / 1000.0))]
    LikelyGrams {
        /// The mass as given.
        mass: f64,
    },
    /// An angle near a multiple of pi/2 that is not one.
    #[error("is {value}, within 1e-4 of {quarter_turns} * pi/2 but not equal: write it with pi (e.g. `pi/2`) for exact zeros, which make the generated code cheaper")]
    NearQuarterTurn {
        /// The angle as given.
        value: f64,
        /// The multiple of pi/2 it is near.
        quarter_turns: i64,
    },
    /// Numbers whose products overflow f64 in the generated code.
    #[error("the robot's numbers overflow f64 arithmetic in `{function}` (a constant would be infinite); look for a length, mass or inertia of extreme size")]
    Overflow {
        /// The first generated function affected.
        function: &'static str,
    },
    /// A value beyond the range any robot has.
    #[error("is {value:e}; {what} must be within +-{limit:e} {unit}")]
    OutOfRange {
        /// The value as given.
        value: f64,
        /// What the field holds (`a length`).
        what: &'static str,
        /// The largest magnitude accepted.
        limit: f64,
        /// Its unit.
        unit: &'static str,
    },
}

/// A problem with a robot description, with where it is.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", one_line(&format!("{location}: {kind}")))]
pub struct Error {
    /// Where the problem is.
    pub location: Location,
    /// What the problem is.
    pub kind: ErrorKind,
}

/// Something suspicious that is allowed unless `strict` is set.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", one_line(&format!("{location}: {kind}")))]
pub struct Warning {
    /// Where the problem is.
    pub location: Location,
    /// What the problem is.
    pub kind: ErrorKind,
}

/// A robot file's problem as any tool reports one: its location (file,
/// line:col, joint, field) kept whole, the kind as its message.
impl From<Error> for projdyn_input::Error {
    fn from(e: Error) -> Self {
        projdyn_input::Error {
            location: e.location,
            kind: projdyn_input::ErrorKind::Invalid {
                message: e.kind.to_string(),
            },
        }
    }
}

impl From<Warning> for Error {
    fn from(warning: Warning) -> Self {
        Error {
            location: warning.location,
            kind: warning.kind,
        }
    }
}
