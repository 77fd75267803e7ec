//! Progressive cuts: a blade dragged over frames. The path is cut a stretch at a time,
//! each stretch starting exactly where the crack's tip is, so the crack grows through the
//! mesh as one crack; the sheet stays one piece until the crack reaches a border or
//! closes a loop (every moment is a partial cut). Each stretch is an ordinary cut of the
//! path's piece ([`CutPath::between`]), so it is as exact as a cut made at once and costs
//! what the stretch crosses.
//!
//! The tip is where the last stretch's crack ended, which is not always the stretch's end
//! point: a cut drops a path point a hair from an edge or a crossing (it would leave a
//! sliver no bisection mends) and ends its crack at that crossing instead. The next
//! stretch therefore starts at the tip's own place on the path, found again after each
//! stretch (led in from the tip vertex where a crossing merged into a vertex inside the
//! sheet a hair off the path), and the crack stays on the path throughout.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use super::{SimEvent, Simulation};
use crate::curve::{CutPath, PathParam, Segment};
use crate::cut::CutReport;
use crate::mesh::{TriangleId, VertexId};
use crate::{Error, Result};

/// A progressive cut in progress, from [`Simulation::begin_cut`] until
/// [`Simulation::end_cut`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct CutHandle(pub(super) u32);

/// Where a progressive cut's path is drawn.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CutSpace {
    /// The rest (x, y): flat sheets and height fields ([`Simulation::cut_all`]).
    Material,
    /// Texture coordinates ([`Simulation::cut_uv`]).
    Uv,
}

/// One progressive cut's state.
#[derive(Clone, Debug)]
pub(super) struct Progressive {
    handle: u32,
    space: CutSpace,
    path: CutPath,
    /// The path parameter the crack's tip has reached: the next stretch starts here.
    tip: PathParam,
    /// The tip's exact point, where the next stretch starts (a crack vertex's place
    /// once the crack has begun, so consecutive stretches join exactly).
    tip_point: Point2<f64>,
    /// Whether the tip is a crack vertex inside the sheet (not on its outline), from
    /// which the next stretch is led in where it lies a hair off the path.
    tip_inside: bool,
    /// Where the crack began, once it has: its parameter and its crack vertex's place.
    /// A closed path's last stretch runs on past the path's start to here, so the loop
    /// closes on the crack's first vertex even where the first stretch's start was too
    /// near an edge to be kept (the crack then began at that edge's crossing).
    tail: Option<(PathParam, Point2<f64>)>,
}

/// A stretch shorter than this in the path's parameter (segment index plus parameter)
/// is a point: nothing to cut.
const STRETCH_ROUNDING: f64 = 1e-12;

/// A crack vertex this near the path, relative to the path's size, is on it: a cut
/// merges a crossing into a vertex closer than a small fraction of the chordal tolerance.
const ON_PATH: f64 = 1e-3;

/// A tip vertex nearer its point on the path than this, relative to the path's size, is
/// on the path to rounding (a crossing's vertex, as most tips are): the stretch starts at
/// the path's point with no lead-in, whose piece would be a rounding error long.
const LEAD_IN_ROUNDING: f64 = 1e-12;

/// Samples of a stretch searched for the tip's parameter before the search narrows.
const TIP_SAMPLES: usize = 32;

/// Newton steps (bisections where a step would leave the bracket) from the nearest
/// sample: the tip lies on the path, where Newton converges quadratically, so a few do.
const TIP_REFINEMENTS: usize = 40;

/// A Newton step smaller than this, relative to the parameter, has converged.
const TIP_PARAMETER_ROUNDING: f64 = 1e-15;

impl Simulation {
    /// Start a progressive cut along `path` in `space`; nothing is cut yet. The path's
    /// stretches are cut by [`Simulation::extend_cut`] (to a parameter along it) and
    /// [`Simulation::extend_cut_along`] (appending to it, as a drag grows), and the rest
    /// by [`Simulation::end_cut`]. Refused (naming `space`) for texture space on a mesh
    /// without texture coordinates; other refusals come with the first stretch, as they
    /// would for a cut made at once.
    pub fn begin_cut(&mut self, space: CutSpace, path: CutPath) -> Result<CutHandle> {
        if space == CutSpace::Uv && !self.mesh.has_uvs() {
            return Err(Error::field("space", "the mesh has no texture coordinates"));
        }
        let handle = self.allocate_cut_handle();
        self.begin_cut_as(handle, space, path);
        Ok(handle)
    }

