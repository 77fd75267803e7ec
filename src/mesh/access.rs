//! Checked accessors: the public way to read one row by id. Each returns `None` for an id
//! out of range, so no id a caller passes can panic (the crate itself uses unchecked
//! versions on ids it made).

use nalgebra::Point3;

use super::{Edge, EdgeId, Mesh, OriginId, Triangle, TriangleId, VertexId};

impl Mesh {
    /// Rest position of vertex `v`.
    pub fn position(&self, v: VertexId) -> Option<Point3<f64>> {
        self.positions.get(v.index()).copied()
    }

    /// Triangle `t`.
    pub fn triangle(&self, t: TriangleId) -> Option<&Triangle> {
        self.triangles.get(t.index())
    }

    /// Edge `e`.
    pub fn edge(&self, e: EdgeId) -> Option<&Edge> {
        self.edges.get(e.index())
    }

    /// Rest positions of triangle `t`'s corners.
    pub fn corners(&self, t: TriangleId) -> Option<[Point3<f64>; 3]> {
        self.triangle(t).map(|_| self.corners_of(t))
    }

    /// Rest area of triangle `t`.
    pub fn area(&self, t: TriangleId) -> Option<f64> {
        self.triangle(t).map(|_| self.area_of(t))
    }

    /// Aspect ratio l_max / l_min of triangle `t` (thesis 3.10).
    pub fn aspect_ratio(&self, t: TriangleId) -> Option<f64> {
        self.triangle(t).map(|_| self.aspect_ratio_of(t))
    }

    /// Area of `t` over the area of the original element it descends from.
    pub fn area_ratio(&self, t: TriangleId) -> Option<f64> {
        self.triangle(t).map(|_| self.area_ratio_of(t))
    }

    /// Smallest interior angle of `t`, in degrees.
    pub fn min_angle_deg(&self, t: TriangleId) -> Option<f64> {
        self.triangle(t).map(|_| self.min_angle_of(t))
    }

    /// Lengths of the three edges of `t`, `[|v0 v1|, |v1 v2|, |v2 v0|]`.
    pub fn edge_lengths(&self, t: TriangleId) -> Option<[f64; 3]> {
        self.triangle(t).map(|_| self.edge_lengths_of(t))
    }

    /// Rest area of the original element `origin` (the denominator of the area ratio).
    pub fn origin_area(&self, origin: OriginId) -> Option<f64> {
        self.origin_areas.get(origin.index()).copied()
    }

    /// The rest length of the mesh's cracks: half the crack edges' total, as each crack
    /// edge has a twin on the crack's other side.
    ///
    /// ```
    /// use incise::{CutOptions, CutPath, Mesh};
    /// use nalgebra::Point2;
    ///
    /// let mut sheet = Mesh::grid(11, 11, 1.0, 1.0)?;
    /// let slit = CutPath::polyline(&[Point2::new(0.25, 0.52), Point2::new(0.75, 0.52)])?;
    /// sheet.cut(&slit, &CutOptions::default())?;
    /// assert!((sheet.crack_length() - 0.5).abs() < 1e-12);
    /// # Ok::<(), incise::Error>(())
    /// ```
    pub fn crack_length(&self) -> f64 {
        let length = |e: &super::Edge| {
            let [a, b] = e.vertices;
            (self.positions[b.index()] - self.positions[a.index()]).norm()
        };
        0.5 * self
            .edges
            .iter()
            .filter(|e| e.crack)
            .map(length)
            .sum::<f64>()
    }
}
