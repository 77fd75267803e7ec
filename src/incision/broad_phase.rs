//! A uniform grid over the triangles' rest (x, y) bounding boxes: the broad phase of the
//! cut. It is the cutter's own state, held beside the mesh (`crate::cut::Cutter`): built
//! once, then updated from what each cut changed (the triangles whose rows changed and
//! the stars of the vertices that moved), so a cut costs what the triangles near its
//! path cost, not the mesh size. Each triangle's span of cells is kept, so an update
//! needs no box from before the edit.

use nalgebra::Point2;

use crate::mesh::{Mesh, TriangleId, VertexId};

/// Most cells along one axis; past this the cells grow instead.
const MAX_CELLS_PER_AXIS: usize = 2048;

/// Most cells per triangle (and at least `MIN_CELLS` cells): a compact sheet has about one
/// cell for ten triangles; a mesh whose box is mostly empty (two small patches far apart)
/// gets larger cells instead of millions of empty ones, each an inline list.
const MAX_CELLS_PER_TRIANGLE: usize = 1;
const MIN_CELLS: usize = 64;

/// The triangles listed in one cell, inline up to 32: a cell twice the mean edge of a
/// sheet of square grid cells overlaps the boxes of 18 to 32 of its triangles, so such a
/// sheet's cells never spill to the heap (other meshes' crowded cells do, as they must).
/// Inline, the lists sit in one flat table: a clone copies it instead of allocating a
/// list per cell, and a cut's first insert into a cell of a fresh clone (a list cloned to
/// its exact length) no longer reallocates it.
type Cell = smallvec::SmallVec<[TriangleId; 32]>;

/// The cells a triangle's box covers: first and last column, first and last row (each
/// below `MAX_CELLS_PER_AXIS`, so 16 bits hold it).
type Span = [u16; 4];

/// The grid: dense cells over the mesh's rest bounding box at build time. Points outside
/// it fall into the border cells, so it stays valid for any later vertex.
#[derive(Clone, Debug)]
pub(crate) struct BroadPhase {
    origin: Point2<f64>,
    /// The cells' edge: the length scale, or more where the budget of cells requires.
    cell: f64,
    /// The length scale cuts derive their tolerances from (see [`BroadPhase::build`]).
    scale: f64,
    dims: [usize; 2],
    cells: Vec<Cell>,
    /// The span of cells each triangle is listed in, by triangle id.
    spans: Vec<Span>,
}