    /// A handle no cut in progress has.
    pub(super) fn allocate_cut_handle(&mut self) -> CutHandle {
        let handle = CutHandle(self.next_cut_handle);
        self.next_cut_handle = self.next_cut_handle.wrapping_add(1);
        handle
    }

    /// Start progressive cut `handle` along `path` (checked by the caller).
    pub(super) fn begin_cut_as(&mut self, handle: CutHandle, space: CutSpace, path: CutPath) {
        let tip_point = path.start();
        self.progressive.push(Progressive {
            handle: handle.0,
            space,
            path,
            tip: PathParam { segment: 0, t: 0.0 },
            tip_point,
            tip_inside: false,
            tail: None,
        });
    }

    /// Drop progressive cut `handle` without cutting more.
    pub(super) fn forget_progressive(&mut self, handle: CutHandle) {
        self.progressive.retain(|c| c.handle != handle.0);
    }

    /// Cut the stretch of `handle`'s path from the crack's tip toward `to`. In material
    /// space the stretch stops at the last edge the path crosses before `to` (the crack
    /// trails the blade by less than a triangle, and its tip lies on an edge, as a cut
    /// made at once has a vertex at every crossing); nothing is cut while `to` is still
    /// in the tip's triangle. Refused (naming `handle` or `to`) for a cut not in
    /// progress or a parameter out of range or not past the tip; a refused stretch
    /// leaves the simulation and the cut as they were.
    pub fn extend_cut(&mut self, handle: CutHandle, to: PathParam) -> Result<CutReport> {
        let k = self.progressive_index(handle)?;
        let cut = &self.progressive[k];
        let n = cut.path.segments().len();
        if !(to.segment < n && (0.0..=1.0).contains(&to.t)) {
            return Err(Error::field(
                "to",
                format!("not a parameter of the cut's path ({n} segments, t in [0, 1])"),
            ));
        }
        if !(to > cut.tip) {
            return Err(Error::field(
                "to",
                format!(
                    "must lie past the crack's tip (segment {}, t {})",
                    cut.tip.segment, cut.tip.t
                ),
            ));
        }
        let end = PathParam {
            segment: n - 1,
            t: 1.0,
        };
        let unchanged = |sim: &mut Simulation| CutReport {
            pieces: sim.piece_count(),
            ..CutReport::default()
        };
        // A stretch of no length along the path is nothing to cut (yet).
        let span = |a: PathParam, b: PathParam| (b.segment as f64 + b.t) - (a.segment as f64 + a.t);
        if span(cut.tip, to) <= STRETCH_ROUNDING {
            return Ok(unchanged(self));
        }
        // In material space a stretch short of the path's end stops at its last edge
        // crossing, on an edge, where a cut made at once has a vertex too; the rest of
        // the way waits for the next stretch. With no crossing left before `to`, nothing
        // is cut yet.
        // Whether the stretch ends on the outline: where it runs to the blade (no
        // crossing to stop at), the blade's point is taken as on it.
        let (to, to_on_outline) = if cut.space == CutSpace::Material && to < end {
            let ahead = cut.stretch_to(to)?;
            let Some((q, on_outline)) = self.cutter.last_edge_crossing(&self.mesh, &ahead) else {
                return Ok(unchanged(self));
            };
            let cut = &self.progressive[k];
            (
                NearestOnPath::new(&cut.path, cut.tip, to).nearest(&q),
                on_outline,
            )
        } else {
            (to, true)
        };
        let cut = &self.progressive[k];
        if span(cut.tip, to) <= STRETCH_ROUNDING {
            return Ok(unchanged(self));
        }
        let stretch = cut.stretch_to(to)?;
        let (space, from, began) = (cut.space, cut.tip, cut.tail.is_some());
        let report = match space {
            CutSpace::Material => self.cut_all(std::slice::from_ref(&stretch))?,
            CutSpace::Uv => self.cut_uv(std::slice::from_ref(&stretch))?,
        };
        if report.changed {
            self.events.push(SimEvent::CrackGrew { handle });
            let on_path = self.crack_vertices_on_path(k, &report, from, to);
            let tip_inside = on_path
                .last()
                .is_some_and(|&(_, _, v)| self.mesh.outline_neighbours(v).is_empty());
            let cut = &mut self.progressive[k];
            if !began {
                cut.tail = on_path.first().map(|&(g, p, _)| (g, p));
            }
            if let Some(&(tip, tip_point, _)) = on_path.last() {
                // A crack that left the sheet through an outline vertex a hair beside the
                // path (its crossing there merged into the vertex) has its last vertex
                // nearest the path a hair before that crossing, inside the sheet: a
                // stretch from there cut a stub back out to the outline, and the next a
                // triangle of three crack edges off beside the vertex (proptest). The
                // crack is through the sheet there: the next stretch starts at the
                // crossing this one ended at, where that is on the outline. A stretch
                // that left the sheet and came back in, its end a hair past the crossing
                // back in (a stub, dropped), ended its crack where it left: the next
                // starts there, or the way back in is never cut (a circle poking out of
                // the sheet kept its disc on: proptest).
                cut.tip = if !tip_inside && to > tip && to_on_outline {
                    to
                } else {
                    tip
                };
                cut.tip_point = tip_point;
                cut.tip_inside = tip_inside;
            }
        }
        Ok(report)
    }

