//! Writes the test meshes committed in `examples/meshes/`:
//!
//! - `bottle.stl` (binary STL, m): a bottle revolved about the z axis of O from the
//!   profile [`PROFILE`] (radius, height), 96 segments around, a flat bottom at z = 0
//!   and a flat top at z = 0.22 m closed by fans: 4,992 triangles, watertight and
//!   outward-oriented. Body radius 35 mm up to 150 mm, a cosine shoulder to the 13 mm
//!   neck at 190 mm, the neck up to 220 mm.
//! - `box.obj` (Wavefront OBJ, m): a 0.10 x 0.06 x 0.04 m box centred on O, each face
//!   split 3 x 3 (108 triangles), from `graspwell::shape::to_mesh`.
//! - `pen_mm.stl` (ASCII STL, mm): a marker pen, a cylinder of radius 6.4 mm and length
//!   120 mm about the z axis of O, centred, [`PEN_AROUND`] segments around (a vertex
//!   line at every multiple of 2 pi / 64, so at +-90 degrees), one band along the axis
//!   and fan caps: 256 triangles. Used with `scale = 0.001` by
//!   `examples/allegro_pen_mesh.toml`.
//!
//! Run: `cargo run --example make_bottle [-- OUT_DIR]` (default `examples/meshes`).

use std::f64::consts::{PI, TAU};
use std::io::Write;
use std::path::PathBuf;

use graspwell::shape::{NormalMode, Shape, to_mesh};

/// Segments around the axis.
const AROUND: usize = 96;
/// Segments around the pen's axis.
const PEN_AROUND: usize = 64;

/// The bottle's profile: (radius, z) in m, from the bottom rim to the top rim (the
/// centres of the bottom and top discs are added).
fn profile() -> Vec<(f64, f64)> {
    let (r_body, r_neck) = (0.035, 0.013);
    let mut p = Vec::new();
    // Body: 6 rings from z = 0 to 0.15 m.
    for i in 0..6 {
        p.push((r_body, 0.15 * i as f64 / 5.0));
    }
    // Shoulder: r = r_neck + (r_body - r_neck) (1 + cos(pi s)) / 2 over z from 0.15 to
    // 0.19 m, 15 inner rings.
    for i in 1..16 {
        let s = i as f64 / 16.0;
        let r = r_neck + (r_body - r_neck) * 0.5 * (1.0 + (PI * s).cos());
        p.push((r, 0.15 + 0.04 * s));
    }
    // Neck: 5 rings from 0.19 to 0.22 m.
    for i in 0..5 {
        p.push((r_neck, 0.19 + 0.03 * i as f64 / 4.0));
    }
    p
}

fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/meshes"));
    std::fs::create_dir_all(&out)?;

    let prof = profile();
    let ring = |k: usize, (r, z): (f64, f64)| {
        let a = TAU * k as f64 / AROUND as f64;
        [(r * a.cos()) as f32, (r * a.sin()) as f32, z as f32]
    };
    let z_top = prof.last().unwrap().1;
    let mut tris = Vec::new();
    let tri = |a: [f32; 3], b: [f32; 3], c: [f32; 3]| {
        let (ax, bx) = (
            [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
        );
        let n = [
            ax[1] * bx[2] - ax[2] * bx[1],
            ax[2] * bx[0] - ax[0] * bx[2],
            ax[0] * bx[1] - ax[1] * bx[0],
        ];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        stl_io::Triangle {
            normal: stl_io::Normal::new([n[0] / l, n[1] / l, n[2] / l]),
            vertices: [
                stl_io::Vertex::new(a),
                stl_io::Vertex::new(b),
                stl_io::Vertex::new(c),
            ],
        }
    };
    for k in 0..AROUND {
        let k1 = (k + 1) % AROUND;
        // Bottom fan, seen from below counter-clockwise (outward normal -z).
        tris.push(tri([0.0, 0.0, 0.0], ring(k1, prof[0]), ring(k, prof[0])));
        for w in prof.windows(2) {
            let (a, b) = (w[0], w[1]);
            tris.push(tri(ring(k, a), ring(k1, a), ring(k1, b)));
            tris.push(tri(ring(k, a), ring(k1, b), ring(k, b)));
        }
        let last = *prof.last().unwrap();
        tris.push(tri([0.0, 0.0, z_top as f32], ring(k, last), ring(k1, last)));
    }
    let mut f = std::fs::File::create(out.join("bottle.stl"))?;
    stl_io::write_stl(&mut f, tris.iter())?;
    println!("bottle.stl: {} triangles", tris.len());

    let b = Shape::cuboid([0.05, 0.03, 0.02]).expect("positive sizes");
    let m = to_mesh(&b, 3, NormalMode::Face).expect("a box meshes");
    let mut obj = std::io::BufWriter::new(std::fs::File::create(out.join("box.obj"))?);
    writeln!(
        obj,
        "# 0.10 x 0.06 x 0.04 m box centred on O, written by examples/make_bottle.rs"
    )?;
    for p in m.vertices() {
        writeln!(obj, "v {} {} {}", p.x, p.y, p.z)?;
    }
    for t in m.triangles() {
        writeln!(obj, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    println!("box.obj: {} triangles", m.triangles().len());

    let pen = Shape::cylinder(6.4, 60.0).expect("positive sizes");
    let m = to_mesh(&pen, PEN_AROUND, NormalMode::Face).expect("a cylinder meshes");
    let mut stl = std::io::BufWriter::new(std::fs::File::create(out.join("pen_mm.stl"))?);
    writeln!(stl, "solid pen_mm")?;
    let v = m.vertices();
    for t in m.triangles() {
        let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
        let n = (b - a).cross(&(c - a)).normalize();
        writeln!(stl, "  facet normal {:e} {:e} {:e}", n.x, n.y, n.z)?;
        writeln!(stl, "    outer loop")?;
        for p in [a, b, c] {
            writeln!(stl, "      vertex {:e} {:e} {:e}", p.x, p.y, p.z)?;
        }
        writeln!(stl, "    endloop")?;
        writeln!(stl, "  endfacet")?;
    }
    writeln!(stl, "endsolid pen_mm")?;
    println!("pen_mm.stl: {} triangles", m.triangles().len());
    Ok(())
}
