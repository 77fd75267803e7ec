//! Surface cuts through the pipeline: a blade (a plane or a disc) crossing the surface in
//! given positions, or the user's own surface polylines; then the refinement, as for a
//! material-space cut.

use std::time::Instant;

use nalgebra::Point3;

use super::{CutOptions, CutReport, Cutter};
use crate::curve::{Blade, CutPath};
use crate::incision::{self, CutterState, Incised};
use crate::mesh::{Chart, Mesh, SurfacePoint, VertexId};
use crate::refine::{CrackPoint, RefineOptions};
use crate::{Error, Result};

/// A surface cut's incision stage: the mesh, the cutter's state beside it, the sorted
/// vertices it may not move.
type IncisionStage<'a> =
    dyn FnMut(&mut Mesh, &mut CutterState, &[VertexId]) -> Result<Incised> + 'a;

/// Where the refinement splits a surface cut's crack edge, so the new crack vertex lies
/// on the cut too.
#[derive(Copy, Clone)]
enum CrackSplits<'a> {
    /// At its midpoint: both ends lie on one plane of the cut (a blade's, a stroke
    /// chord's, a polyline step's), and so does the midpoint.
    AtMidpoints,
    /// On the texture-space path between its ends there (chordal `tolerance`, texture
    /// units), where the crack edge runs inside one flat, affinely textured region.
    OnTexturePaths {
        paths: &'a [CutPath],
        tolerance: f64,
    },
}

impl Cutter {
    /// Cut `mesh` where its rest surface crosses `blade` (every layer the plane or disc
    /// crosses); see [`Mesh::cut_blade`].
    pub fn cut_blade(
        &mut self,
        mesh: &mut Mesh,
        blade: &Blade,
        options: &CutOptions,
    ) -> Result<CutReport> {
        let rest = mesh.positions().to_vec();
        self.cut_blade_in(mesh, &rest, blade, options, &[])
    }

    /// [`Cutter::cut_blade`] with the surface in positions `x` (one per vertex: a
    /// deformed shape of the mesh), each crossing carried to the rest shape by its edge
    /// parameter; the vertices in `fixed` are never moved in rest space.
    pub(crate) fn cut_blade_in(
        &mut self,
        mesh: &mut Mesh,
        x: &[Point3<f64>],
        blade: &Blade,
        options: &CutOptions,
        fixed: &[VertexId],
    ) -> Result<CutReport> {
        check_positions(mesh, x)?;
        let since = Instant::now();
        let snap = options.plane_snap();
        self.run_plane_cut(mesh, options, fixed, since, &mut |m, state, fixed| {
            incision::incise_blade(m, state, x, blade, snap, fixed, since)
        })
    }

    /// Cut `mesh` where its surface in positions `x` crosses a screen stroke (every
    /// chord's wedge through the camera; see [`incision::Stroke`]), snapping as a blade
    /// does; the vertices in `fixed` are never moved in rest space.
    pub(crate) fn cut_stroke_in(
        &mut self,
        mesh: &mut Mesh,
        x: &[Point3<f64>],
        stroke: &incision::Stroke,
        options: &CutOptions,
        fixed: &[VertexId],
    ) -> Result<CutReport> {
        check_positions(mesh, x)?;
        let since = Instant::now();
        let snap = options.plane_snap();
        self.run_plane_cut(mesh, options, fixed, since, &mut |m, state, fixed| {
            incision::incise_stroke(m, state, x, stroke, snap, fixed, since)
        })
    }

    /// Cut `mesh` along paths in texture space; see [`Mesh::cut_uv`].
    pub fn cut_uv(
        &mut self,
        mesh: &mut Mesh,
        paths: &[CutPath],
        options: &CutOptions,
    ) -> Result<CutReport> {
        self.cut_uv_keeping(mesh, paths, options, &[])
    }

