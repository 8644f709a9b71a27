//! Moving records by an affine transform (`instance` placement, unit and
//! axis changes).
//!
//! Flat records (polygons, vertex tables, faces) take any invertible affine
//! map. Curved primitives keep their circular cross-sections only under a
//! similarity (rotation, reflection, uniform scale, translation), so for them
//! any other map is an error rather than a silently wrong shape.
//!
//! A reflection turns anticlockwise loops clockwise. To keep each surface's
//! front on the same physical side, as Radiance's `xform` does for a
//! mirroring transform, polygon loops and mesh faces are reversed, and a
//! torus's axis is negated so its sweep still runs anticlockwise about it.

use crate::record::*;
use glam::{DMat3, DMat4, DVec3};
use std::fmt;

/// Why a record cannot be transformed.
#[derive(Debug, Clone, PartialEq)]
pub enum TransformError {
    /// The matrix has no inverse or is not finite.
    Singular,
    /// The last row is not `0 0 0 1`.
    NotAffine,
    /// A curved primitive under a map that is not a similarity.
    NonUniform {
        /// The primitive's keyword.
        kind: &'static str,
    },
}

impl fmt::Display for TransformError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TransformError::Singular => f.write_str("the transform is singular or not finite"),
            TransformError::NotAffine => f.write_str("the transform is not affine (last row is not 0 0 0 1)"),
            TransformError::NonUniform { kind } => write!(
                f,
                "a {kind} can only be rotated, mirrored, moved and scaled uniformly, but the transform scales non-uniformly or shears"
            ),
        }
    }
}

impl std::error::Error for TransformError {}

/// Relative tolerance for "uniform": columns of the linear part orthogonal
/// and of equal length to this fraction of their length.
const SIMILARITY_TOL: f64 = 1e-9;

/// The scale factor of a similarity, or `None` for any other linear map.
pub fn similarity_scale(m: &DMat3) -> Option<f64> {
    let c = [m.x_axis, m.y_axis, m.z_axis];
    let l = [c[0].length(), c[1].length(), c[2].length()];
    let s = (l[0] + l[1] + l[2]) / 3.0;
    if s.is_nan() || s <= 0.0 || !s.is_finite() {
        return None;
    }
    let ok_len = l.iter().all(|&x| (x - s).abs() <= SIMILARITY_TOL * s);
    let ok_ortho = (c[0].dot(c[1]).abs() <= SIMILARITY_TOL * s * s)
        && (c[0].dot(c[2]).abs() <= SIMILARITY_TOL * s * s)
        && (c[1].dot(c[2]).abs() <= SIMILARITY_TOL * s * s);
    (ok_len && ok_ortho).then_some(s)
}

fn reversed(l: &[DVec3]) -> Vec<DVec3> {
    let mut v = l.to_vec();
    super::reverse_loop(&mut v);
    v
}

