//! Triangulation of the primitives, for tests against a shape's own mesh and for
//! viewers. Every vertex of a curved surface lies on the primitive's surface exactly
//! (up to rounding), so the mesh is inscribed.

use std::f64::consts::{FRAC_PI_2, TAU};

use super::{BoxFace, Mesh, MeshOptions, NormalMode, Shape};
use crate::error::{Error, Result, Source};

/// Smallest useful resolution: 3 segments around (a triangular prism).
const MIN_RESOLUTION: usize = 3;
/// Largest resolution, so that a mesh stays well under [`super::MAX_MESH_TRIANGLES`].
const MAX_RESOLUTION: usize = 400;

/// A closed mesh of `shape` with `normals`: a box's faces split into `resolution` x
/// `resolution` squares (two triangles each); a cylinder or beam with `resolution`
/// segments around, one band along the axis and fan caps; a sphere with `resolution`
/// segments around and `resolution / 2` (at least 2) bands from pole to pole; a capsule
/// the same with a band for its side; a mesh is returned as it is. `resolution` in
/// [3, 400].
pub fn to_mesh(shape: &Shape, resolution: usize, normals: NormalMode) -> Result<Mesh> {
    if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution) {
        return Err(Error::input(
            Source::Api,
            "resolution",
            format!("must be in [{MIN_RESOLUTION}, {MAX_RESOLUTION}], got {resolution}"),
        ));
    }
    shape.validate()?;
    let n = resolution;
    let mut v: Vec<[f64; 3]> = Vec::new();
    let mut t: Vec<[u32; 3]> = Vec::new();
    match shape {
        Shape::Box { half_extents: h } => {
            // One coordinate table per axis, so that vertices shared by two faces are
            // computed the same way and weld exactly; exactly -h and +h at the ends.
            let coord: Vec<Vec<f64>> = (0..3)
                .map(|a| {
                    (0..=n)
                        .map(|i| match i {
                            0 => -h[a],
                            _ if i == n => h[a],
                            _ => h[a] * ((2 * i) as f64 - n as f64) / n as f64,
                        })
                        .collect()
                })
                .collect();
            for face in BoxFace::ALL {
                let (a, s) = face.axis_sign();
                let (iu, iv) = face.uv_axes();
                let base = v.len() as u32;
                for j in 0..=n {
                    for i in 0..=n {
                        let mut p = [0.0; 3];
                        p[a] = s * h[a];
                        p[iu] = coord[iu][i];
                        p[iv] = coord[iv][j];
                        v.push(p);
                    }
                }
                let id = |i: usize, j: usize| base + (j * (n + 1) + i) as u32;
                for j in 0..n {
                    for i in 0..n {
                        // Counter-clockwise in (u, v): normal e_u x e_v, outward.
                        t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                        t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
                    }
                }
            }
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => axial(&mut v, &mut t, *radius, &[-half_height, *half_height], n),
        Shape::Beam { radius, length } => {
            axial(&mut v, &mut t, *radius, &[-0.5 * length, 0.5 * length], n);
            // (a, b, c) -> (c, a, b) is a proper rotation taking the z axis to x.
            for p in v.iter_mut() {
                *p = [p[2], p[0], p[1]];
            }
        }
        Shape::Sphere { radius } => {
            let bands = (n / 2).max(2);
            dome_rings(&mut v, &mut t, *radius, 0.0, bands, n);
        }
        Shape::Capsule {
            radius,
            half_height,
        } => {
            let bands = (n / 4).max(1);
            dome_rings(&mut v, &mut t, *radius, *half_height, 2 * bands, n);
        }
        Shape::Mesh(m) => return Ok(m.with_normals(normals)),
    }
    let options = MeshOptions {
        scale: [1.0; 3],
        normals,
    };
    let (mesh, repairs) = Mesh::from_triangles(v, t, &options, &Source::Api)?;
    // The construction is closed and outward by design; a repair would be a bug here.
    if !repairs.is_empty() {
        return Err(Error::Internal(format!(
            "to_mesh({}) needed repairs: {repairs:?}",
            shape.kind()
        )));
    }
    Ok(mesh)
}

/// A closed cylinder around z from z = ends[0] to ends[1]: `n` segments, fan caps.
fn axial(v: &mut Vec<[f64; 3]>, t: &mut Vec<[u32; 3]>, radius: f64, ends: &[f64; 2], n: usize) {
    let ring: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            (radius * a.cos(), radius * a.sin())
        })
        .collect();
    let bottom = v.len() as u32;
    v.extend(ring.iter().map(|&(x, y)| [x, y, ends[0]]));
    let top = v.len() as u32;
    v.extend(ring.iter().map(|&(x, y)| [x, y, ends[1]]));
    let c_bottom = v.len() as u32;
    v.push([0.0, 0.0, ends[0]]);
    let c_top = v.len() as u32;
    v.push([0.0, 0.0, ends[1]]);
    for k in 0..n as u32 {
        let k1 = (k + 1) % n as u32;
        t.push([bottom + k, bottom + k1, top + k1]);
        t.push([bottom + k, top + k1, top + k]);
        t.push([c_top, top + k, top + k1]);
        t.push([c_bottom, bottom + k1, bottom + k]);
    }
}

/// A sphere of `radius` split at its equator and the halves moved to z = +-half (a
/// capsule; half = 0 for a sphere): `bands` latitude bands pole to pole (even for a
/// capsule, so that the equator is a ring), `n` segments around.
fn dome_rings(
    v: &mut Vec<[f64; 3]>,
    t: &mut Vec<[u32; 3]>,
    radius: f64,
    half: f64,
    bands: usize,
    n: usize,
) {
    let around: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .collect();
    let south = v.len() as u32;
    v.push([0.0, 0.0, -radius - half]);
    // Rings from south to north; a capsule gets its equator ring twice (z = -half and
    // +half), the side band between them.
    let mut rings: Vec<u32> = Vec::new();
    for i in 1..bands {
        let el = -FRAC_PI_2 + std::f64::consts::PI * i as f64 / bands as f64;
        let (ce, se) = (el.cos(), el.sin());
        let zs: Vec<f64> = if half > 0.0 && 2 * i == bands {
            vec![-half, half]
        } else if 2 * i < bands {
            vec![radius * se - half]
        } else {
            vec![radius * se + half]
        };
        for z in zs {
            rings.push(v.len() as u32);
            v.extend(
                around
                    .iter()
                    .map(|&(c, s)| [radius * ce * c, radius * ce * s, z]),
            );
        }
    }
    if half > 0.0 && bands == 1 {
        unreachable!("a capsule has an even number of bands");
    }
    let north = v.len() as u32;
    v.push([0.0, 0.0, radius + half]);
    let n32 = n as u32;
    let first = rings[0];
    for k in 0..n32 {
        t.push([south, first + (k + 1) % n32, first + k]);
    }
    for w in rings.windows(2) {
        let (a, b) = (w[0], w[1]);
        for k in 0..n32 {
            let k1 = (k + 1) % n32;
            t.push([a + k, a + k1, b + k1]);
            t.push([a + k, b + k1, b + k]);
        }
    }
    let last = *rings.last().expect("at least one ring");
    for k in 0..n32 {
        t.push([north, last + k, last + (k + 1) % n32]);
    }
}