impl BroadPhase {
    pub(crate) fn build(mesh: &Mesh) -> BroadPhase {
        let (mut lo, mut hi) = (
            Point2::new(f64::INFINITY, f64::INFINITY),
            Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in mesh.positions() {
            lo = lo.inf(&p.xy());
            hi = hi.sup(&p.xy());
        }
        // The length scale (and with it the cells) comes from the original elements' mean
        // area, which no cut or refinement changes: the grid, and the cut tolerances
        // derived from it, are the same whenever it is built (after a reload too), so cuts
        // are reproducible.
        let mean_origin_area = mesh.mean_origin_area().unwrap_or(1.0);
        // sqrt(2 A) is the leg of a right isosceles triangle of area A; the grid's mean
        // edge is 1.138 legs, so this is about twice the original mean edge length.
        let mean_edge = 1.138 * (2.0 * mean_origin_area).sqrt();
        let extent = (hi - lo).max().max(f64::MIN_POSITIVE);
        let mut scale = (2.0 * mean_edge).max(extent / MAX_CELLS_PER_AXIS as f64);
        if !(scale.is_finite() && scale > 0.0) {
            scale = extent.max(1.0);
        }
        // Which triangles share a cell changes no result (the cut tests the exact
        // geometry of every candidate), so the cells may be larger than the scale.
        let budget = (MAX_CELLS_PER_TRIANGLE * mesh.triangle_count()).max(MIN_CELLS) as f64;
        let cell = scale.max(((hi.x - lo.x) * (hi.y - lo.y) / budget).sqrt());
        let dims = [
            (((hi.x - lo.x) / cell).floor() as usize + 1).clamp(1, MAX_CELLS_PER_AXIS),
            (((hi.y - lo.y) / cell).floor() as usize + 1).clamp(1, MAX_CELLS_PER_AXIS),
        ];
        let mut grid = BroadPhase {
            origin: lo,
            cell,
            scale,
            dims,
            cells: vec![Cell::new(); dims[0] * dims[1]],
            spans: Vec::with_capacity(mesh.triangle_count()),
        };
        grid.add_appended(mesh);
        grid
    }

    fn cell_of(&self, p: Point2<f64>) -> [usize; 2] {
        // `as usize` rounds toward zero and takes negatives and NaN to 0: the floor,
        // clamped at 0, without a call of libm's floor (the x86-64 baseline has no
        // rounding instruction; the calls were a percent of a cut).
        let f = |v: f64, o: f64, n: usize| (((v - o) / self.cell) as usize).min(n - 1);
        [
            f(p.x, self.origin.x, self.dims[0]),
            f(p.y, self.origin.y, self.dims[1]),
        ]
    }

    /// The part of segment p-q inside the grid's box (grown by one cell), as parameters
    /// `[u0, u1]` of p + u (q - p); `None` when it misses the box.
    pub(crate) fn clip(&self, p: Point2<f64>, q: Point2<f64>) -> Option<(f64, f64)> {
        let lo = self.origin - nalgebra::Vector2::new(self.cell, self.cell);
        let hi = self.origin
            + nalgebra::Vector2::new(
                (self.dims[0] + 1) as f64 * self.cell,
                (self.dims[1] + 1) as f64 * self.cell,
            );
        let (mut u0, mut u1) = (0.0f64, 1.0f64);
        let d = q - p;
        for k in 0..2 {
            if d[k] == 0.0 {
                if p[k] < lo[k] || p[k] > hi[k] {
                    return None;
                }
                continue;
            }
            let (a, b) = ((lo[k] - p[k]) / d[k], (hi[k] - p[k]) / d[k]);
            u0 = u0.max(a.min(b));
            u1 = u1.min(a.max(b));
        }
        (u0 <= u1 && u0.is_finite() && u1.is_finite()).then_some((u0, u1))
    }

    /// The cells overlapping the box from `lo` to `hi`.
    pub(crate) fn cells_in(
        &self,
        lo: Point2<f64>,
        hi: Point2<f64>,
    ) -> impl Iterator<Item = usize> + '_ {
        let (a, b) = (self.cell_of(lo), self.cell_of(hi));
        (a[1]..=b[1]).flat_map(move |y| (a[0]..=b[0]).map(move |x| y * self.dims[0] + x))
    }

    /// The cells of triangle `t`'s box as it is in `mesh` now.
    fn span_of(&self, mesh: &Mesh, t: TriangleId) -> Span {
        let (lo, hi) = mesh.triangle_box(t);
        let (a, b) = (self.cell_of(lo), self.cell_of(hi));
        // Below `MAX_CELLS_PER_AXIS` by `cell_of`'s clamp.
        [a[0] as u16, b[0] as u16, a[1] as u16, b[1] as u16]
    }

    fn list(&mut self, t: TriangleId, [x0, x1, y0, y1]: Span) {
        for y in usize::from(y0)..=usize::from(y1) {
            for x in usize::from(x0)..=usize::from(x1) {
                self.cells[y * self.dims[0] + x].push(t);
            }
        }
    }

    fn unlist(&mut self, t: TriangleId, [x0, x1, y0, y1]: Span) {
        for y in usize::from(y0)..=usize::from(y1) {
            for x in usize::from(x0)..=usize::from(x1) {
                let list = &mut self.cells[y * self.dims[0] + x];
                if let Some(i) = list.iter().position(|&x| x == t) {
                    list.swap_remove(i);
                }
            }
        }
    }

    /// List the triangles appended to `mesh` since the grid last saw it.
    fn add_appended(&mut self, mesh: &Mesh) {
        for t in self.spans.len()..mesh.triangle_count() {
            let t = TriangleId::from_index(t);
            let span = self.span_of(mesh, t);
            self.list(t, span);
            self.spans.push(span);
        }
    }

    /// Bring the grid up to date after an edit of `mesh` that changed the rows or shapes
    /// of `triangles` (ids below the count the grid has seen) and appended any others.
    /// A triangle whose box covers the cells it did (most: a snap moves a vertex by a
    /// fraction of an edge, and the cells are twice an edge wide) costs a comparison.
    pub(crate) fn update(&mut self, mesh: &Mesh, triangles: impl IntoIterator<Item = TriangleId>) {
        for t in triangles {
            let Some(&old) = self.spans.get(t.index()) else {
                continue; // appended: listed below
            };
            let new = self.span_of(mesh, t);
            if new != old {
                self.unlist(t, old);
                self.list(t, new);
                self.spans[t.index()] = new;
            }
        }
        self.add_appended(mesh);
    }