/// The record moved by `m`: points by the affine map, directions by its
/// linear part, radii by the scale of a similarity, normals by the inverse
/// transpose. Comments, header and context records come back unchanged;
/// an instance's matrix is composed (`m` after it).
pub fn transform_record(r: &Record, m: &DMat4) -> Result<Record, TransformError> {
    let cols = m.to_cols_array();
    if cols.iter().any(|x| !x.is_finite()) {
        return Err(TransformError::Singular);
    }
    if m.row(3) != glam::DVec4::new(0.0, 0.0, 0.0, 1.0) {
        return Err(TransformError::NotAffine);
    }
    let lin = DMat3::from_mat4(*m);
    let det = lin.determinant();
    if det == 0.0 || !det.is_finite() {
        return Err(TransformError::Singular);
    }
    let mirror = det < 0.0;
    let pt = |p: DVec3| m.transform_point3(p);
    let dir = |d: DVec3| lin * d;
    let scale =
        |kind: &'static str| similarity_scale(&lin).ok_or(TransformError::NonUniform { kind });
    Ok(match r {
        Record::Polygon(p) => {
            let map = |l: &Vec<DVec3>| -> Vec<DVec3> {
                let v: Vec<DVec3> = l.iter().map(|&q| pt(q)).collect();
                if mirror {
                    reversed(&v)
                } else {
                    v
                }
            };
            Record::Polygon(Polygon {
                outer: map(&p.outer),
                holes: p.holes.iter().map(map).collect(),
            })
        }
        Record::Sphere(s) => Record::Sphere(Sphere {
            centre: pt(s.centre),
            radius: s.radius * scale("sphere")?,
        }),
        Record::Cylinder(c) => Record::Cylinder(Cylinder {
            p0: pt(c.p0),
            p1: pt(c.p1),
            radius: c.radius * scale("cylinder")?,
            capped: c.capped,
        }),
        Record::Reducer(c) => {
            let s = scale("reducer")?;
            Record::Reducer(Reducer {
                p0: pt(c.p0),
                r0: c.r0 * s,
                p1: pt(c.p1),
                r1: c.r1 * s,
                capped: c.capped,
            })
        }
        Record::Torus(t) => {
            let s = scale("torus")?;
            let axis = dir(t.axis);
            Record::Torus(Torus {
                centre: pt(t.centre),
                axis: if mirror { -axis } else { axis },
                start: dir(t.start),
                bend_radius: t.bend_radius * s,
                pipe_radius: t.pipe_radius * s,
                sweep_deg: t.sweep_deg,
                capped: t.capped,
            })
        }
        Record::Disc(d) => {
            let s = scale("disc")?;
            Record::Disc(Disc {
                centre: pt(d.centre),
                // Under a similarity the inverse transpose is the map itself
                // over s^2, so mapping the normal keeps the same physical side.
                normal: dir(d.normal),
                radius: d.radius * s,
                inner_radius: d.inner_radius * s,
            })
        }
        Record::Vertices(v) => {
            let inv_t = lin.inverse().transpose();
            Record::Vertices(Vertices {
                positions: v.positions.iter().map(|&p| pt(p)).collect(),
                normals: v.normals.as_ref().map(|ns| {
                    ns.iter()
                        .map(|&n| {
                            let t = inv_t * n;
                            let l = t.length();
                            if l > 0.0 {
                                t * (n.length() / l)
                            } else {
                                t
                            }
                        })
                        .collect()
                }),
                uvs: v.uvs.clone(),
            })
        }
        Record::Face(f) => {
            let mut idx = f.indices.clone();
            if mirror && idx.len() > 1 {
                idx[1..].reverse();
            }
            Record::Face(Face { indices: idx })
        }
        Record::Instance(i) => {
            Record::Instance(Instance::from_dmat4(i.name.clone(), &(*m * i.to_dmat4())))
        }
        other => other.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::newell_normal;

    fn square() -> Polygon {
        Polygon {
            outer: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
            holes: vec![],
        }
    }

    #[test]
    fn mirroring_keeps_the_front_side() {
        let m = DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0));
        let Record::Polygon(p) = transform_record(&Record::Polygon(square()), &m).unwrap() else {
            panic!()
        };
        assert!(newell_normal(&p.outer).z > 0.0);
        assert_eq!(p.outer[0], DVec3::ZERO);
        assert_eq!(p.outer[1], DVec3::new(0.0, 1.0, 0.0));
        let f = transform_record(
            &Record::Face(Face {
                indices: vec![0, 1, 2],
            }),
            &m,
        )
        .unwrap();
        assert_eq!(
            f,
            Record::Face(Face {
                indices: vec![0, 2, 1]
            })
        );
    }

    #[test]
    fn curved_primitives_need_uniform_scale() {
        let s = Record::Sphere(Sphere {
            centre: DVec3::X,
            radius: 2.0,
        });
        let m = DMat4::from_scale_rotation_translation(
            DVec3::splat(3.0),
            glam::DQuat::from_rotation_z(0.3),
            DVec3::new(0.0, 0.0, 5.0),
        );
        let Record::Sphere(t) = transform_record(&s, &m).unwrap() else {
            panic!()
        };
        assert!((t.radius - 6.0).abs() < 1e-12);
        assert!(
            (t.centre - DVec3::new(3.0 * 0.3f64.cos(), 3.0 * 0.3f64.sin(), 5.0)).length() < 1e-12
        );
        let squash = DMat4::from_scale(DVec3::new(1.0, 1.0, 2.0));
        assert_eq!(
            transform_record(&s, &squash),
            Err(TransformError::NonUniform { kind: "sphere" })
        );
        // Flat records take it.
        assert!(transform_record(&Record::Polygon(square()), &squash).is_ok());
        assert_eq!(
            transform_record(&s, &DMat4::ZERO),
            Err(TransformError::NotAffine)
        );
        assert_eq!(
            transform_record(&s, &DMat4::from_scale(DVec3::new(1.0, 0.0, 1.0))),
            Err(TransformError::Singular)
        );
    }

    #[test]
    fn mirrored_torus_sweeps_the_same_arc() {
        let t = Torus {
            centre: DVec3::ZERO,
            axis: DVec3::Z,
            start: DVec3::X,
            bend_radius: 1.0,
            pipe_radius: 0.1,
            sweep_deg: 90.0,
            capped: false,
        };
        // Mirror in y: the arc from +x to +y becomes the arc from +x to -y.
        let m = DMat4::from_scale(DVec3::new(1.0, -1.0, 1.0));
        let Record::Torus(u) = transform_record(&Record::Torus(t), &m).unwrap() else {
            panic!()
        };
        assert_eq!(u.start, DVec3::X);
        // Anticlockwise about -z from +x goes to -y.
        let end = glam::DQuat::from_axis_angle(u.axis.normalize(), 90f64.to_radians()) * u.start;
        assert!((end - DVec3::new(0.0, -1.0, 0.0)).length() < 1e-12);
    }

    #[test]
    fn instances_compose() {
        let i = Instance::from_dmat4("tree", &DMat4::from_translation(DVec3::X));
        let m = DMat4::from_scale(DVec3::splat(2.0));
        let Record::Instance(j) = transform_record(&Record::Instance(i), &m).unwrap() else {
            panic!()
        };
        assert_eq!(
            j.to_dmat4().transform_point3(DVec3::ZERO),
            DVec3::new(2.0, 0.0, 0.0)
        );
        let c = Record::Comment(" x".into());
        assert_eq!(transform_record(&c, &m).unwrap(), c);
    }
}