    /// Append `more` to `handle`'s path (it must start where the path ends, to the join
    /// tolerance of [`CutPath::new`]) and cut from the tip to its end: a drag that grows
    /// frame by frame. Refused, the path as it was, naming `more` when it does not join.
    pub fn extend_cut_along(&mut self, handle: CutHandle, more: &CutPath) -> Result<CutReport> {
        let k = self.progressive_index(handle)?;
        let old = self.progressive[k].path.clone();
        let joined: Vec<_> = old
            .segments()
            .iter()
            .chain(more.segments())
            .copied()
            .collect();
        let path = CutPath::new(joined).map_err(|e| e.within("more"))?;
        let end = PathParam {
            segment: path.segments().len() - 1,
            t: 1.0,
        };
        self.progressive[k].path = path;
        let cut = self.extend_cut(handle, end);
        if cut.is_err() {
            self.progressive[k].path = old;
        }
        cut
    }

    /// Cut the rest of `handle`'s path (nothing when the tip is at its end) and finish
    /// the cut: the handle is no longer in progress. Refused like
    /// [`Simulation::extend_cut`]; a refused end keeps the cut in progress.
    pub fn end_cut(&mut self, handle: CutHandle) -> Result<CutReport> {
        // A drag with no progressive cut of its own (on a surface, where each move cut
        // its stretch, or never on the sheet) has nothing left to cut.
        if self.drags_outside_progressive().any(|h| h == handle) {
            self.forget_drag(handle);
            return Ok(CutReport {
                pieces: self.piece_count(),
                ..CutReport::default()
            });
        }
        let k = self.progressive_index(handle)?;
        let cut = &self.progressive[k];
        let end = PathParam {
            segment: cut.path.segments().len() - 1,
            t: 1.0,
        };
        let report = if cut.tip < end {
            self.extend_cut(handle, end)?
        } else {
            CutReport {
                pieces: self.piece_count(),
                ..CutReport::default()
            }
        };
        self.progressive.remove(k);
        self.forget_drag(handle);
        Ok(report)
    }

    /// Whether the rest shape is one-to-one over the xy-plane (a flat sheet or a height
    /// field), so material-space paths cut it: at once ([`Simulation::cut`]), progressively
    /// ([`Simulation::begin_cut`] in [`CutSpace::Material`]) and through the camera
    /// ([`Simulation::begin_screen_cut`]). Judged once per topology and kept.
    pub fn cuts_in_material_space(&mut self) -> bool {
        self.cutter.cuts_in_material_space(&self.mesh)
    }

    /// The path of progressive cut `handle` (`None` when it is not in progress): for a
    /// cut begun through the camera, the material-space path under the stroke.
    pub fn cut_path(&self, handle: CutHandle) -> Option<&CutPath> {
        self.progressive
            .iter()
            .find(|c| c.handle == handle.0)
            .map(|c| &c.path)
    }

    /// The progressive cuts in progress (a cut dragged on screen among them from
    /// [`Simulation::begin_drag_cut`] on).
    pub fn cuts_in_progress(&self) -> Vec<CutHandle> {
        let mut handles: Vec<CutHandle> = self
            .progressive
            .iter()
            .map(|c| CutHandle(c.handle))
            .chain(self.drags_outside_progressive())
            .collect();
        handles.sort_by_key(|h| h.0);
        handles
    }

    fn progressive_index(&self, handle: CutHandle) -> Result<usize> {
        self.progressive
            .iter()
            .position(|c| c.handle == handle.0)
            .ok_or_else(|| {
                Error::field(
                    "handle",
                    format!("no progressive cut {} is in progress", handle.0),
                )
            })
    }

