//! Cuts drawn on screen through a camera (docs/method.md §1, thesis Figs. 3.2-3.3 and 3.6.4):
//! the clicks make a cubic in normalised device coordinates; wherever it passes over the
//! projected *deformed* sheet, the point under it is found on every layer (a ray through
//! the pixel against each deformed triangle it crosses, so perspective is exact) and
//! mapped to material space by its barycentric coordinates. Each layer the path crosses
//! becomes a material-space polyline, and all are cut at once: a cut through a folded
//! sheet cuts every layer under it.
//!
//! The polyline's vertices are the path's samples, a few per projected triangle, except
//! those close to an edge of their triangle: a polyline corner a hair from an edge would
//! make a sliver the cut has to resolve, while the chord past it crosses the edge within
//! the sampling's chordal error of the exact point.
//!
//! On a surface that is not a height field the stroke is flattened into chords instead,
//! each crossed as a plane through the eye; their corners are kept off the triangles'
//! edges likewise, on every layer under them, since the crack bends where a corner's ray
//! meets the surface (and a bend that snapping brings back beside an edge is taken off
//! the crack by the incision).

use nalgebra::{Matrix4, Point2, Point3};
use serde::{Deserialize, Serialize};

use super::Simulation;
use super::screen_projection::Projection;
use crate::curve::{Camera, CutPath, Segment};
use crate::cut::CutReport;
use crate::incision::Stroke;
use crate::mesh::{Mesh, TriangleId};
use crate::{Error, Result};

/// Samples per projected mean edge length along the path (at least 256 in all).
const SAMPLES_PER_EDGE: f64 = 6.0;
/// Samples per projected mean edge length along a stroke flattened into chords: enough
/// that a triangle the stroke crosses holds a few well inside it, where a corner may go
/// ([`simplified_clear_of_edges`]).
const STROKE_SAMPLES_PER_EDGE: f64 = 24.0;
/// Samples whose smallest barycentric coordinate is below this are not polyline corners.
const EDGE_CLEARANCE: f64 = 0.05;
/// A stroke's corner bends the crack where its ray meets the surface: inside a triangle
/// at least this barycentric fraction from each of its edges on every layer, the bend
/// leaves triangles that bisection can mend ([`is_clear_for_a_joint`]).
const JOINT_EDGE_CLEARANCE: f64 = 0.12;

/// A corner moves at most this many mean edge lengths along the stroke to be clear of
/// the edges ([`simplified_clear_of_edges`]); beyond, it stays where it was.
const JOINT_REACH_EDGES: f64 = 4.0;

/// Whether barycentric coordinates `b` place a stroke's corner where its bend leaves no
/// sliver: [`JOINT_EDGE_CLEARANCE`] from each edge.
fn is_clear_for_a_joint(b: &[f64; 3]) -> bool {
    b.iter().all(|&c| c >= JOINT_EDGE_CLEARANCE)
}

/// Consecutive material points closer than this are one (a ray hitting the edge two
/// triangles share gives the point twice, to rounding): material units, far below any
/// edge and far above the rounding of a unit sheet's coordinates.
const SAME_POINT: f64 = 1e-12;

/// One layer's material polyline under construction.
struct Layer {
    last: TriangleId,
    points: Vec<Point2<f64>>,
    alive: bool,
}

fn push_distinct(points: &mut Vec<Point2<f64>>, p: Point2<f64>) {
    if points.last().is_none_or(|l| (l - p).norm() > SAME_POINT) {
        points.push(p);
    }
}

