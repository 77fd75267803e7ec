//! The crate's one error type.
//!
//! Every fallible public function returns [`Result<T>`]; each variant names the
//! offending item (a field, a vertex, a triangle, an edge, a line) so that a user can
//! find and fix it without a debugger.

/// Shorthand for `std::result::Result<T, incise::Error>`.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in incise, each variant naming what was wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A configuration or input field has a value outside its valid range.
    #[error("{field}: {reason}")]
    InvalidField {
        /// Dotted path of the field, e.g. `material.poisson` or `grid.nx`.
        field: String,
        /// What is wrong with it, including the offending value.
        reason: String,
    },
    /// A field that parses but whose feature has not landed in this version.
    #[error("{field}: not supported yet ({reason})")]
    NotSupported {
        /// Dotted path of the field.
        field: String,
        /// Which capability is missing.
        reason: String,
    },
    /// A vertex has a coordinate that is NaN or infinite.
    #[error("vertex {vertex}: coordinate {axis} is not finite ({value})")]
    NonFiniteCoordinate {
        /// Index of the vertex.
        vertex: usize,
        /// Axis name (`x`, `y`, `z`, `u`, `v`).
        axis: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A triangle refers to a vertex index that does not exist.
    #[error("triangle {triangle}: vertex index {index} is out of range ({count} vertices)")]
    VertexIndexOutOfRange {
        /// Index of the triangle.
        triangle: usize,
        /// The offending vertex index.
        index: u64,
        /// Number of vertices in the mesh.
        count: usize,
    },
    /// A triangle uses the same vertex twice.
    #[error("triangle {triangle}: vertex {vertex} appears twice")]
    RepeatedVertex {
        /// Index of the triangle.
        triangle: usize,
        /// The repeated vertex.
        vertex: u32,
    },
    /// A triangle has (numerically) zero area.
    #[error("triangle {triangle}: zero area (vertices {vertices:?})")]
    ZeroAreaTriangle {
        /// Index of the triangle.
        triangle: usize,
        /// Its three vertices.
        vertices: [u32; 3],
    },
    /// An edge is shared by more than two triangles (non-manifold input).
    #[error("edge ({a}, {b}): shared by more than two triangles (at least {triangles:?})")]
    NonManifoldEdge {
        /// First vertex of the edge.
        a: u32,
        /// Second vertex of the edge.
        b: u32,
        /// Three of the triangles sharing it.
        triangles: [usize; 3],
    },
    /// Two triangles sharing an edge traverse it in the same direction.
    #[error("edge ({a}, {b}): triangles {first} and {second} have inconsistent orientation")]
    InconsistentOrientation {
        /// First vertex of the edge.
        a: u32,
        /// Second vertex of the edge.
        b: u32,
        /// One triangle.
        first: usize,
        /// The other triangle.
        second: usize,
    },
    /// An id passed to a mesh operation does not exist.
    #[error("{kind} {id}: no such {kind} (the mesh has {count})")]
    NoSuchItem {
        /// `vertex`, `edge` or `triangle`.
        kind: &'static str,
        /// The id passed.
        id: u32,
        /// How many the mesh has.
        count: usize,
    },
    /// A mesh edit was refused because it would break the mesh; nothing was changed.
    #[error("{item}: edit refused: {reason}")]
    InvalidEdit {
        /// The item the edit concerned, e.g. `triangle 12` or `vertex 7`.
        item: String,
        /// Why it was refused.
        reason: String,
    },
    /// The mesh fails the conformity check; the defect names the element.
    #[error("mesh is not conformal: {0}")]
    NotConformal(Defect),
    /// A Wavefront OBJ file could not be read.
    #[error("OBJ line {line}: {reason}")]
    Obj {
        /// 1-based line number.
        line: usize,
        /// What is wrong on that line.
        reason: String,
    },
    /// A computation could not be carried out on valid input: a matrix that is not
    /// positive definite, memory that a factorisation needs, an iteration that did not
    /// converge, a result that is not finite.
    #[error("{item}: {reason}")]
    Numerical {
        /// What failed (a system, a matrix, a step's field).
        item: String,
        /// Why.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

impl Error {
    /// An [`Error::InvalidField`] from a field path and a reason.
    pub fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidField {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// An [`Error::InvalidField`] for a reservation of `count` more `what` that cannot be
    /// had (a count too large to address, or no memory for it).
    pub(crate) fn cannot_reserve(what: &str, count: usize) -> Self {
        Error::field(what, format!("cannot reserve room for {count} more"))
    }

    /// An [`Error::Numerical`] from the item and a reason.
    pub(crate) fn numerical(item: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Numerical {
            item: item.into(),
            reason: reason.into(),
        }
    }

    /// An [`Error::InvalidEdit`] from the item and a reason.
    pub(crate) fn edit(item: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidEdit {
            item: item.into(),
            reason: reason.into(),
        }
    }

    /// Prefix the field path of an [`Error::InvalidField`], [`Error::NotSupported`] or
    /// [`Error::Numerical`] with `prefix.` so nested validation can name the full path.
    pub fn within(self, prefix: &str) -> Self {
        match self {
            Error::InvalidField { field, reason } => Error::InvalidField {
                field: format!("{prefix}.{field}"),
                reason,
            },
            Error::NotSupported { field, reason } => Error::NotSupported {
                field: format!("{prefix}.{field}"),
                reason,
            },
            Error::Numerical { item, reason } => Error::Numerical {
                item: format!("{prefix}.{item}"),
                reason,
            },
            other => other,
        }
    }
}

/// The first defect the conformity check finds, naming the element that fails.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Defect {
    /// A triangle repeats a vertex, refers to a missing one, or has zero area.
    #[error("triangle {triangle} is degenerate")]
    DegenerateTriangle {
        /// The triangle.
        triangle: u32,
    },
    /// A triangle is flat: its smallest height is under a trillionth of its longest edge
    /// (the threshold below which [`crate::Mesh::from_indexed`] refuses a triangle).
    #[error("triangle {triangle} is flat: its height is under 1e-12 of its longest edge")]
    FlatTriangle {
        /// The triangle.
        triangle: u32,
    },
    /// Two triangles use the same three vertices.
    #[error("triangles {first} and {second} are duplicates")]
    DuplicateTriangle {
        /// The first.
        first: u32,
        /// The second.
        second: u32,
    },
    /// An edge is shared by more than two triangles.
    #[error("edge ({a}, {b}) is shared by more than two triangles")]
    NonManifoldEdge {
        /// One end.
        a: u32,
        /// The other end.
        b: u32,
    },
    /// Two triangles sharing an edge traverse it in the same direction.
    #[error("triangles {first} and {second} traverse edge ({a}, {b}) in the same direction")]
    OrientationMismatch {
        /// One end.
        a: u32,
        /// The other end.
        b: u32,
        /// One triangle.
        first: u32,
        /// The other.
        second: u32,
    },
    /// A vertex lies inside an edge it is not an end of.
    #[error("vertex {vertex} hangs inside edge ({a}, {b})")]
    HangingNode {
        /// The hanging vertex.
        vertex: u32,
        /// One end of the edge.
        a: u32,
        /// The other end.
        b: u32,
    },
    /// No triangle uses this vertex.
    #[error("vertex {vertex} is used by no triangle")]
    IsolatedVertex {
        /// The vertex.
        vertex: u32,
    },
    /// The edge table disagrees with the triangles.
    #[error("edge table: {reason}")]
    EdgeTable {
        /// What disagrees.
        reason: String,
    },
    /// A vertex's star disagrees with the triangles.
    #[error("vertex {vertex}: its star disagrees with the triangles")]
    Star {
        /// The vertex.
        vertex: u32,
    },
}