    /// The crack vertices of the triangles the stretch `report` records changed that lie
    /// on the path between `from` and `to` (within [`ON_PATH`] of its size: a crossing
    /// merged into a vertex beside the path counts), each with its parameter and place,
    /// in order along the path: the first is where the crack began, the last its tip.
    fn crack_vertices_on_path(
        &self,
        k: usize,
        report: &CutReport,
        from: PathParam,
        to: PathParam,
    ) -> Vec<(PathParam, Point2<f64>, VertexId)> {
        let cut = &self.progressive[k];
        let mesh = &self.mesh;
        let place = |t: TriangleId, v: VertexId| -> Option<Point2<f64>> {
            match cut.space {
                CutSpace::Material => mesh.position(v).map(|p| p.xy()),
                CutSpace::Uv => mesh.uv_at(t, v),
            }
        };
        let size = cut.path.bounding_box();
        let reach = ON_PATH * (size.max - size.min).norm();
        let nearest = NearestOnPath::new(&cut.path, from, to);
        let mut seen: Vec<VertexId> = Vec::new();
        let mut found: Vec<(PathParam, Point2<f64>, VertexId)> = Vec::new();
        for &t in &report.delta.changed_triangles {
            let Some(triangle) = mesh.triangle(t) else {
                continue;
            };
            for &e in &triangle.edges {
                let Some(edge) = mesh.edge(e).filter(|edge| edge.is_crack()) else {
                    continue;
                };
                for v in edge.vertices {
                    if seen.contains(&v) {
                        continue;
                    }
                    seen.push(v);
                    let Some(p) = place(t, v) else { continue };
                    let g = nearest.nearest(&p);
                    if cut.path.point(g).is_some_and(|q| (q - p).norm() <= reach) {
                        found.push((g, p, v));
                    }
                }
            }
        }
        found.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
        found
    }
}

impl Progressive {
    /// The stretch from the tip to `to`, starting at the tip (or at the path's point a
    /// rounding error from it, which the cutter takes as the tip's vertex). On a closed
    /// path, the last stretch (to its end) runs on from the path's start to the crack's
    /// first vertex and ends exactly there, closing the loop.
    fn stretch_to(&self, to: PathParam) -> Result<CutPath> {
        // On the path from the tip's own point on it, led in from the tip vertex's place
        // where the two differ: where the crack passed through a vertex inside the sheet
        // a hair off the path (a cut merges a crossing that near a vertex into it), the
        // stretch runs on the path and still starts at that vertex. Left to merge its
        // start into the vertex by the merge rule, it could miss it: the refinement after
        // the last stretch shortens the edges there, and the merge reach with them (a
        // stretch began 1e-4 beside its tip and the circle's crack had a gap: proptest).
        // A tip on the outline is where the crack left the sheet, and the path runs on
        // outside or along the outline from there: led in, a path leaving a hair beside
        // an outline vertex cut a sliver off between the lead-in and the outline.
        let on_path = self.path.between(self.tip, to, None)?;
        let mut segments = Vec::with_capacity(on_path.segments().len() + 1);
        let size = self.path.bounding_box();
        let rounding = LEAD_IN_ROUNDING * (1.0 + (size.max - size.min).norm());
        let off_tip = (self.tip_point - on_path.start()).norm();
        if self.tail.is_some()
            && self.tip_inside
            && off_tip > rounding
            && let Ok(lead_in) = Segment::line(self.tip_point, on_path.start())
        {
            segments.push(lead_in);
        }
        segments.extend_from_slice(on_path.segments());
        let rebuilt = segments.len() > on_path.segments().len();
        let stretch = if rebuilt {
            CutPath::new(segments.clone())?
        } else {
            on_path
        };
        let n = self.path.segments().len();
        let end = PathParam {
            segment: n - 1,
            t: 1.0,
        };
        let Some((tail, tail_point)) = self.tail.filter(|_| self.path.is_closed() && to == end)
        else {
            return Ok(stretch);
        };
        let start = PathParam { segment: 0, t: 0.0 };
        // A tail at the start itself, or a hair past it, adds no stretch of its own.
        if let Ok(rest) = self.path.between(start, tail, Some(stretch.end())) {
            segments.extend_from_slice(rest.segments());
        }
        if let Some(last) = segments.last_mut() {
            *last = last.with_end(tail_point);
        }
        CutPath::new(segments)
    }
}

/// The path between two parameters sampled once for many searches of the nearest point
/// (a stretch's crack vertices each search it: sampling the path afresh for each was
/// most of the search's cost).
struct NearestOnPath<'a> {
    path: &'a CutPath,
    to: PathParam,
    /// Each segment between the two parameters.
    spans: Vec<SampledSpan>,
}

