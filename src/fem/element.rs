//! The linear triangle membrane in 3D (3 nodes x 3 DOF), plane stress, co-rotational
//! (docs/method.md §4, thesis 2.16): each element's rotation is the rotation of the polar
//! decomposition of its in-plane deformation gradient; forces and stiffness are the linear
//! ones in that rotated frame.
//!
//! With `Q` (3 x 2) the rotation from the rest plane to the current one and `u_i = Qᵀ x_i -
//! X_i` the rotated-back displacement, the elastic energy is `½ uᵀ K_e u`, the forces
//! `f_i = -Q (K_e u)_i` (the exact gradient when Q is the polar rotation) and the stiffness
//! blocks `K_ij = Q K_e,ij Qᵀ` (the usual co-rotational tangent without the derivative of Q).

#[cfg(test)]
use nalgebra::SMatrix;
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Point2, Point3, Vector2, Vector3};

use super::Material;

/// An element whose deformed normal is shorter than 1e-12 of its longest side squared
/// (this, squared twice) has collapsed to a line: it keeps its last rotation.
const COLLAPSED_NORMAL_SQUARED: f64 = 1e-24;

/// The corner pairs `(i, j)` of an element's six distinct stiffness blocks.
pub const CORNER_PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)];

/// The 6 x 6 stiffness of the constant-strain triangle in its rest plane.
#[cfg(test)]
pub type RestStiffness = SMatrix<f64, 6, 6>;

/// What an element knows of its rest state: only what a step reads (the 6 x 6 rest
/// stiffness and the strain matrix are products of these, formed on demand), so that the
/// element pass streams a few hundred bytes per element rather than a kilobyte.
#[derive(Clone, Debug, PartialEq)]
pub struct RestElement {
    /// Inverse of the rest edge matrix `[X1 - X0, X2 - X0]` in the rest plane.
    pub dm_inverse: Matrix2<f64>,
    /// Rest corners in the rest plane (corner 0 at the origin).
    pub rest: [Point2<f64>; 3],
    /// Rest area.
    pub area: f64,
    /// Shape-function gradients `(b_i, c_i)` in the rest plane, one per corner.
    pub gradients: [Vector2<f64>; 3],
    /// `D`, the plane-stress elasticity matrix, times the thickness.
    pub elasticity: Matrix3<f64>,
}

/// One element evaluated at the current positions.
#[cfg(test)]
#[derive(Clone, Debug)]
pub struct Evaluated {
    /// Elastic forces on the three corners.
    pub forces: [Vector3<f64>; 3],
    /// Stiffness blocks `K_ij` for the corner pairs of [`CORNER_PAIRS`] (the other three
    /// are their transposes).
    pub blocks: [Matrix3<f64>; 6],
    /// Elastic energy.
    pub energy: f64,
}

/// The positive part of a symmetric 2 x 2 matrix (negative eigenvalues set to zero).
fn tensile_part(s: &Matrix2<f64>) -> Matrix2<f64> {
    let (a, b, d) = (s[(0, 0)], s[(0, 1)], s[(1, 1)]);
    let mean = 0.5 * (a + d);
    let radius = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let (l1, l2) = (mean + radius, mean - radius);
    if l2 >= 0.0 {
        return *s;
    }
    if l1 <= 0.0 {
        return Matrix2::zeros();
    }
    // Eigenvector of l1: (b, l1 - a) or (l1 - d, b), whichever is better conditioned.
    let v = if (l1 - a).abs() + b.abs() >= (l1 - d).abs() + b.abs() {
        Vector2::new(b, l1 - a)
    } else {
        Vector2::new(l1 - d, b)
    };
    let n = v.norm_squared();
    if n == 0.0 {
        // s is a multiple of the identity with l1 > 0 > l2: impossible; keep the diagonal.
        return Matrix2::new(a.max(0.0), 0.0, 0.0, d.max(0.0));
    }
    v * v.transpose() * (l1 / n)
}

/// An isometry of a triangle's rest plane onto 2D, counter-clockwise about its normal.
pub fn rest_frame(corners: &[Point3<f64>; 3]) -> [Point2<f64>; 3] {
    let e1 = corners[1] - corners[0];
    let e2 = corners[2] - corners[0];
    let u = e1.normalize();
    let w = e1.cross(&e2).cross(&e1).normalize();
    [
        Point2::origin(),
        Point2::new(e1.norm(), 0.0),
        Point2::new(e2.dot(&u), e2.dot(&w)),
    ]
}