    /// [`Cutter::cut_uv`], never moving the vertices in `fixed`.
    pub(crate) fn cut_uv_keeping(
        &mut self,
        mesh: &mut Mesh,
        paths: &[CutPath],
        options: &CutOptions,
        fixed: &[VertexId],
    ) -> Result<CutReport> {
        let Some(uvs) = mesh.corner_uvs() else {
            return Err(Error::field(
                "path",
                "a texture-space path needs a mesh with texture coordinates",
            ));
        };
        options.validate()?;
        let since = Instant::now();
        // 5% of the mean texture-space edge, as material space takes 5% of the mean edge.
        let tolerance = options.chordal_tolerance.unwrap_or_else(|| {
            let sum: f64 = uvs
                .iter()
                .map(|c| (c[1] - c[0]).norm() + (c[2] - c[1]).norm() + (c[0] - c[2]).norm())
                .sum();
            UV_TOLERANCE_OF_EDGE * sum / (3.0 * uvs.len().max(1) as f64)
        });
        let snap = options.plane_snap();
        self.run_surface_cut(
            mesh,
            options,
            fixed,
            since,
            CrackSplits::OnTexturePaths { paths, tolerance },
            &mut |m, state, fixed| {
                incision::incise_uv(m, state, paths, tolerance, snap, fixed, since)
            },
        )
    }

    /// Whether `mesh`'s rest shape is one-to-one over the xy-plane, so material-space
    /// paths can cut it.
    pub(crate) fn cuts_in_material_space(&mut self, mesh: &Mesh) -> bool {
        self.state.sync_with(mesh);
        self.state.height_field(mesh).is_ok()
    }

    /// Cut `mesh` along surface polylines: straight pieces between consecutive points of
    /// one triangle (or one edge), a walk along the surface between points apart; see
    /// [`Mesh::cut_surface`].
    pub fn cut_surface(
        &mut self,
        mesh: &mut Mesh,
        polylines: &[Vec<SurfacePoint>],
        options: &CutOptions,
    ) -> Result<CutReport> {
        self.cut_surface_keeping(mesh, polylines, options, (&[], incision::Cracks::Crossed))
    }

    /// [`Cutter::cut_surface`], never moving the vertices in `fixed` (the refinement's
    /// smoothing leaves them), its walks crossing cracks or not as `cracks` says.
    pub(crate) fn cut_surface_keeping(
        &mut self,
        mesh: &mut Mesh,
        polylines: &[Vec<SurfacePoint>],
        options: &CutOptions,
        (fixed, cracks): (&[VertexId], incision::Cracks),
    ) -> Result<CutReport> {
        let since = Instant::now();
        let snap = options.plane_snap();
        self.run_plane_cut(mesh, options, fixed, since, &mut |m, state, fixed| {
            incision::incise_polylines(m, state, polylines, (snap, cracks), fixed, since)
        })
    }

    /// [`Cutter::run_surface_cut`] for a cut by planes (a blade's, a stroke's chords', a
    /// polyline's steps): its crack edges split at their midpoints, which lie on the
    /// plane of their ends.
    fn run_plane_cut(
        &mut self,
        mesh: &mut Mesh,
        options: &CutOptions,
        fixed: &[VertexId],
        since: Instant,
        incise: &mut IncisionStage,
    ) -> Result<CutReport> {
        self.run_surface_cut(
            mesh,
            options,
            fixed,
            since,
            CrackSplits::AtMidpoints,
            incise,
        )
    }

    /// A surface cut's pipeline around its incision (`incise`, handed the mesh, the
    /// cutter's state and the sorted fixed vertices): the refinement, the state's update.
    fn run_surface_cut(
        &mut self,
        mesh: &mut Mesh,
        options: &CutOptions,
        fixed: &[VertexId],
        since: Instant,
        crack_splits: CrackSplits,
        incise: &mut IncisionStage,
    ) -> Result<CutReport> {
        options.validate()?;
        let mut fixed = fixed.to_vec();
        fixed.sort_unstable();
        fixed.dedup();
        self.state.sync_with(mesh);
        let incised = match incise(mesh, &mut self.state, &fixed) {
            Ok(done) => done,
            Err(e) => {
                self.state.forget();
                return Err(e);
            }
        };
        let mut report = CutReport::from_incision(incised);
        if let Some(refine) = options.refine.as_ref().filter(|_| report.changed) {
            let at_midpoints = matches!(crack_splits, CrackSplits::AtMidpoints);
            let refine = RefineOptions {
                split_crack_edges: refine.split_crack_edges || at_midpoints,
                ..*refine
            };
            let projector = match crack_splits {
                CrackSplits::OnTexturePaths { paths, tolerance } => {
                    Some(incision::Projector::new(paths, tolerance))
                }
                CrackSplits::AtMidpoints => None,
            };
            let between = |a, b| projector.as_ref().and_then(|p| p.between(a, b));
            let along = |a, p, b| {
                projector
                    .as_ref()
                    .map(|projector| projector.along_between(a, p, b))
                    .unwrap_or_default()
            };
            let crack_point = projector.as_ref().map(|_| CrackPoint {
                chart: Chart::Texture,
                between: &between,
                along: &along,
            });
            // Where snapping may change the surface, the refinement may too, a little:
            // a cap beside the crack (a chords' joint a hair from an edge across a bend)
            // is flipped away, and curved stars are smoothed. Not in texture space,
            // whose crack edges split on the path only where their sides are one plane,
            // which such a flip breaks.
            let bends = options.snap_curved_stars && at_midpoints;
            let refined = mesh.refine_with(
                &report.delta.changed_triangles,
                &refine,
                crack_point,
                &fixed,
                bends,
            )?;
            report.absorb_refinement(mesh, refined);
        }
        report.time_ms.total = since.elapsed().as_secs_f64() * 1e3;
        self.state.absorb(mesh, &report.delta);
        Ok(report)
    }
}

