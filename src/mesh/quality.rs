//! Element quality: aspect ratio (3.10), area ratio against the original element, minimum
//! angle, and their statistics over a mesh.

use serde::{Deserialize, Serialize};

use nalgebra::Point3;

use super::{Mesh, TriangleId};

/// Summary statistics of one quality measure over all triangles.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Arithmetic mean.
    pub mean: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Largest value.
    pub max: f64,
    /// Smallest value.
    pub min: f64,
}

impl Stats {
    /// Statistics of `values`; all zero for an empty list. NaNs sort last.
    pub fn of(values: &[f64]) -> Stats {
        if values.is_empty() {
            return Stats {
                mean: 0.0,
                p95: 0.0,
                max: 0.0,
                min: 0.0,
            };
        }
        // A selection, not a sort: every cut's refinement report takes six of these.
        let mut values = values.to_vec();
        let rank = ((0.95 * values.len() as f64).ceil() as usize).clamp(1, values.len());
        let (_, &mut p95, _) = values.select_nth_unstable_by(rank - 1, f64::total_cmp);
        let min = values.iter().copied().min_by(f64::total_cmp).unwrap_or(p95);
        let max = values.iter().copied().max_by(f64::total_cmp).unwrap_or(p95);
        Stats {
            mean: values.iter().sum::<f64>() / values.len() as f64,
            p95,
            max,
            min,
        }
    }
}

/// Quality statistics of a whole mesh.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QualityReport {
    /// Aspect ratio l_max / l_min (3.10); 1.41 for the grid's isosceles right triangles.
    pub aspect_ratio: Stats,
    /// Area over the area of the original element each triangle descends from.
    pub area_ratio: Stats,
    /// Smallest interior angle of each triangle, in degrees.
    pub min_angle_deg: Stats,
    /// How many triangles are flat: a smallest height under a trillionth of the longest
    /// edge. The conformity check refuses a mesh with one, so this is 0 for every mesh
    /// the crate builds; it says so where a reader of the report would ask.
    #[serde(default)]
    pub flat_triangles: usize,
}

/// A triangle is flat when its doubled area is at most this fraction of its longest
/// edge squared (its smallest height under a trillionth of its longest edge): no FEM
/// element, no quality measure and no bisection can do anything with it. The same
/// threshold makes [`Mesh::from_indexed`] refuse a triangle, the conformity check flag
/// one, every edit refuse to make one, and [`QualityReport::flat_triangles`] count them.
pub(crate) const FLAT_TRIANGLE_TOLERANCE: f64 = 1e-12;

/// Whether a triangle with this doubled area and these corners is flat (see
/// [`FLAT_TRIANGLE_TOLERANCE`]). A NaN area is flat.
pub(crate) fn is_flat(doubled_area: f64, corners: &[Point3<f64>; 3]) -> bool {
    let longest = (0..3)
        .map(|i| (corners[(i + 1) % 3] - corners[i]).norm_squared())
        .fold(0.0, f64::max);
    !(doubled_area > FLAT_TRIANGLE_TOLERANCE * longest) || !doubled_area.is_finite()
}

impl Mesh {
    /// Whether the triangle with these corners, in this order, is flat in rest space.
    pub(crate) fn is_flat_corners(&self, corners: [Point3<f64>; 3]) -> bool {
        is_flat(2.0 * self.area_of_corners(corners), &corners)
    }

    /// Rest area of triangle `t`.
    pub(crate) fn area_of(&self, t: TriangleId) -> f64 {
        self.area_of_corners(self.corners_of(t))
    }

    /// Rest area of a triangle with these corners, in this order: the measure the
    /// conformity check calls zero, so an edit that makes a triangle asks it first (an
    /// exact orientation can be positive where this product underflows: fuzz).
    pub(crate) fn area_of_corners(&self, corners: [nalgebra::Point3<f64>; 3]) -> f64 {
        // Scaled before squaring: the normal of a sliver 1e-306 high has components below
        // 1e-154, whose squares underflow, and an unscaled norm would call it zero (fuzz).
        let n = self.normal_vector(corners);
        let scale = n.amax();
        if !(scale > 0.0 && scale.is_finite()) {
            return n.norm() / 2.0;
        }
        (n / scale).norm() * scale / 2.0
    }

