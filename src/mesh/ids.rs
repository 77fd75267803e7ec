//! Typed ids: newtypes over `u32` so a vertex id can never be passed where an edge id
//! is meant, and tables stay dense `Vec`s indexed by them.

use serde::{Deserialize, Serialize};

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(
            Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
        )]
        #[serde(transparent)]
        pub struct $name(pub u32);

        impl $name {
            /// The id as an index into its table.
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// The id of table slot `index` (the caller keeps it below `u32::MAX`).
            #[allow(dead_code)]
            #[inline]
            pub(crate) fn from_index(index: usize) -> Self {
                debug_assert!(index < u32::MAX as usize);
                $name(index as u32)
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}", self.0)
            }
        }
    };
}

id_type!(
    /// Index of a vertex in the mesh's vertex table.
    VertexId
);
id_type!(
    /// Index of an edge in the mesh's edge table.
    EdgeId
);
id_type!(
    /// Index of a triangle in the mesh's triangle table.
    TriangleId
);
id_type!(
    /// Index of an original element: the triangle of the mesh as built, from which later
    /// triangles descend through cuts and refinement (for the area ratio).
    OriginId
);
