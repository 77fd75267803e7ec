//! A uniform grid over the triangles' rest (x, y) bounding boxes: the broad phase of the
//! cut. It is built once, on first use, and then kept up to date by every edit (attach
//! and detach), so a cut costs what the triangles near its path cost, not the mesh size.

use nalgebra::Point2;

use super::{Mesh, TriangleId};

/// Most cells along one axis; past this the cells grow instead.
const MAX_CELLS_PER_AXIS: usize = 2048;

/// The grid: dense cells over the mesh's rest bounding box at build time. Points outside
/// it fall into the border cells, so it stays valid for any later vertex.
#[derive(Clone, Debug)]
pub(crate) struct TriangleGrid {
    origin: Point2<f64>,
    cell: f64,
    dims: [usize; 2],
    cells: Vec<Vec<TriangleId>>,
}

impl TriangleGrid {
    fn build(mesh: &Mesh) -> TriangleGrid {
        let (mut lo, mut hi) = (
            Point2::new(f64::INFINITY, f64::INFINITY),
            Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in &mesh.positions {
            lo = lo.inf(&p.xy());
            hi = hi.sup(&p.xy());
        }
        // The cell size comes from the original elements' mean area, which no cut or
        // refinement changes: the grid, and the cut tolerances derived from it, are the
        // same whenever it is built (after a reload too), so cuts are reproducible.
        let mean_origin_area = if mesh.origin_areas.is_empty() {
            1.0
        } else {
            mesh.origin_areas.iter().sum::<f64>() / mesh.origin_areas.len() as f64
        };
        // sqrt(2 A) is the leg of a right isosceles triangle of area A; the grid's mean
        // edge is 1.138 legs, so this is about twice the original mean edge length.
        let mean_edge = 1.138 * (2.0 * mean_origin_area).sqrt();
        let extent = (hi - lo).max().max(f64::MIN_POSITIVE);
        let mut cell = (2.0 * mean_edge).max(extent / MAX_CELLS_PER_AXIS as f64);
        if !(cell.is_finite() && cell > 0.0) {
            cell = extent.max(1.0);
        }
        let dims = [
            (((hi.x - lo.x) / cell).floor() as usize + 1).clamp(1, MAX_CELLS_PER_AXIS),
            (((hi.y - lo.y) / cell).floor() as usize + 1).clamp(1, MAX_CELLS_PER_AXIS),
        ];
        let mut grid = TriangleGrid {
            origin: lo,
            cell,
            dims,
            cells: vec![Vec::new(); dims[0] * dims[1]],
        };
        for t in 0..mesh.triangles.len() {
            let t = TriangleId::from_index(t);
            let (a, b) = mesh.triangle_box(t);
            grid.insert(t, a, b);
        }
        grid
    }

    fn cell_of(&self, p: Point2<f64>) -> [usize; 2] {
        let f = |v: f64, o: f64, n: usize| {
            let c = ((v - o) / self.cell).floor();
            if c.is_nan() || c < 0.0 {
                0
            } else {
                (c as usize).min(n - 1)
            }
        };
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

    /// The cells of the box from `lo` to `hi` as index ranges: row starts and the column
    /// span, so that editing cells needs no list of them (every attach and detach of an
    /// edit comes here, and collecting the cells allocated each time).
    fn cell_span(&self, lo: Point2<f64>, hi: Point2<f64>) -> ([usize; 2], [usize; 2]) {
        let (a, b) = (self.cell_of(lo), self.cell_of(hi));
        ([a[0], b[0]], [a[1], b[1]])
    }

    fn insert(&mut self, t: TriangleId, lo: Point2<f64>, hi: Point2<f64>) {
        let ([x0, x1], [y0, y1]) = self.cell_span(lo, hi);
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.cells[y * self.dims[0] + x].push(t);
            }
        }
    }

    fn remove(&mut self, t: TriangleId, lo: Point2<f64>, hi: Point2<f64>) {
        let ([x0, x1], [y0, y1]) = self.cell_span(lo, hi);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let list = &mut self.cells[y * self.dims[0] + x];
                if let Some(i) = list.iter().position(|&x| x == t) {
                    list.swap_remove(i);
                }
            }
        }
    }

    /// The triangles listed in one cell.
    pub(crate) fn cell(&self, c: usize) -> &[TriangleId] {
        &self.cells[c]
    }

    /// Cell size.
    pub(crate) fn cell_size(&self) -> f64 {
        self.cell
    }
}

impl Mesh {
    /// Rest (x, y) bounding box of a triangle.
    pub(crate) fn triangle_box(&self, t: TriangleId) -> (Point2<f64>, Point2<f64>) {
        let p = self.triangles[t.index()]
            .vertices
            .map(|v| self.positions[v.index()].xy());
        (p[0].inf(&p[1]).inf(&p[2]), p[0].sup(&p[1]).sup(&p[2]))
    }

    /// The broad-phase grid, built on first use.
    pub(crate) fn broad_phase(&mut self) -> &TriangleGrid {
        if self.grid.is_none() {
            self.grid = Some(Box::new(TriangleGrid::build(self)));
        }
        self.grid.as_deref().expect("just built")
    }

    pub(super) fn grid_insert(&mut self, t: TriangleId) {
        if self.grid.is_some() {
            let (a, b) = self.triangle_box(t);
            if let Some(g) = self.grid.as_deref_mut() {
                g.insert(t, a, b);
            }
        }
    }

    pub(super) fn grid_remove(&mut self, t: TriangleId) {
        if self.grid.is_some() {
            let (a, b) = self.triangle_box(t);
            if let Some(g) = self.grid.as_deref_mut() {
                g.remove(t, a, b);
            }
        }
    }
}