    /// Follow vertex `v` of `mesh` moved from `from`: nothing to do when both lie in one
    /// cell, as a snap's fraction of an edge mostly does (the cells are twice an edge
    /// wide). Then no triangle of its star changes cells: a box's span is the cells of
    /// its corners' least and greatest coordinates, and the cell of a coordinate is
    /// monotone in it, so the cell of the least is the least of the cells, which the
    /// move keeps.
    pub(crate) fn follow_move(&mut self, mesh: &Mesh, v: VertexId, from: Point2<f64>) {
        let Some(to) = mesh.position(v) else { return };
        if self.cell_of(from) != self.cell_of(to.xy()) {
            self.update(mesh, mesh.triangles_around(v).iter().copied());
        }
    }

    /// Room for this many more triangles' spans, so a cut does not grow the table.
    pub(crate) fn reserve(&mut self, triangles: usize) -> crate::Result<()> {
        self.spans
            .try_reserve(triangles)
            .map_err(|_| crate::Error::cannot_reserve("triangles", triangles))
    }

    /// Whether the grid has listed every triangle of `mesh` (a grid is made for one mesh
    /// and kept in step with it; this guards against any other).
    pub(crate) fn covers(&self, mesh: &Mesh) -> bool {
        self.spans.len() == mesh.triangle_count()
    }

    /// The triangles listed in one cell.
    pub(crate) fn cell(&self, c: usize) -> &[TriangleId] {
        &self.cells[c]
    }

