//! The edge count against the two-hash-map count it replaced, and its set-based fast
//! path against its sorted form, on random replacements (the tiling left out, so that
//! the edges alone decide).

use proptest::prelude::*;
use rustc_hash::{FxHashMap, FxHashSet};

use super::{Mesh, TriangleId, VertexId};

/// The count by hashing, the plain reference the fast check must agree with: directed
/// edges once, undirected at most twice, over the children and the untouched triangles
/// around their corners.
fn counts_by_hashing(mesh: &Mesh, replacements: &[(TriangleId, Vec<[VertexId; 3]>)]) -> bool {
    let replaced: FxHashSet<TriangleId> = replacements.iter().map(|(t, _)| *t).collect();
    let mut directed: FxHashMap<(VertexId, VertexId), usize> = FxHashMap::default();
    let mut undirected: FxHashMap<(VertexId, VertexId), usize> = FxHashMap::default();
    let mut seen_untouched = FxHashSet::default();
    let mut ok = true;
    let mut count = |a: VertexId, b: VertexId| {
        let d = directed.entry((a, b)).or_insert(0);
        *d += 1;
        let u = undirected.entry((a.min(b), a.max(b))).or_insert(0);
        *u += 1;
        ok &= *d <= 1 && *u <= 2;
    };
    for (_, children) in replacements {
        for child in children {
            for i in 0..3 {
                count(child[i], child[(i + 1) % 3]);
            }
            for &v in child {
                for &s in mesh.triangles_around(v) {
                    if replaced.contains(&s) || !seen_untouched.insert(s) {
                        continue;
                    }
                    let sv = mesh.tri(s).vertices;
                    for i in 0..3 {
                        count(sv[i], sv[(i + 1) % 3]);
                    }
                }
            }
        }
    }
    ok
}

/// A child: its parent's corners turned by `turn`, or three distinct vertices of the
/// sheet.
fn child(mesh: &Mesh, parent: TriangleId, spec: (bool, u8, [usize; 3])) -> Option<[VertexId; 3]> {
    let (own, turn, picks) = spec;
    if own {
        let v = mesh.tri(parent).vertices;
        let r = turn as usize % 3;
        return Some([v[r], v[(r + 1) % 3], v[(r + 2) % 3]]);
    }
    let n = mesh.vertex_count();
    let c = picks.map(|p| VertexId::from_index(p % n));
    (c[0] != c[1] && c[1] != c[2] && c[0] != c[2]).then_some(c)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn the_sorted_edge_count_agrees_with_hashing(
        n in 2usize..5,
        specs in prop::collection::vec(
            (any::<usize>(), prop::collection::vec((prop::bool::weighted(0.7), any::<u8>(), any::<[usize; 3]>()), 1..4)),
            1..5,
        ),
    ) {
        let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let mut replacements: Vec<(TriangleId, Vec<[VertexId; 3]>)> = Vec::new();
        for (t, children) in specs {
            let t = TriangleId::from_index(t % mesh.triangle_count());
            if replacements.iter().any(|(r, _)| *r == t) {
                continue;
            }
            let children: Vec<_> = children.into_iter().filter_map(|c| child(&mesh, t, c)).collect();
            if !children.is_empty() {
                replacements.push((t, children));
            }
        }
        let mut replaced: Vec<TriangleId> = replacements.iter().map(|(t, _)| *t).collect();
        replaced.sort_unstable();
        prop_assert_eq!(
            mesh.check_edge_counts(&replacements, &replaced).is_ok(),
            counts_by_hashing(&mesh, &replacements)
        );
        // The set-based fast path and the sorted form it falls back to agree.
        prop_assert_eq!(
            mesh.edge_counts_hold(&replacements, &replaced),
            mesh.edge_count_error(&replacements, &replaced).is_ok()
        );
    }
}