    /// Aspect ratio l_max / l_min of triangle `t` (thesis 3.10).
    pub(crate) fn aspect_ratio_of(&self, t: TriangleId) -> f64 {
        aspect_ratio_of_corners(&self.corners_of(t))
    }

    /// Area of `t` over the area of the original element it descends from.
    pub(crate) fn area_ratio_of(&self, t: TriangleId) -> f64 {
        self.area_of(t) / self.origin_area_of(self.tri(t).origin)
    }

    /// Smallest interior angle of `t`, in degrees: the angle opposite its shortest edge
    /// (the law of sines), so one arctangent instead of three.
    pub(crate) fn min_angle_of(&self, t: TriangleId) -> f64 {
        min_angle_of_corners(&self.corners_of(t))
    }

    /// Lengths of the three edges of `t`, `[|v0 v1|, |v1 v2|, |v2 v0|]`.
    pub(crate) fn edge_lengths_of(&self, t: TriangleId) -> [f64; 3] {
        edge_lengths_of_corners(&self.corners_of(t))
    }

    /// Quality statistics over all triangles.
    pub fn quality(&self) -> QualityReport {
        let all: Vec<TriangleId> = (0..self.triangle_count())
            .map(TriangleId::from_index)
            .collect();
        self.quality_of(&all)
    }

    /// Quality statistics over the listed triangles (ids out of range are skipped).
    pub fn quality_of(&self, triangles: &[TriangleId]) -> QualityReport {
        let n = self.triangle_count();
        // Sized up front (a filtered iterator's collect grows by doubling): every cut's
        // refinement report takes two of these.
        let mut flat = 0;
        let (mut aspect, mut area, mut angle) = (
            Vec::with_capacity(triangles.len()),
            Vec::with_capacity(triangles.len()),
            Vec::with_capacity(triangles.len()),
        );
        for &t in triangles.iter().filter(|t| t.index() < n) {
            // The corners read once for all three measures (the same arithmetic as the
            // one-measure functions): on a large sheet the region's rows are scattered,
            // and three reads of each were a quarter of the refinement's time.
            let corners = self.corners_of(t);
            aspect.push(aspect_ratio_of_corners(&corners));
            let a = self.area_of_corners(corners);
            flat += usize::from(is_flat(2.0 * a, &corners));
            area.push(a / self.origin_area_of(self.tri(t).origin));
            angle.push(min_angle_of_corners(&corners));
        }
        QualityReport {
            aspect_ratio: Stats::of(&aspect),
            area_ratio: Stats::of(&area),
            min_angle_deg: Stats::of(&angle),
            flat_triangles: flat,
        }
    }
}

/// Lengths of a triangle's three edges, `[|p0 p1|, |p1 p2|, |p2 p0|]`.
fn edge_lengths_of_corners(p: &[Point3<f64>; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (p[(i + 1) % 3] - p[i]).norm())
}

/// Aspect ratio l_max / l_min of a triangle with these corners (thesis 3.10).
fn aspect_ratio_of_corners(p: &[Point3<f64>; 3]) -> f64 {
    let l = edge_lengths_of_corners(p);
    l.iter().copied().fold(0.0, f64::max) / l.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Smallest interior angle, in degrees, of a triangle with these corners.
fn min_angle_of_corners(p: &[Point3<f64>; 3]) -> f64 {
    let opposite = |i: usize| (p[(i + 2) % 3] - p[(i + 1) % 3]).norm_squared();
    let i = (0..3)
        .min_by(|&a, &b| opposite(a).total_cmp(&opposite(b)))
        .unwrap_or(0);
    let (u, w) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
    // atan2 of |u x w| and u.w is accurate for tiny and near-straight angles.
    u.cross(&w).norm().atan2(u.dot(&w)).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_triangles_are_isosceles_right() {
        let mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
        let q = mesh.quality();
        assert!((q.aspect_ratio.max - 2f64.sqrt()).abs() < 1e-12);
        assert!((q.aspect_ratio.min - 2f64.sqrt()).abs() < 1e-12);
        assert!((q.min_angle_deg.min - 45.0).abs() < 1e-12);
        assert!((q.area_ratio.mean - 1.0).abs() < 1e-15);
    }

    #[test]
    fn stats_percentile_is_nearest_rank() {
        let values: Vec<f64> = (1..=100).map(f64::from).collect();
        let s = Stats::of(&values);
        assert_eq!((s.min, s.p95, s.max, s.mean), (1.0, 95.0, 100.0, 50.5));
    }
}