/// Positions to cross the surface in must be one per vertex.
fn check_positions(mesh: &Mesh, x: &[Point3<f64>]) -> Result<()> {
    if x.len() == mesh.vertex_count() {
        Ok(())
    } else {
        Err(Error::field(
            "positions",
            format!("{} positions for {} vertices", x.len(), mesh.vertex_count()),
        ))
    }
}

/// A texture-space path's default chordal tolerance, as a fraction of the mean edge in
/// texture space (material space's default is the same fraction of the mean edge).
const UV_TOLERANCE_OF_EDGE: f64 = 0.05;

impl Mesh {
    /// Cut the mesh along paths drawn in texture space (a decal's outline, a pattern
    /// piece on a garment's UV layout): where each triangle's texture coordinates place
    /// the path, exact crossings with its edges as in material space, the stretch inside
    /// it as chords within the chordal tolerance (texture units; by default 5% of the
    /// mean texture-space edge). Each side of a UV seam crosses its own coordinates, so a
    /// path stops where it leaves a chart. Refused on a mesh without texture coordinates;
    /// on error the mesh is left exactly as it was.
    pub fn cut_uv(&mut self, paths: &[CutPath], options: &CutOptions) -> Result<CutReport> {
        Cutter::new().cut_uv(self, paths, options)
    }

    /// Cut the mesh where its rest surface crosses `blade`: every layer a plane crosses,
    /// or the part a disc reaches (a partial cut where the disc ends inside the surface).
    /// Each crossed triangle is re-triangulated in its own rest frame and the crack
    /// opened, so a plane through a closed surface cuts it in two. A blade that misses
    /// the surface changes nothing. On error the mesh is left exactly as it was.
    ///
    /// A crossing nearer a vertex than a thousandth of its shortest edge passes through
    /// the vertex; the report's `max_deviation` is the crack's largest distance from the
    /// plane. The path-only options (`chordal_tolerance`, `snap_fraction`,
    /// `curvature_points`) do not apply.
    ///
    /// ```
    /// use incise::{Blade, CutOptions, Mesh};
    /// use nalgebra::{Point3, Vector3};
    ///
    /// let mut sphere = Mesh::icosphere(1.0, 2)?;
    /// let equator = Blade::plane(Point3::new(0.0, 0.0, 0.1), Vector3::z())?;
    /// let report = sphere.cut_blade(&equator, &CutOptions::default())?;
    /// assert_eq!(report.pieces, 2);
    /// # Ok::<(), incise::Error>(())
    /// ```
    pub fn cut_blade(&mut self, blade: &Blade, options: &CutOptions) -> Result<CutReport> {
        Cutter::new().cut_blade(self, blade, options)
    }

    /// Cut the mesh along surface polylines: each consecutive pair of points joined by a
    /// straight piece inside the one triangle (or along the one edge) holding both, or,
    /// for points apart, by a walk along the surface in the plane through them that
    /// holds the surface's normal there (the shorter way round a closed surface, across
    /// any crack on the way); the crack is opened along them, and a polyline whose last
    /// point is its first cuts a loop. A pair on two pieces, or that no walk joins, is
    /// refused, naming it. On error the mesh is left exactly as it was.
    pub fn cut_surface(
        &mut self,
        polylines: &[Vec<SurfacePoint>],
        options: &CutOptions,
    ) -> Result<CutReport> {
        Cutter::new().cut_surface(self, polylines, options)
    }
}
