//! Cut curves against closed forms, and crossings against dense sampling.

mod common;

use incise::Error;
use incise::curve::{
    Camera, Circle, CrossingKind, CubicBezier, CutPath, Ellipse, Piece, Polyline, RationalBezier,
    Segment,
};
use nalgebra::{Matrix4, Point2, Point3};
use proptest::prelude::*;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

#[test]
fn circle_points_lie_on_the_circle_to_1e_15() {
    let (c, r) = (p(0.3, -0.2), 0.7);
    let circle = CutPath::circle(c, r).unwrap();
    assert!(circle.is_closed());
    assert_eq!(circle.segments().len(), 4);
    for s in circle.segments() {
        for k in 0..=1000 {
            let q = s.point(k as f64 / 1000.0);
            assert!(
                ((q - c).norm() - r).abs() <= 1e-15,
                "off by {}",
                (q - c).norm() - r
            );
        }
        // Curvature of a circle is 1/r everywhere (the cube in 3.8, not the square).
        for k in 0..=10 {
            assert!((s.curvature(k as f64 / 10.0) - 1.0 / r).abs() < 1e-12);
        }
    }
    let length = circle.arc_length();
    assert!(
        (length - std::f64::consts::TAU * r).abs() < 1e-12,
        "{length}"
    );
}

#[test]
fn ellipse_points_satisfy_its_equation() {
    let e = Ellipse::new(p(1.0, 2.0), [0.5, 0.2], 0.6).unwrap();
    let rot = nalgebra::Rotation2::new(-0.6);
    for s in e.segments().unwrap() {
        for k in 0..=100 {
            let q = rot * (s.point(k as f64 / 100.0) - p(1.0, 2.0));
            let v = (q.x / 0.5).powi(2) + (q.y / 0.2).powi(2);
            assert!((v - 1.0).abs() < 1e-14);
        }
    }
}

#[test]
fn power_form_agrees_with_the_bernstein_form() {
    let c = CubicBezier::new(p(0.0, 0.0), p(1.0, 2.0), p(3.0, -1.0), p(4.0, 1.0)).unwrap();
    let [a0, a1, a2, a3] = c.power_form();
    let seg = c.segment().unwrap();
    for k in 0..=20 {
        let t = k as f64 / 20.0;
        let power = a0 * t.powi(3) + a1 * t * t + a2 * t + a3;
        assert!((seg.point(t).coords - power).norm() < 1e-14);
    }
}

#[test]
fn derivatives_match_finite_differences() {
    let s = Segment::rational(
        &[p(0.0, 0.0), p(1.0, 2.0), p(3.0, -1.0), p(4.0, 1.0)],
        &[1.0, 2.0, 0.5, 1.5],
    )
    .unwrap();
    let (h1, h) = (1e-6, 1e-4);
    for k in 1..10 {
        let t = k as f64 / 10.0;
        let fd1 = (s.point(t + h1) - s.point(t - h1)) / (2.0 * h1);
        let fd2 =
            (s.point(t + h).coords - 2.0 * s.point(t).coords + s.point(t - h).coords) / (h * h);
        assert!((s.derivative(t) - fd1).norm() < 1e-7 * fd1.norm().max(1.0));
        assert!((s.second_derivative(t) - fd2).norm() < 1e-5 * fd2.norm().max(1.0));
    }
}

#[test]
fn a_cubic_with_known_roots_crosses_at_them() {
    // y(t) = (t - 0.2)(t - 0.5)(t - 0.9) scaled, x(t) = t: crossings of y = 0 at 0.2, 0.5, 0.9.
    let r = [0.2, 0.5, 0.9];
    let (s1, s2, s3) = (
        r[0] + r[1] + r[2],
        r[0] * r[1] + r[1] * r[2] + r[0] * r[2],
        r[0] * r[1] * r[2],
    );
    // Bernstein coefficients of t^3 - s1 t^2 + s2 t - s3.
    let b = [
        -s3,
        -s3 + s2 / 3.0,
        -s3 + 2.0 * s2 / 3.0 - s1 / 3.0,
        1.0 - s1 + s2 - s3,
    ];
    let seg = Segment::bezier(&[
        p(0.0, b[0]),
        p(1.0 / 3.0, b[1]),
        p(2.0 / 3.0, b[2]),
        p(1.0, b[3]),
    ])
    .unwrap();
    let crossings = seg.crossings(&p(-1.0, 0.0), &p(2.0, 0.0));
    assert_eq!(crossings.len(), 3);
    for (c, want) in crossings.iter().zip(r) {
        assert!((c.t - want).abs() < 1e-14);
        assert!((c.point.x - want).abs() < 1e-14 && c.point.y.abs() < 1e-15);
        assert_eq!(c.kind, CrossingKind::Transversal);
    }
}