/// The material-space polylines of every layer the NDC segment passes over.
fn layers(projection: &Projection, mesh: &Mesh, path: &Segment) -> Vec<CutPath> {
    let length = path.arc_length();
    let samples =
        ((length / projection.mean_size()) * SAMPLES_PER_EDGE).clamp(256.0, 200_000.0) as usize;
    let mut open: Vec<Layer> = Vec::new();
    let mut done: Vec<Vec<Point2<f64>>> = Vec::new();
    for k in 0..=samples {
        let t = k as f64 / samples as f64;
        let q = path.point(t);
        let hits = projection.hits(mesh, &q);
        for layer in &mut open {
            layer.alive = false;
        }
        for hit in hits {
            // A point on an edge or at a vertex covers every triangle there: those
            // hits are one layer, continued once.
            if open
                .iter()
                .any(|l| l.alive && Projection::adjacent(mesh, l.last, hit.triangle))
            {
                continue;
            }
            let continuing = open
                .iter()
                .position(|l| !l.alive && Projection::adjacent(mesh, l.last, hit.triangle));
            match continuing {
                Some(i) => {
                    let layer = &mut open[i];
                    if hit.clearance >= EDGE_CLEARANCE {
                        push_distinct(&mut layer.points, hit.material);
                    }
                    layer.last = hit.triangle;
                    layer.alive = true;
                }
                None => {
                    // A new layer: the path enters the sheet here. Start one sample back
                    // in the plane of this triangle, so the cut begins outside the sheet.
                    let mut points = Vec::new();
                    if k > 0
                        && let Some(p) = projection.material_point(
                            mesh,
                            hit.triangle,
                            &path.point((k - 1) as f64 / samples as f64),
                        )
                    {
                        points.push(p);
                    }
                    if hit.clearance >= EDGE_CLEARANCE {
                        push_distinct(&mut points, hit.material);
                    }
                    open.push(Layer {
                        last: hit.triangle,
                        points,
                        alive: true,
                    });
                }
            }
        }
        // Layers the path left: end one sample on, in the last triangle's plane.
        let (alive, left): (Vec<Layer>, Vec<Layer>) = open.drain(..).partition(|l| l.alive);
        for mut l in left {
            if let Some(p) = projection.material_point(mesh, l.last, &q) {
                push_distinct(&mut l.points, p);
            }
            done.push(l.points);
        }
        open = alive;
    }
    done.extend(open.into_iter().map(|l| l.points));
    // The samples are dense for accuracy; a polyline corner is a cut vertex, so keep only
    // the corners needed to stay within 1% of an edge of the samples
    // (Douglas–Peucker), far inside the cut's chordal tolerance (5% of an edge).
    let keep = 0.01 * mesh.mean_edge_length();
    done.into_iter()
        .map(|p| simplify(&p, keep))
        .filter(|p| p.len() >= 2)
        .filter_map(|p| CutPath::polyline(&p).ok())
        .collect()
}

/// Douglas–Peucker: the fewest of `points` (first and last kept) such that every point
/// dropped lies within `tolerance` of the polyline kept.
fn simplify(points: &[Point2<f64>], tolerance: f64) -> Vec<Point2<f64>> {
    simplified(points, tolerance)
        .into_iter()
        .map(|i| points[i])
        .collect()
}

/// [`simplify`], as the indices of the points kept.
fn simplified(points: &[Point2<f64>], tolerance: f64) -> Vec<usize> {
    simplified_clear_of_edges(points, tolerance, &|_| true, 0)
}

