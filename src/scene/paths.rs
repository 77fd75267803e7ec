//! From a scene's cut entries to validated [`CutPath`]s, errors naming the field
//! (`cuts[0].path[1].radius`).

use nalgebra::Point2;

use super::schema::{CutSpec, SegmentSpec, Space};
use crate::curve::{
    Camera, Circle, CubicBezier, CutPath, Ellipse, Piece, Polyline, RationalBezier,
};
use crate::{Error, Result};

fn pt(p: &[f64; 2]) -> Point2<f64> {
    Point2::new(p[0], p[1])
}

impl SegmentSpec {
    /// The drawn piece this entry describes.
    pub fn to_piece(&self) -> Result<Piece> {
        Ok(match self {
            SegmentSpec::Cubic(p) => Piece::Cubic(CubicBezier::new(
                pt(&p[0]),
                pt(&p[1]),
                pt(&p[2]),
                pt(&p[3]),
            )?),
            SegmentSpec::Rational { points, weights } => Piece::Rational(RationalBezier::new(
                points.iter().map(pt).collect(),
                weights.clone(),
            )?),
            SegmentSpec::Circle { center, radius } => {
                Piece::Circle(Circle::new(pt(center), *radius)?)
            }
            SegmentSpec::Ellipse {
                center,
                radii,
                angle,
            } => Piece::Ellipse(Ellipse::new(pt(center), *radii, *angle)?),
            SegmentSpec::Polyline(points) => {
                Piece::Polyline(Polyline::new(&points.iter().map(pt).collect::<Vec<_>>())?)
            }
        })
    }
}

/// What a cut entry resolves to.
#[derive(Clone, Debug, PartialEq)]
pub enum ResolvedCut {
    /// A path in the sheet's material coordinates.
    Material(CutPath),
    /// A path in normalised device coordinates, seen through a camera, and the layers
    /// it cuts.
    Screen(Camera, CutPath, crate::sim::ScreenLayers),
    /// A plane or disc in world coordinates.
    Blade(crate::curve::Blade),
    /// A path in texture coordinates.
    Uv(CutPath),
}

impl CutSpec {
    /// The validated path of this cut; an error names the field inside the entry.
    pub fn resolve(&self) -> Result<ResolvedCut> {
        match self.space {
            Space::Material | Space::Uv => {
                if self.path.is_empty() {
                    return Err(Error::field("path", "a material-space cut needs a path"));
                }
                let pieces = self
                    .path
                    .iter()
                    .enumerate()
                    .map(|(i, s)| s.to_piece().map_err(|e| e.within(&format!("path[{i}]"))))
                    .collect::<Result<Vec<_>>>()?;
                let path = CutPath::from_pieces(&pieces)?;
                Ok(if self.space == Space::Uv {
                    ResolvedCut::Uv(path)
                } else {
                    ResolvedCut::Material(path)
                })
            }
            Space::Screen => {
                let vp = self.view_projection.ok_or_else(|| {
                    Error::field("view_projection", "a screen-space cut needs one")
                })?;
                let viewport = self
                    .viewport
                    .ok_or_else(|| Error::field("viewport", "a screen-space cut needs one"))?;
                let clicks = self
                    .clicks
                    .as_ref()
                    .ok_or_else(|| Error::field("clicks", "a screen-space cut needs four"))?;
                let camera = Camera::from_column_major(&vp, viewport)?;
                let path = camera.clicks_to_path(clicks)?;
                Ok(ResolvedCut::Screen(
                    camera,
                    path,
                    self.layers.unwrap_or_default(),
                ))
            }
            Space::Plane => {
                let point = self
                    .point
                    .ok_or_else(|| Error::field("point", "a plane cut needs one"))?;
                let normal = self
                    .normal
                    .ok_or_else(|| Error::field("normal", "a plane cut needs one"))?;
                let (point, normal) = (point.into(), nalgebra::Vector3::from(normal));
                let blade = match self.radius {
                    Some(r) => crate::curve::Blade::disc(point, normal, r)?,
                    None => crate::curve::Blade::plane(point, normal)?,
                };
                Ok(ResolvedCut::Blade(blade))
            }
        }
    }
}