#[test]
fn a_tangency_is_one_touch() {
    // The parabola-like cubic y = (2t - 1)^2 touches y = 0 at t = 1/2.
    let seg = Segment::bezier(&[p(0.0, 1.0), p(0.5, -1.0), p(1.0, 1.0)]).unwrap();
    let c = seg.crossings(&p(-1.0, 0.0), &p(2.0, 0.0));
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(c[0].kind, CrossingKind::Touch);
    assert!((c[0].t - 0.5).abs() < 1e-8);
}

#[test]
fn a_crossing_at_an_edge_end_is_reported_once_as_a_vertex() {
    // A line through the grid vertex (0.5, 0.5): each edge ending there sees it at its end.
    let path = CutPath::polyline(&[p(0.0, 0.0), p(1.0, 1.0)]).unwrap();
    let v = p(0.5, 0.5);
    for other in [p(0.5, 0.0), p(1.0, 0.5), p(0.0, 0.5)] {
        let c = path.crossings(&v, &other);
        assert_eq!(c.len(), 1, "{c:?}");
        assert_eq!(c[0].crossing.at_end, Some(0));
        assert_eq!(c[0].crossing.s, 0.0);
        assert_eq!(c[0].crossing.point, v);
    }
    // A polyline corner exactly on an edge is reported once, not once per segment.
    let corner = CutPath::polyline(&[p(0.0, -1.0), p(0.5, 0.0), p(1.0, -1.0)]).unwrap();
    let c = corner.crossings(&p(0.0, 0.0), &p(1.0, 0.0));
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(
        c[0].crossing.kind,
        CrossingKind::Touch,
        "the corner comes back to its side"
    );
    let through = CutPath::polyline(&[p(0.0, -1.0), p(0.5, 0.0), p(1.0, 1.0)]).unwrap();
    let c = through.crossings(&p(0.0, 0.0), &p(1.0, 0.0));
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].crossing.kind, CrossingKind::Transversal);
}

#[test]
fn a_self_intersecting_cubic_crosses_one_segment_three_times() {
    // Control points crossed over make a loop; x(t) rises, falls, rises again, so the
    // vertical segment x = 0.55 through the loop is crossed three times.
    let seg = CubicBezier::new(p(0.0, 0.0), p(1.5, 1.0), p(-0.5, 1.0), p(1.0, 0.0))
        .unwrap()
        .segment()
        .unwrap();
    let c = seg.crossings(&p(0.55, -1.0), &p(0.55, 2.0));
    assert_eq!(c.len(), 3, "{c:?}");
    for w in c.windows(2) {
        assert!(w[0].t < w[1].t);
    }
    for x in &c {
        assert!((x.point.x - 0.55).abs() < 1e-15);
        assert_eq!(x.kind, CrossingKind::Transversal);
    }
}

#[test]
fn a_path_along_an_edge_reports_its_overlap() {
    let path = CutPath::polyline(&[p(-1.0, 0.0), p(2.0, 0.0)]).unwrap();
    let c = path.crossings(&p(0.0, 0.0), &p(1.0, 0.0));
    let kinds: Vec<_> = c.iter().map(|c| c.crossing.kind).collect();
    assert_eq!(
        kinds,
        vec![CrossingKind::OverlapStart, CrossingKind::OverlapEnd]
    );
    assert_eq!(
        (c[0].crossing.at_end, c[1].crossing.at_end),
        (Some(0), Some(1))
    );
}

#[test]
fn max_curvature_is_found() {
    // y = x^2 as a quadratic Bézier from (-1, 1) to (1, 1): curvature peaks at the vertex.
    let seg = Segment::bezier(&[p(-1.0, 1.0), p(0.0, -1.0), p(1.0, 1.0)]).unwrap();
    let (t, k) = seg.max_curvature(0.0, 1.0);
    assert!((t - 0.5).abs() < 1e-6);
    assert!(
        (k - 2.0).abs() < 1e-9,
        "curvature of y = x^2 at 0 is 2, got {k}"
    );
}

#[test]
fn flattening_stays_within_its_tolerance() {
    let seg = CubicBezier::new(p(0.0, 0.0), p(0.3, 1.0), p(0.7, -1.0), p(1.0, 0.0))
        .unwrap()
        .segment()
        .unwrap();
    for tol in [1e-2, 1e-4, 1e-6] {
        let poly = seg.flatten(tol);
        for w in poly.windows(2) {
            let ((t0, a), (t1, b)) = (w[0], w[1]);
            for k in 1..10 {
                let q = seg.point(t0 + (t1 - t0) * k as f64 / 10.0);
                let d = (b - a).normalize();
                let dist = ((q - a).x * d.y - (q - a).y * d.x).abs();
                assert!(dist <= tol * 1.01, "tol {tol}: {dist}");
            }
        }
    }
}