/// Plane-stress elasticity matrix (Voigt: xx, yy, 2xy).
pub fn plane_stress(material: &Material) -> Matrix3<f64> {
    let (e, nu) = (material.young, material.poisson);
    let c = e / (1.0 - nu * nu);
    Matrix3::new(
        c,
        c * nu,
        0.0,
        c * nu,
        c,
        0.0,
        0.0,
        0.0,
        c * (1.0 - nu) / 2.0,
    )
}

/// Corner `i`'s strain-displacement block `G_i` (Voigt xx, yy, 2xy by the corner's x, y):
/// the strain is `Σ G_i u_i`.
fn strain_block(g: &Vector2<f64>) -> Matrix3x2<f64> {
    Matrix3x2::new(g.x, 0.0, 0.0, g.y, g.y, g.x)
}

impl RestElement {
    /// The element of a rest triangle (positive area: the mesh guarantees it).
    pub fn new(corners: &[Point3<f64>; 3], material: &Material) -> RestElement {
        let rest = rest_frame(corners);
        let dm = Matrix2::from_columns(&[rest[1] - rest[0], rest[2] - rest[0]]);
        let area = dm.determinant() / 2.0;
        let dm_inverse = dm.try_inverse().unwrap_or_else(Matrix2::zeros);
        // Shape-function gradients: b_i = y_j - y_k, c_i = x_k - x_j over 2A.
        let gradients = [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            Vector2::new(
                (rest[j].y - rest[k].y) / (2.0 * area),
                (rest[k].x - rest[j].x) / (2.0 * area),
            )
        });
        RestElement {
            dm_inverse,
            rest,
            area,
            gradients,
            elasticity: plane_stress(material) * material.thickness,
        }
    }

    #[cfg(test)]
    /// The strain-displacement matrix B (Voigt xx, yy, 2xy; DOF order x0, y0, x1, y1, x2,
    /// y2).
    pub fn strain(&self) -> SMatrix<f64, 3, 6> {
        let mut b = SMatrix::<f64, 3, 6>::zeros();
        for (i, g) in self.gradients.iter().enumerate() {
            b.fixed_view_mut::<3, 2>(0, 2 * i)
                .copy_from(&strain_block(g));
        }
        b
    }

    #[cfg(test)]
    /// The 6 x 6 rest stiffness `t A Bᵀ D B`, DOF order (x0, y0, x1, y1, x2, y2).
    pub fn stiffness(&self) -> RestStiffness {
        let b = self.strain();
        b.transpose() * self.elasticity * b * self.area
    }

    /// The 2 x 2 rest stiffness block `A G_iᵀ D G_j` between corners `i` and `j`.
    #[inline]
    fn stiffness_block(&self, i: usize, j: usize) -> Matrix2<f64> {
        let gi = strain_block(&self.gradients[i]);
        let gj = strain_block(&self.gradients[j]);
        gi.transpose() * (self.elasticity * gj) * self.area
    }

    /// The co-rotation at current corners `x`: the current plane's frame times the polar
    /// rotation of the in-plane deformation gradient. A collapsed current triangle has no
    /// plane: it keeps `previous`.
    pub fn rotation(&self, x: &[Point3<f64>; 3], previous: &Matrix3x2<f64>) -> Matrix3x2<f64> {
        let (d1, d2) = (x[1] - x[0], x[2] - x[0]);
        let normal = d1.cross(&d2);
        let scale = d1.norm_squared().max(d2.norm_squared());
        if !(normal.norm_squared() > COLLAPSED_NORMAL_SQUARED * scale * scale) {
            return *previous;
        }
        let e1 = d1.normalize();
        let e2 = normal.cross(&d1).normalize();
        let frame = Matrix3x2::from_columns(&[e1, e2]);
        let ds = Matrix2::new(d1.dot(&e1), d2.dot(&e1), d1.dot(&e2), d2.dot(&e2));
        let f = ds * self.dm_inverse;
        // Polar rotation of a 2 x 2 matrix with positive determinant (the current triangle
        // is counter-clockwise in its own frame): the direction of (f00 + f11, f10 - f01),
        // whose length² is |F|² + 2 det F > 0 (no angle needed, so no atan2 or sin_cos).
        let (c, s) = (f[(0, 0)] + f[(1, 1)], f[(1, 0)] - f[(0, 1)]);
        // Not hypot: it is a slow libm call and these are deformation-gradient entries of
        // order one, far from overflow.
        let length = (c * c + s * s).sqrt();
        if !(length > 0.0) {
            return *previous;
        }
        let (c, s) = (c / length, s / length);
        frame * Matrix2::new(c, -s, s, c)
    }

    #[cfg(test)]
    /// Forces, stiffness blocks and energy at current corners `x` with rotation `q`.
    pub fn evaluate(&self, x: &[Point3<f64>; 3], q: Matrix3x2<f64>) -> Evaluated {
        let mut blocks = [Matrix3::zeros(); 6];
        let (forces, energy) = self.evaluate_into(x, q, &mut blocks);
        Evaluated {
            forces,
            blocks,
            energy,
        }
    }

    /// The forces, stiffness blocks and energy at current corners `x` with rotation `q`,
    /// the blocks written into `blocks` (the element pass keeps them there, with no
    /// copy); returns the forces and the energy.
    pub fn evaluate_into(
        &self,
        x: &[Point3<f64>; 3],
        q: Matrix3x2<f64>,
        blocks: &mut [Matrix3<f64>; 6],
    ) -> ([Vector3<f64>; 3], f64) {
        // Relative to corner 0 (rest corner 0 is the origin): translation-free, so no
        // large coordinates cancel, and corner 0's displacement is zero.
        let qt = q.transpose();
        let u1: Vector2<f64> = qt * (x[1] - x[0]) - self.rest[1].coords;
        let u2: Vector2<f64> = qt * (x[2] - x[0]) - self.rest[2].coords;
        // K_e u = A Bᵀ D (B u) without forming K_e: strain, stress, then per corner.
        let strain = strain_block(&self.gradients[1]) * u1 + strain_block(&self.gradients[2]) * u2;
        let stress = self.elasticity * strain;
        let energy = 0.5 * self.area * strain.dot(&stress);
        // Loops rather than array `map`s: those were not inlined and cost a fifth of the
        // element pass in moves (measured with perf).
        let mut forces = [Vector3::zeros(); 3];
        for (f, g) in forces.iter_mut().zip(&self.gradients) {
            *f = q * (strain_block(g).transpose() * stress * -self.area);
        }
        // The membrane's tension stiffens it across its plane (a string's T / L): the
        // initial-stress matrix `A g_iᵀ σ₊ g_j I`, with σ₊ the tensile part of the
        // element's stress, so the tangent stays positive semi-definite. Without it the
        // out-of-plane tangent is zero and the once-linearised step gains energy when a
        // taut sheet swings (measured in tests/fem.rs).
        let tension = tensile_part(&Matrix2::new(stress[0], stress[2], stress[2], stress[1]));
        for (block, &(i, j)) in blocks.iter_mut().zip(&CORNER_PAIRS) {
            let geometric = self.area * self.gradients[i].dot(&(tension * self.gradients[j]));
            *block = q * (self.stiffness_block(i, j) * qt);
            for d in 0..3 {
                block[(d, d)] += geometric;
            }
        }
        (forces, energy)
    }

    /// The largest principal stress at current corners `x` with rotation `q`, in force
    /// per length (the stress times the thickness), and its direction in the rest plane
    /// (unit; either sign).
    pub fn principal_stress(
        &self,
        x: &[Point3<f64>; 3],
        q: &Matrix3x2<f64>,
    ) -> (f64, Vector2<f64>) {
        let qt = q.transpose();
        let u1: Vector2<f64> = qt * (x[1] - x[0]) - self.rest[1].coords;
        let u2: Vector2<f64> = qt * (x[2] - x[0]) - self.rest[2].coords;
        let strain = strain_block(&self.gradients[1]) * u1 + strain_block(&self.gradients[2]) * u2;
        let stress = self.elasticity * strain;
        let (a, b, d) = (stress[0], stress[2], stress[1]);
        // The larger eigenvalue of [[a, b], [b, d]] and its eigenvector.
        let mean = 0.5 * (a + d);
        let radius = (0.25 * (a - d) * (a - d) + b * b).sqrt();
        let largest = mean + radius;
        let direction = if b.abs() > 0.0 {
            Vector2::new(largest - d, b)
        } else if a >= d {
            Vector2::x()
        } else {
            Vector2::y()
        };
        (
            largest,
            direction.try_normalize(0.0).unwrap_or_else(Vector2::x),
        )
    }

    /// The rotation of an element at rest in the z = 0 plane (or of its rest plane).
    pub fn rest_rotation(corners: &[Point3<f64>; 3]) -> Matrix3x2<f64> {
        let e1 = (corners[1] - corners[0]).normalize();
        let n = (corners[1] - corners[0]).cross(&(corners[2] - corners[0]));
        let e2 = n.cross(&e1).normalize();
        Matrix3x2::from_columns(&[e1, e2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    /// The element pass never forms the 6 x 6 rest stiffness: its forces, energy and
    /// blocks must be those of `K_e` all the same.
    #[test]
    fn forces_energy_and_blocks_are_those_of_the_rest_stiffness() {
        let material = Material::default();
        let rest_corners = [
            Point3::new(0.1, 0.2, 0.0),
            Point3::new(1.3, 0.4, 0.0),
            Point3::new(0.5, 1.1, 0.0),
        ];
        let element = RestElement::new(&rest_corners, &material);
        let k = element.stiffness();
        // Stretched, sheared, then rotated and moved out of the plane.
        let turn = Rotation3::from_euler_angles(0.3, -0.5, 1.1);
        let x = rest_corners.map(|p| {
            let stretched = Point3::new(1.1 * p.x + 0.2 * p.y, 0.9 * p.y, 0.0);
            turn * stretched + Vector3::new(2.0, -1.0, 0.5)
        });
        let q = element.rotation(&x, &RestElement::rest_rotation(&rest_corners));
        let evaluated = element.evaluate(&x, q);
        let mut u = SMatrix::<f64, 6, 1>::zeros();
        for i in 0..3 {
            let local: Vector2<f64> = q.transpose() * (x[i] - x[0]) - element.rest[i].coords;
            u.fixed_view_mut::<2, 1>(2 * i, 0).copy_from(&local);
        }
        let ku = k * u;
        let scale = k.amax() * u.amax();
        for i in 0..3 {
            let want = q * -Vector2::new(ku[2 * i], ku[2 * i + 1]);
            assert!(
                (evaluated.forces[i] - want).amax() <= 1e-12 * scale,
                "force {i}"
            );
        }
        let energy = 0.5 * u.dot(&ku);
        assert!((evaluated.energy - energy).abs() <= 1e-12 * energy.abs());
        // The blocks without the tension term: compare in the rotated frame's plane.
        for (block, &(i, j)) in evaluated.blocks.iter().zip(&CORNER_PAIRS) {
            let in_plane = q.transpose() * block * q;
            let want = k.fixed_view::<2, 2>(2 * i, 2 * j).into_owned();
            let geometric = in_plane - want;
            // What is left is the initial-stress term, a multiple of the identity.
            assert!(geometric[(0, 1)].abs() <= 1e-9 * k.amax(), "block {i}{j}");
            assert!((geometric[(0, 0)] - geometric[(1, 1)]).abs() <= 1e-9 * k.amax());
        }
    }

    #[test]
    fn the_rotation_of_a_rotated_triangle_is_that_rotation() {
        let rest_corners = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.1, 0.0),
            Point3::new(0.2, 0.8, 0.0),
        ];
        let element = RestElement::new(&rest_corners, &Material::default());
        let turn = Rotation3::from_euler_angles(0.0, 0.0, 2.5);
        let x = rest_corners.map(|p| turn * p);
        let q = element.rotation(&x, &RestElement::rest_rotation(&rest_corners));
        // The rest frame's axes (the first along edge 0-1), turned.
        let want = turn.matrix() * RestElement::rest_rotation(&rest_corners);
        assert!((q - want).amax() <= 1e-14, "{q} vs {want}");
    }
}