/// [`simplified`], preferring corners well inside the mesh's triangles: where the point
/// that would become a corner is not `clear` (see [`is_clear_for_a_joint`]), the nearest
/// point within `reach` samples of it that is becomes the corner instead (the split goes
/// on until every point lies within `tolerance`, so the chords stay as close). A
/// stroke's chords meet where the ray through their shared corner meets the surface: a
/// corner a hair from an edge would bend the crack beside the edge, in a sliver that no
/// bisection or vertex move mends.
fn simplified_clear_of_edges(
    points: &[Point2<f64>],
    tolerance: f64,
    clear: &dyn Fn(usize) -> bool,
    reach: usize,
) -> Vec<usize> {
    if points.len() <= 2 || !(tolerance > 0.0) {
        return (0..points.len()).collect();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    let mut judged: Vec<Option<bool>> = vec![None; points.len()];
    while let Some((a, b)) = stack.pop() {
        let (pa, pb) = (points[a], points[b]);
        let d = pb - pa;
        let len2 = d.norm_squared();
        let mut worst = (0.0, a);
        for (i, q) in points.iter().enumerate().take(b).skip(a + 1) {
            let t = if len2 > 0.0 {
                ((q - pa).dot(&d) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let dist = (pa + d * t - q).norm();
            if dist > worst.0 {
                worst = (dist, i);
            }
        }
        if worst.0 > tolerance {
            let w = worst.1;
            // Each point judged once: a judgement casts a ray through every layer.
            let mut is_clear = |i: usize| *judged[i].get_or_insert_with(|| clear(i));
            let corner = if is_clear(w) {
                w
            } else {
                (1..=reach)
                    .flat_map(|d| [w.checked_sub(d), Some(w + d)])
                    .flatten()
                    .filter(|&i| i > a && i < b)
                    .find(|&i| is_clear(i))
                    .unwrap_or(w)
            };
            keep[corner] = true;
            stack.push((a, corner));
            stack.push((corner, b));
        }
    }
    (0..points.len()).filter(|&i| keep[i]).collect()
}

/// Which layers of the surface under a screen stroke are cut.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScreenLayers {
    /// Every layer under the stroke (cut-through: both sides of a closed surface, every
    /// ply of a fold).
    #[default]
    All,
    /// Only the surface nearest the camera along each piece of the stroke.
    Nearest,
}

/// The box of the triangles a screen stroke looks at is the stroke's control box widened
/// by this fraction of its diagonal (the stroke lies inside its control polygon's hull).
const STROKE_BOX_MARGIN: f64 = 0.01;

/// A stroke's crack stays within this many pixels of the clicked curve.
const STROKE_CRACK_PIXELS: f64 = 0.25;
/// Of which the chords take this many; the crack may leave them by the rest where it
/// takes a chords' joint off ([`Stroke::tolerance`]).
const STROKE_CHORD_PIXELS: f64 = 0.125;

impl Simulation {
    /// Cut along a path drawn on screen: four clicks in pixels (origin top-left, y down)
    /// are a cubic's control points; `view_projection` (world to clip, column-major like
    /// OpenGL) and `viewport` (pixels) are the camera the user looks through. Every layer
    /// of the *deformed* surface under the path is cut (a fold, or both sides of a closed
    /// surface, are cut through); see [`Simulation::cut_screen_layers`].
    pub fn cut_screen(
        &mut self,
        view_projection: &Matrix4<f64>,
        viewport: [f64; 2],
        clicks: &[[f64; 2]],
    ) -> Result<CutReport> {
        self.cut_screen_layers(view_projection, viewport, clicks, ScreenLayers::All)
    }

    /// Start a progressive cut along a stroke drawn on screen (four clicks, as
    /// [`Simulation::cut_screen`] takes them) through the camera: the stroke is carried
    /// onto the deformed sheet now, as the material-space path under it, and its
    /// stretches are cut by [`Simulation::extend_cut`] as the blade moves (a scalpel
    /// drawn over frames). A flat sheet or height field, one layer under the stroke: a
    /// mesh no material-space path cuts, or a stroke over several layers or none, is
    /// refused naming `clicks` (cut it at once with [`Simulation::cut_screen`]).
    pub fn begin_screen_cut(
        &mut self,
        view_projection: &Matrix4<f64>,
        viewport: [f64; 2],
        clicks: &[[f64; 2]],
    ) -> Result<super::CutHandle> {
        let camera = Camera::new(*view_projection, viewport)?;
        let path = camera.clicks_to_path(clicks)?;
        let Some(segment) = path.segments().first() else {
            return Err(Error::field("clicks", "make no path"));
        };
        if !self.cutter.cuts_in_material_space(&self.mesh) {
            return Err(Error::NotSupported {
                field: "clicks".into(),
                reason: "a progressive cut through the camera runs on a flat sheet or a \
                         height field"
                    .into(),
            });
        }
        let projection =
            Projection::new(&self.mesh, &self.positions, &camera, stroke_box(segment))?;
        let mut paths = self::layers(&projection, &self.mesh, segment);
        drop(projection);
        if paths.len() != 1 {
            return Err(Error::field(
                "clicks",
                format!(
                    "the stroke passes over {} layers of the sheet; a progressive cut follows one",
                    paths.len()
                ),
            ));
        }
        let path = paths.remove(0);
        self.begin_cut(super::CutSpace::Material, path)
    }

    /// [`Simulation::cut_screen`], cutting every layer under the stroke or only the
    /// nearest.
    ///
    /// On a mesh whose rest shape is one-to-one over the xy-plane (a flat sheet, a height
    /// field), cutting every layer, the point under the stroke is found on each layer by
    /// a ray through the deformed triangles and mapped to material space, and each layer
    /// is cut as a material-space polyline (snapped, like any material-space cut). On any
    /// other surface, or for the nearest layer, the stroke is flattened into chords
    /// within an eighth of a pixel of the curve and each chord's plane through the eye,
    /// bounded at the chord's ends, is crossed with the deformed surface exactly (the
    /// edge parameter in 3D, so perspective is exact), and the same parameters are
    /// applied to the rest shape; where two chords' joint is left a hair beside an edge,
    /// the crack runs straight past it instead. The report's `max_deviation` is then a
    /// bound on the crack's distance from the curve, in pixels: at most a quarter.
    pub fn cut_screen_layers(
        &mut self,
        view_projection: &Matrix4<f64>,
        viewport: [f64; 2],
        clicks: &[[f64; 2]],
        layers: ScreenLayers,
    ) -> Result<CutReport> {
        let camera = Camera::new(*view_projection, viewport)?;
        let path = camera.clicks_to_path(clicks)?;
        let Some(segment) = path.segments().first() else {
            return Err(Error::field("clicks", "make no path"));
        };
        let projection =
            Projection::new(&self.mesh, &self.positions, &camera, stroke_box(segment))?;
        if layers == ScreenLayers::All && self.cutter.cuts_in_material_space(&self.mesh) {
            let paths = self::layers(&projection, &self.mesh, segment);
            return self.cut_all(&paths);
        }
        let samples = ((segment.arc_length() / projection.mean_size()) * STROKE_SAMPLES_PER_EDGE)
            .clamp(256.0, 200_000.0) as usize;
        let points: Vec<Point2<f64>> = (0..=samples)
            .map(|k| segment.point(k as f64 / samples as f64))
            .collect();
        let pixel = 2.0 / viewport[0].max(viewport[1]);
        // A corner clear of the edges (so of the vertices too) on every layer under it
        // (with no layer there the stroke is off the mesh, and any corner will do).
        let clear = |i: usize| {
            projection
                .hits(&self.mesh, &points[i])
                .iter()
                .all(|h| is_clear_for_a_joint(&h.bary))
        };
        let kept = simplified_clear_of_edges(
            &points,
            STROKE_CHORD_PIXELS * pixel,
            &clear,
            (JOINT_REACH_EDGES * STROKE_SAMPLES_PER_EDGE) as usize,
        );
        let deviation = chord_deviation(&points, &kept) / pixel;
        let mut corners: Vec<Point2<f64>> = kept.iter().map(|&i| points[i]).collect();
        // Wedge k stands on the chord from corner k to corner k + 1 (a repeated corner
        // would make no wedge).
        corners.dedup();
        let wedges = camera.stroke_wedges(&corners)?;
        let candidates = |k: usize| projection.triangles_over(&corners[k], &corners[k + 1]);
        let keep =
            |x: Point3<f64>| layers == ScreenLayers::All || projection.is_nearest(&camera, &x);
        let to_pixels = |x: &Point3<f64>| camera.project(x).map(|q| Point2::new(q.x, q.y) / pixel);
        let stroke = Stroke {
            wedges: &wedges,
            candidates: &candidates,
            keep: &keep,
            deviation,
            tolerance: STROKE_CRACK_PIXELS,
            to_pixels: &to_pixels,
        };
        let pieces_before = self.cutter.piece_count(&self.mesh);
        let fixed = self.fixed_in_rest_space();
        let report = self.cutter.cut_stroke_in(
            &mut self.mesh,
            &self.positions,
            &stroke,
            &self.config.cut,
            &fixed,
        )?;
        self.take_in_cut(report, pieces_before)
    }
}

/// The stroke's box, a little wider: a sample's ray is cast only under it.
fn stroke_box(segment: &Segment) -> (Point2<f64>, Point2<f64>) {
    let bounds = segment.bounding_box();
    let margin = STROKE_BOX_MARGIN * (bounds.max - bounds.min).norm().max(f64::MIN_POSITIVE);
    (
        bounds.min - nalgebra::Vector2::repeat(margin),
        bounds.max + nalgebra::Vector2::repeat(margin),
    )
}

/// The largest distance of a sample from the chord between the kept samples around it.
fn chord_deviation(points: &[Point2<f64>], kept: &[usize]) -> f64 {
    kept.windows(2)
        .flat_map(|w| (w[0]..=w[1]).map(move |i| (w[0], w[1], i)))
        .map(|(a, b, i)| crate::geometry::segment_distance(&points[a], &points[b], &points[i]))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_move_to_clear_points_and_the_chords_stay_within_the_tolerance() {
        // A quarter circle, densely sampled; every point whose index is a multiple of
        // five "lies near an edge".
        let points: Vec<Point2<f64>> = (0..=400)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_2 * k as f64 / 400.0;
                Point2::new(a.cos(), a.sin())
            })
            .collect();
        let tolerance = 1e-3;
        let clear = |i: usize| i % 5 != 0;
        let plain = simplified(&points, tolerance);
        let kept = simplified_clear_of_edges(&points, tolerance, &clear, 3);
        assert!(plain[1..plain.len() - 1].iter().any(|&i| !clear(i)));
        for &i in &kept[1..kept.len() - 1] {
            assert!(clear(i), "corner {i} is not clear");
        }
        assert!(chord_deviation(&points, &kept) <= tolerance);
        // With nowhere clear within reach, the corner stays where the split put it.
        let nowhere = simplified_clear_of_edges(&points, tolerance, &|_| false, 3);
        assert_eq!(nowhere, plain);
    }
}