#[test]
fn bad_input_names_segment_and_field() {
    let field = |r: incise::Result<CutPath>| match r {
        Err(Error::InvalidField { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(CutPath::cubic(
            p(f64::NAN, 0.0),
            p(0.0, 0.0),
            p(1.0, 1.0),
            p(2.0, 0.0)
        )),
        "points[0]"
    );
    assert_eq!(
        field(CutPath::cubic(
            p(1.0, 1.0),
            p(1.0, 1.0),
            p(1.0, 1.0),
            p(1.0, 1.0)
        )),
        "points"
    );
    assert_eq!(field(CutPath::circle(p(0.0, 0.0), 0.0)), "radius");
    assert_eq!(
        field(CutPath::ellipse(p(0.0, 0.0), [1.0, -1.0], 0.0)),
        "radii[1]"
    );
    assert_eq!(
        field(CutPath::polyline(&[p(1.0, 1.0), p(1.0, 1.0)])),
        "points"
    );
    assert!(
        matches!(RationalBezier::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)], vec![1.0, -0.5, 1.0]),
        Err(Error::InvalidField { field, .. }) if field == "weights[1]")
    );
    assert!(
        matches!(RationalBezier::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)], vec![1.0, f64::INFINITY, 1.0]),
        Err(Error::InvalidField { field, .. }) if field == "weights[1]")
    );
    let a = Piece::Polyline(Polyline::new(&[p(0.0, 0.0), p(1.0, 0.0)]).unwrap());
    let b =
        Piece::Cubic(CubicBezier::new(p(1.0, 0.0), p(2.0, 1.0), p(3.0, 1.0), p(4.0, 0.0)).unwrap());
    let gap = Piece::Circle(Circle::new(p(9.0, 9.0), 1.0).unwrap());
    assert!(CutPath::from_pieces(&[a.clone(), b.clone()]).is_ok());
    assert_eq!(field(CutPath::from_pieces(&[a, b, gap])), "path[2]");
    assert_eq!(field(CutPath::new(vec![])), "path");
}