    /// The length scale of the mesh the cut derives its tolerances and its path boxes'
    /// size from: about twice the original elements' mean edge (from their areas, which no
    /// cut changes), and the cells' edge unless the mesh's box is mostly empty.
    pub(crate) fn length_scale(&self) -> f64 {
        self.scale
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;
    use proptest::prelude::*;

    use super::BroadPhase;
    use crate::curve::CutPath;
    use crate::cut::{CutOptions, Cutter};
    use crate::mesh::{Mesh, TriangleId};

    /// Every cell's triangles, sorted: the grid as a set, whatever order edits left.
    fn sorted_cells(grid: &BroadPhase) -> Vec<Vec<TriangleId>> {
        grid.cells
            .iter()
            .map(|c| {
                let mut c = c.to_vec();
                c.sort_unstable();
                c
            })
            .collect()
    }

    /// The same grid (origin, cells) filled afresh with every triangle of `mesh`.
    fn refilled(grid: &BroadPhase, mesh: &Mesh) -> BroadPhase {
        let mut fresh = BroadPhase {
            cells: vec![super::Cell::new(); grid.cells.len()],
            spans: Vec::new(),
            ..grid.clone()
        };
        fresh.add_appended(mesh);
        fresh
    }

    /// An n x n patch of the unit square, and the same with a second copy `offset` away
    /// along the diagonal.
    fn patch_alone_and_with_a_far_copy(n: usize, offset: f64) -> ((Mesh, Cutter), (Mesh, Cutter)) {
        let patch = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let mut positions: Vec<[f64; 3]> = Vec::new();
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        for shift in [0.0, offset] {
            let base = positions.len() as u32;
            positions.extend(
                patch
                    .positions()
                    .iter()
                    .map(|p| [p.x + shift, p.y + shift, p.z]),
            );
            for t in 0..patch.triangle_count() {
                let tri = patch.triangle(TriangleId::from_index(t)).unwrap();
                triangles.push(tri.vertices.map(|v| base + v.0));
            }
        }
        let (nv, nt) = (patch.vertex_count(), patch.triangle_count());
        let prepared = |mesh: Mesh| {
            let mut cutter = Cutter::new();
            cutter.prepare(&mesh);
            (mesh, cutter)
        };
        (
            prepared(Mesh::from_indexed(&positions[..nv], &triangles[..nt]).unwrap()),
            prepared(Mesh::from_indexed(&positions, &triangles).unwrap()),
        )
    }

    /// The crack edges' end points, as bits, sorted.
    fn crack_points(m: &Mesh) -> Vec<[u64; 2]> {
        let mut v: Vec<[u64; 2]> = (0..m.edge_count())
            .map(|e| m.edge(crate::mesh::EdgeId::from_index(e)).unwrap())
            .filter(|e| e.is_crack())
            .flat_map(|e| e.vertices)
            .map(|w| {
                let p = m.positions()[w.index()];
                [p.x.to_bits(), p.y.to_bits()]
            })
            .collect();
        v.sort_unstable();
        v
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// A patch with a far copy (20 to 500 units away, so the box stays within 2,048
        /// lengths of the scale): the cells' budget (one per
        /// triangle) makes the cells large instead of up to millions of the length
        /// scale's, the scale stays the patch's own (so the cuts' tolerances are a lone
        /// patch's), and a cut of the patch, a circle or a cubic, makes the same crack,
        /// bit for bit, as in the patch alone, or fails alike: which triangles share a
        /// cell changes no result.
        #[test]
        fn a_mostly_empty_box_gets_few_cells_and_the_same_cuts(
            // Dyadic vertices and a whole offset: the copy's coordinates and areas are
            // exact, so the mean element area, and with it the length scale, is the
            // patch's own to the bit.
            n in prop::sample::select(vec![3usize, 5, 9]),
            offset in 20u32..500,
            (x0, y0, x1, y1) in (0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0),
            bend in -0.5f64..0.5,
            circle in any::<bool>(),
        ) {
            let ((mut alone, mut alone_cutter), (mut both, mut both_cutter)) =
                patch_alone_and_with_a_far_copy(n, f64::from(offset));
            let grid = both_cutter.state_mut().built_grid().unwrap().clone();
            // The budget, doubled for the rounding up of each axis's count.
            let budget = both.triangle_count().max(super::MIN_CELLS);
            prop_assert!(grid.cells.len() <= 2 * budget, "{} cells", grid.cells.len());
            prop_assert_eq!(
                grid.length_scale(),
                alone_cutter.state_mut().built_grid().unwrap().length_scale()
            );
            let path = if circle {
                CutPath::circle(Point2::new(x0, y0), 0.05 + 0.4 * x1)
            } else {
                let (p, q) = (Point2::new(x0, y0), Point2::new(x1, y1));
                let side = (q - p).yx().component_mul(&nalgebra::Vector2::new(-1.0, 1.0)) * bend;
                CutPath::cubic(p, p + (q - p) / 3.0 + side, p + (q - p) * (2.0 / 3.0) - side, q)
            };
            let Ok(path) = path else { return Ok(()) };
            let options = CutOptions::default();
            match (
                both_cutter.cut(&mut both, &path, &options),
                alone_cutter.cut(&mut alone, &path, &options),
            ) {
                (Ok(a), Ok(b)) => {
                    prop_assert_eq!(a.crossed_triangles, b.crossed_triangles);
                    prop_assert_eq!(a.pieces, b.pieces + 1);
                    prop_assert_eq!(crack_points(&both), crack_points(&alone));
                }
                (Err(_), Err(_)) => {}
                (a, b) => prop_assert!(
                    false,
                    "one failed: {:?} / {:?}",
                    a.map(|r| r.pieces),
                    b.map(|r| r.pieces)
                ),
            }
        }
    }

    proptest! {
        /// The cutter keeps the broad phase exact without rebuilding it (a split keeps
        /// shapes, a replacement's first child and a snap often keep their cells): after
        /// cuts that snap, split, re-triangulate and refine (flips, bisections, smoothing),
        /// every cell lists exactly the triangles whose boxes overlap it.
        #[test]
        fn the_kept_broad_phase_equals_a_fresh_one(
            n in 3usize..16,
            cuts in prop::collection::vec(
                (0.05f64..0.95, 0.05f64..0.95, 0.05f64..0.95, 0.05f64..0.95, 0.0f64..1.0, 0.0f64..1.0),
                1..4,
            ),
        ) {
            let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
            let mut cutter = Cutter::new();
            cutter.prepare(&mesh);
            for (x0, y0, x1, y1, bend, kind) in cuts {
                let path = if kind < 0.3 {
                    CutPath::circle(Point2::new(x0, y0), 0.05 + 0.3 * bend)
                } else {
                    let (p, q) = (Point2::new(x0, y0), Point2::new(x1, y1));
                    let side = (q - p).yx().component_mul(&nalgebra::Vector2::new(-1.0, 1.0)) * (bend - 0.5);
                    CutPath::cubic(p, p + (q - p) / 3.0 + side, p + (q - p) * (2.0 / 3.0) - side, q)
                };
                let Ok(path) = path else { continue };
                if cutter.cut(&mut mesh, &path, &CutOptions::default()).is_err() {
                    // A failed cut leaves the state to start afresh.
                    continue;
                }
                let grid = cutter.state_mut().built_grid().expect("kept").clone();
                prop_assert_eq!(sorted_cells(&grid), sorted_cells(&refilled(&grid, &mesh)));
                prop_assert_eq!(&grid.spans, &refilled(&grid, &mesh).spans);
            }
        }
    }
}