/// A segment's range between a search's two parameters, sampled.
struct SampledSpan {
    segment: usize,
    lo: f64,
    hi: f64,
    /// [`TIP_SAMPLES`] + 1 evenly spaced parameters over `[lo, hi]` with their points.
    samples: Vec<(f64, Point2<f64>)>,
}

impl<'a> NearestOnPath<'a> {
    fn new(path: &'a CutPath, from: PathParam, to: PathParam) -> Self {
        let global = |p: PathParam| p.segment as f64 + p.t;
        let (a, b) = (global(from), global(to));
        let last = to.segment.min(path.segments().len().saturating_sub(1));
        let spans = (from.segment..=last)
            .filter_map(|segment| {
                let (lo, hi) = ((a - segment as f64).max(0.0), (b - segment as f64).min(1.0));
                let s = path.segments().get(segment).filter(|_| lo <= hi)?;
                let step = (hi - lo) / TIP_SAMPLES as f64;
                let samples = (0..=TIP_SAMPLES)
                    .map(|i| {
                        let t = lo + step * i as f64;
                        (t, s.point(t))
                    })
                    .collect();
                Some(SampledSpan {
                    segment,
                    lo,
                    hi,
                    samples,
                })
            })
            .collect();
        NearestOnPath { path, to, spans }
    }

    /// The parameter between the two of the path's point nearest `q`: on each segment
    /// between them, the nearest sample, then Newton's method within its bracket; the
    /// nearest of the segments' answers. Segment by segment, because at a corner of the
    /// path the distance has a kink: a search across it could settle on the far
    /// segment's own nearest point, a hair from `q`, while the near one passes through
    /// `q` (a tip found just past a corner 2e-4 from it started the next stretch off the
    /// crack: proptest).
    fn nearest(&self, q: &Point2<f64>) -> PathParam {
        let distance = |p: PathParam| self.path.point(p).map_or(f64::INFINITY, |x| (x - q).norm());
        let mut best = (distance(self.to), self.to);
        for span in &self.spans {
            let s = &self.path.segments()[span.segment];
            let t = nearest_on_segment(s, span.lo, span.hi, &span.samples, q);
            let p = PathParam {
                segment: span.segment,
                t,
            };
            let d = distance(p);
            // The tip at the stretch's end exactly when it is there (no drift by the search).
            if d < best.0 {
                best = (d, p);
            }
        }
        best.1
    }
}

/// The parameter in `[lo, hi]` of segment `s`'s point nearest `q`: the nearest of its
/// `samples` (evenly spaced over the range), then Newton's method on
/// d/dt |B(t) - q|² / 2 = (B - q)·B' within its bracket (a step that leaves it bisects
/// instead).
fn nearest_on_segment(
    s: &Segment,
    lo: f64,
    hi: f64,
    samples: &[(f64, Point2<f64>)],
    q: &Point2<f64>,
) -> f64 {
    let distance = |t: f64| (s.point(t) - q).norm();
    let step = (hi - lo) / TIP_SAMPLES as f64;
    let (nearest, nearest_distance) =
        samples
            .iter()
            .map(|&(t, p)| (t, (p - q).norm()))
            .fold(
                (lo, f64::INFINITY),
                |best, x| if x.1 < best.1 { x } else { best },
            );
    let (mut low, mut high) = ((nearest - step).max(lo), (nearest + step).min(hi));
    let mut t = nearest;
    for _ in 0..TIP_REFINEMENTS {
        let (point, d1, d2) = s.derivatives(t);
        let offset = point - q;
        let slope = offset.dot(&d1);
        let curvature = d1.norm_squared() + offset.dot(&d2);
        if slope > 0.0 {
            high = t;
        } else {
            low = t;
        }
        let newton = t - slope / curvature;
        // A Newton step below the rounding has converged at `t`: bisecting instead (the
        // step stays at the bracket's end `t` has just become) walked away from the
        // root, leaving a stretch's end 1e-12 short of the crossing it was to end at
        // (proptest).
        if curvature > 0.0 && (newton - t).abs() <= TIP_PARAMETER_ROUNDING * (1.0 + t.abs()) {
            break;
        }
        let next = if curvature > 0.0 && newton > low && newton < high {
            newton
        } else {
            0.5 * (low + high)
        };
        let converged = (next - t).abs() <= TIP_PARAMETER_ROUNDING * (1.0 + t.abs());
        t = next;
        if converged {
            break;
        }
    }
    if distance(t) <= nearest_distance {
        t
    } else {
        nearest
    }
}