#[test]
fn clicks_become_a_cubic_in_device_coordinates() {
    let cam = Camera::new(Matrix4::identity(), [800.0, 600.0]).unwrap();
    let path = cam
        .clicks_to_path(&[[0.0, 0.0], [400.0, 300.0], [800.0, 600.0], [800.0, 0.0]])
        .unwrap();
    let s = &path.segments()[0];
    assert_eq!(
        s.points(),
        &[p(-1.0, 1.0), p(0.0, 0.0), p(1.0, -1.0), p(1.0, 1.0)]
    );
    assert!(cam.clicks_to_path(&[[0.0, 0.0]; 3]).is_err());
    assert!(
        cam.clicks_to_path(&[[0.0, f64::NAN], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
            .is_err()
    );
    // A perspective camera looking down -z: points behind it are reported, not used.
    let persp = nalgebra::Perspective3::new(1.0, 1.0, 0.1, 10.0).to_homogeneous();
    let cam = Camera::new(persp, [100.0, 100.0]).unwrap();
    assert!(cam.project(&Point3::new(0.0, 0.0, -1.0)).is_some());
    assert!(cam.project(&Point3::new(0.0, 0.0, 1.0)).is_none());
    assert!(Camera::new(Matrix4::from_element(f64::NAN), [1.0, 1.0]).is_err());
    assert!(Camera::new(Matrix4::identity(), [0.0, 1.0]).is_err());
}

fn point() -> impl Strategy<Value = Point2<f64>> {
    (-2.0f64..2.0, -2.0f64..2.0).prop_map(|(x, y)| p(x, y))
}

fn any_segment() -> impl Strategy<Value = Segment> {
    prop_oneof![
        prop::collection::vec(point(), 4).prop_filter_map("distinct", |v| Segment::bezier(&v).ok()),
        (
            prop::collection::vec(point(), 3),
            prop::collection::vec(0.2f64..5.0, 3)
        )
            .prop_filter_map("valid", |(v, w)| Segment::rational(&v, &w).ok()),
        (
            prop::collection::vec(point(), 4),
            prop::collection::vec(0.2f64..5.0, 4)
        )
            .prop_filter_map("valid", |(v, w)| Segment::rational(&v, &w).ok()),
        prop::collection::vec(point(), 2).prop_filter_map("distinct", |v| Segment::bezier(&v).ok()),
    ]
}

/// Signed distance of q from the line through a, b, in units of length.
fn line_distance(a: &Point2<f64>, b: &Point2<f64>, q: &Point2<f64>) -> f64 {
    let d = b - a;
    (d.x * (q.y - a.y) - d.y * (q.x - a.x)) / d.norm()
}

proptest! {
    #![proptest_config(common::config(512))]

    /// Every reported crossing lies on the curve and on the segment to 1e-12 of the scene
    /// size, and dense sampling finds no sign change inside the segment that was missed.
    #[test]
    fn crossings_are_exact_and_complete(seg in any_segment(), a in point(), b in point()) {
        prop_assume!((b - a).norm() > 1e-3);
        let scale = 4.0;
        let crossings = seg.crossings(&a, &b);
        for c in &crossings {
            prop_assert!((0.0..=1.0).contains(&c.t) && (0.0..=1.0).contains(&c.s));
            let on_curve = (seg.point(c.t) - c.point).norm();
            prop_assert!(on_curve <= 1e-12 * scale, "off the curve by {on_curve}");
            let q = a + (b - a) * c.s;
            prop_assert!((q - c.point).norm() <= 1e-12 * scale, "off the segment by {}", (q - c.point).norm());
        }
        const N: usize = 2000;
        let mut prev = (0.0, seg.point(0.0));
        for k in 1..=N {
            let t = k as f64 / N as f64;
            let q = seg.point(t);
            let (f0, f1) = (line_distance(&a, &b, &prev.1), line_distance(&a, &b, &q));
            if f0 * f1 < 0.0 && f0.abs() > 1e-9 && f1.abs() > 1e-9 {
                // Where the chord crosses the line, and whether that is well inside the segment.
                let x = prev.1 + (q - prev.1) * (f0 / (f0 - f1));
                let s = (x - a).dot(&(b - a)) / (b - a).norm_squared();
                if s > 1e-3 && s < 1.0 - 1e-3 {
                    prop_assert!(
                        crossings.iter().any(|c| c.t >= prev.0 - 1e-9 && c.t <= t + 1e-9 && c.kind == CrossingKind::Transversal),
                        "missed a crossing in [{}, {t}]: {crossings:?}", prev.0
                    );
                }
            }
            prev = (t, q);
        }
    }

    /// The path's cull by piece boxes drops no crossing.
    #[test]
    fn the_path_cull_drops_nothing(seg in any_segment(), a in point(), b in point()) {
        prop_assume!((b - a).norm() > 1e-3);
        let path = CutPath::new(vec![seg]).unwrap();
        let via_path: Vec<f64> = path.crossings(&a, &b).iter().map(|c| c.crossing.t).collect();
        let direct: Vec<f64> = seg.crossings(&a, &b).iter().map(|c| c.t).collect();
        prop_assert_eq!(via_path, direct);
    }

    /// Circles of any size: points on the circle, exactly closed.
    #[test]
    fn circles_are_circular(cx in -1e3f64..1e3, cy in -1e3f64..1e3, r in 1e-6f64..1e3) {
        let c = p(cx, cy);
        let path = CutPath::circle(c, r).unwrap();
        prop_assert!(path.is_closed());
        for s in path.segments() {
            for k in 0..=16 {
                let d = (s.point(k as f64 / 16.0) - c).norm();
                prop_assert!((d - r).abs() <= 4.0 * f64::EPSILON * (r + cx.abs() + cy.abs()));
            }
        }
    }
}

#[test]
fn stored_and_hand_built_shapes_are_validated_too() {
    // Public fields and serde cannot smuggle in what the constructors refuse.
    let bad = Piece::Circle(Circle {
        center: p(0.0, 0.0),
        radius: -1.0,
    });
    assert!(CutPath::from_pieces(&[bad]).is_err());
    let flat = Piece::Polyline(Polyline {
        points: vec![p(1.0, 1.0), p(1.0, 1.0)],
    });
    assert!(CutPath::from_pieces(&[flat]).is_err());
    assert!(serde_json::from_str::<Segment>(r#"{"points": [[0, 0]], "weights": [1]}"#).is_err());
    assert!(
        serde_json::from_str::<Segment>(r#"{"points": [[0, 0], [1, 1]], "weights": [1, -1]}"#)
            .is_err()
    );
    assert!(serde_json::from_str::<CutPath>(r#"{"segments": []}"#).is_err());
    let path = CutPath::circle(p(0.5, 0.5), 0.2).unwrap();
    let back: CutPath = serde_json::from_str(&serde_json::to_string(&path).unwrap()).unwrap();
    assert_eq!(back, path);
}
