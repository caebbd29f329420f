//! Triangle meshes: reading (STL binary and ASCII through `stl_io`, Wavefront OBJ
//! through `tobj`), welding, validation with named repairs, and surface normals.
//!
//! What a mesh must be: a closed (watertight) 2-manifold surface. Validation, in order:
//! 1. vertices equal bit for bit after scaling are welded (STL repeats a shared vertex
//!    with identical coordinates; no tolerance welding, which could merge distinct
//!    features);
//! 2. degenerate triangles (a repeated vertex, or area below 1e-12 of the bounding box
//!    diagonal squared) are removed: [`Repair::DegenerateRemoved`];
//! 3. every edge must be shared by exactly two triangles: an edge of one triangle is a
//!    hole, of three or more a non-manifold edge; both are refused with the edge's
//!    vertices and the triangles (numbered as in the file, from 0) named;
//! 4. orientation is made consistent by propagation across edges from each connected
//!    component's first triangle: [`Repair::OrientationFixed`]; a surface that cannot be
//!    oriented is refused;
//! 5. each component with negative signed volume (normals pointing in) is flipped:
//!    [`Repair::InsideOut`]. Each component is treated as a solid of its own: a hollow
//!    object modelled as an outer and an inner shell is not supported.
//!
//! Normals: [`NormalMode::Smooth`] (the default) interpolates angle-weighted vertex
//! normals barycentrically, smoothing only across edges whose dihedral angle is below
//! the crease angle (default 30 degrees). Why the default: a mesh that approximates a
//! curved object must give that object's contact normal, which the smoothed normal
//! converges to as the mesh is refined (a facet's normal is off by up to half the angle
//! between facets); across a sharp edge (a box's) smoothing would be wrong, and the
//! crease keeps the faces' own normals there. [`NormalMode::Face`] gives facet normals.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::{SharedShape, TriMesh, TriMeshFlags};

use super::SurfaceGeometry;
use crate::error::{Error, Result, Source};

/// Largest mesh file read (bytes): 64 MiB, about 1.3 million binary STL triangles.
pub const MAX_MESH_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Largest number of triangles a mesh may have: 10^6.
pub const MAX_MESH_TRIANGLES: usize = 1_000_000;

/// How the normal at a mesh surface point is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalMode {
    /// The facet's normal.
    Face,
    /// Angle-weighted vertex normals interpolated barycentrically, each vertex normal
    /// gathered only from the triangles around it whose normal is within
    /// `crease_angle` (rad) of the triangle's own.
    Smooth {
        /// Largest angle (rad) between facet normals smoothed across.
        crease_angle: f64,
    },
}

/// The default crease angle of smoothed normals: 30 degrees. A cylinder or sphere
/// tessellated with 13 or more segments around is smoothed; a box's 90 degree edges are not.
pub const DEFAULT_CREASE_ANGLE: f64 = std::f64::consts::PI / 6.0;

impl Default for NormalMode {
    fn default() -> Self {
        NormalMode::Smooth {
            crease_angle: DEFAULT_CREASE_ANGLE,
        }
    }
}

/// How a mesh is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// Factor from file units to m along x, y, z of O (e.g. 0.001 for a mesh in mm);
    /// each positive and finite.
    pub scale: [f64; 3],
    /// How normals are computed.
    pub normals: NormalMode,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            scale: [1.0; 3],
            normals: NormalMode::default(),
        }
    }
}

impl MeshOptions {
    /// Uniform scale `s`, default normals.
    pub fn scaled(s: f64) -> Self {
        MeshOptions {
            scale: [s; 3],
            ..Default::default()
        }
    }
}

/// A repair made while validating a mesh; the caller may print them (`Display`).
/// Triangle numbers are those of the file (or of the input list), from 0.
#[derive(Debug, Clone, PartialEq)]
pub enum Repair {
    /// Degenerate (zero-area) triangles removed.
    DegenerateRemoved {
        /// Triangles removed.
        count: usize,
        /// The first of them.
        first: usize,
    },
    /// Triangles flipped to agree with their neighbours' orientation.
    OrientationFixed {
        /// Connected component, from 0.
        component: usize,
        /// Triangles flipped.
        flipped: usize,
        /// The first of them.
        first: usize,
    },
    /// A connected component whose normals all pointed inward, flipped whole.
    InsideOut {
        /// Connected component, from 0.
        component: usize,
        /// Its triangles.
        triangles: usize,
    },
}

impl std::fmt::Display for Repair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Repair::DegenerateRemoved { count, first } => write!(
                f,
                "removed {count} degenerate (zero-area) triangle(s), the first triangle {first}"
            ),
            Repair::OrientationFixed {
                component,
                flipped,
                first,
            } => write!(
                f,
                "orientation fixed: {flipped} triangle(s) of component {component} flipped to agree with their neighbours, the first triangle {first}"
            ),
            Repair::InsideOut {
                component,
                triangles,
            } => write!(
                f,
                "inside-out component {component} ({triangles} triangles, negative volume) flipped to outward normals"
            ),
        }
    }
}

/// A validated closed triangle mesh in O (m), outward oriented. Build with
/// [`read_mesh`] or [`Mesh::from_triangles`].
#[derive(Clone)]
pub struct Mesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
    /// Outward unit facet normals.
    face_normals: Vec<Vector3<f64>>,
    /// Outward unit normals at each triangle's corners (smoothed or facet).
    corner_normals: Vec<[Vector3<f64>; 3]>,
    areas: Vec<f64>,
    normals: NormalMode,
    half_size: f64,
    volume: f64,
    /// The same triangles for parry's queries (oriented: pseudo-normals computed, so
    /// that inside/outside is known).
    parry: SharedShape,
}

impl std::fmt::Debug for Mesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mesh")
            .field("vertices", &self.vertices.len())
            .field("triangles", &self.triangles.len())
            .field("normals", &self.normals)
            .field("volume", &self.volume)
            .finish()
    }
}

fn err(origin: &Source, message: String) -> Error {
    Error::input(origin.clone(), "mesh", message)
}

fn fmt_p(p: &Point3<f64>) -> String {
    format!("({:.6}, {:.6}, {:.6})", p.x, p.y, p.z)
}

/// Read a mesh file: `.stl` (binary or ASCII) or `.obj` (case-insensitive), at most
/// [`MAX_MESH_FILE_BYTES`] and [`MAX_MESH_TRIANGLES`], then validate it as
/// [`Mesh::from_triangles`] does. Errors name the file.
pub fn read_mesh(path: &Path, options: &MeshOptions) -> Result<(Mesh, Vec<Repair>)> {
    let origin = Source::File(path.to_path_buf());
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    // The project's one reader: regular files only (a FIFO or /dev/zero is refused
    // before it is opened), at most the mesh cap.
    let bytes = crate::fsio::read_bytes_capped(path, MAX_MESH_FILE_BYTES).map_err(|e| match e {
        Error::Io { file, message } if message.starts_with("is larger than") => err(
            &Source::File(file),
            format!("the file is larger than the cap of {MAX_MESH_FILE_BYTES} bytes (64 MiB)"),
        ),
        other => other,
    })?;
    if bytes.is_empty() {
        return Err(err(&origin, "the file is empty".into()));
    }
    let (vertices, triangles) = match ext.as_str() {
        "stl" => read_stl(&bytes, &origin)?,
        "obj" => read_obj(&bytes, &origin)?,
        _ => {
            return Err(err(
                &origin,
                format!("unknown mesh format '.{ext}': use .stl (binary or ASCII) or .obj"),
            ));
        }
    };
    Mesh::from_triangles(vertices, triangles, options, &origin)
}

fn read_stl(bytes: &[u8], origin: &Source) -> Result<Soup> {
    let mut cursor = std::io::Cursor::new(bytes);
    let m = stl_io::read_stl(&mut cursor)
        .map_err(|e| err(origin, format!("not a readable STL mesh: {e}")))?;
    if m.faces.len() > MAX_MESH_TRIANGLES {
        return Err(too_many(origin, m.faces.len()));
    }
    let vertices = m
        .vertices
        .iter()
        .map(|v| v.0.map(f64::from))
        .collect::<Vec<_>>();
    let triangles = m
        .faces
        .iter()
        .map(|t| t.vertices.map(|i| i as u32))
        .collect();
    Ok((vertices, triangles))
}

/// Vertices (file units) and triangles as read, before validation.
type Soup = (Vec<[f64; 3]>, Vec<[u32; 3]>);

fn read_obj(bytes: &[u8], origin: &Source) -> Result<Soup> {
    let mut reader = std::io::BufReader::new(bytes);
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    // Materials are irrelevant to the geometry: never open .mtl files.
    let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| err(origin, format!("not a readable OBJ mesh: {e}")))?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for m in &models {
        let base = vertices.len() as u32;
        let mesh = &m.mesh;
        vertices.extend(mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        triangles.extend(
            mesh.indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
        if triangles.len() > MAX_MESH_TRIANGLES {
            return Err(too_many(origin, triangles.len()));
        }
    }
    Ok((vertices, triangles))
}

fn too_many(origin: &Source, n: usize) -> Error {
    err(
        origin,
        format!("{n} triangles, over the cap of {MAX_MESH_TRIANGLES}"),
    )
}

fn sorted_edge(a: u32, b: u32) -> (u32, u32) {
    if a < b { (a, b) } else { (b, a) }
}

impl Mesh {
    /// Validate a triangle list (vertices in file units, scaled by `options.scale`)
    /// into a closed outward-oriented mesh; the module docs list the checks and
    /// repairs. `origin` names the input in errors.
    pub fn from_triangles(
        vertices: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
        options: &MeshOptions,
        origin: &Source,
    ) -> Result<(Mesh, Vec<Repair>)> {
        for (i, s) in options.scale.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(Error::input(
                    origin.clone(),
                    "scale",
                    format!("component {i} must be positive and finite, got {s}"),
                ));
            }
        }
        if let NormalMode::Smooth { crease_angle } = options.normals
            && !(crease_angle.is_finite() && (0.0..=std::f64::consts::PI).contains(&crease_angle))
        {
            return Err(Error::input(
                origin.clone(),
                "crease_angle",
                format!("must be in [0, pi] rad, got {crease_angle}"),
            ));
        }
        if triangles.is_empty() {
            return Err(err(origin, "the mesh has no triangles".into()));
        }
        if triangles.len() > MAX_MESH_TRIANGLES {
            return Err(too_many(origin, triangles.len()));
        }
        // Weld: equal bit patterns after scaling (+0.0 folds -0.0 into 0.0).
        let mut welded: Vec<Point3<f64>> = Vec::new();
        let mut map_index = Vec::with_capacity(vertices.len());
        let mut seen: HashMap<[u64; 3], u32> = HashMap::new();
        for (i, v) in vertices.iter().enumerate() {
            let p = [
                v[0] * options.scale[0] + 0.0,
                v[1] * options.scale[1] + 0.0,
                v[2] * options.scale[2] + 0.0,
            ];
            if p.iter().any(|c| !c.is_finite()) {
                return Err(err(origin, format!("vertex {i} is not finite: {v:?}")));
            }
            let key = p.map(f64::to_bits);
            let idx = *seen.entry(key).or_insert_with(|| {
                welded.push(Point3::new(p[0], p[1], p[2]));
                (welded.len() - 1) as u32
            });
            map_index.push(idx);
        }
        let (lo, hi) = welded.iter().fold(
            (
                Vector3::repeat(f64::INFINITY),
                Vector3::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
        );
        let diag = (hi - lo).norm();
        let mut tris: Vec<[u32; 3]> = Vec::with_capacity(triangles.len());
        let mut file_index: Vec<usize> = Vec::with_capacity(triangles.len());
        let mut degenerate = 0;
        let mut first_degenerate = 0;
        for (k, t) in triangles.iter().enumerate() {
            let mut w = [0u32; 3];
            for j in 0..3 {
                let i = t[j] as usize;
                if i >= map_index.len() {
                    return Err(err(
                        origin,
                        format!(
                            "triangle {k} refers to vertex {i}, but there are {} vertices",
                            map_index.len()
                        ),
                    ));
                }
                w[j] = map_index[i];
            }
            let [a, b, c] = w.map(|i| welded[i as usize]);
            let twice_area = (b - a).cross(&(c - a)).norm();
            if w[0] == w[1] || w[1] == w[2] || w[0] == w[2] || twice_area <= 2e-12 * diag * diag {
                if degenerate == 0 {
                    first_degenerate = k;
                }
                degenerate += 1;
                continue;
            }
            tris.push(w);
            file_index.push(k);
        }
        let mut repairs = Vec::new();
        if degenerate > 0 {
            repairs.push(Repair::DegenerateRemoved {
                count: degenerate,
                first: first_degenerate,
            });
        }
        if tris.is_empty() {
            return Err(err(
                origin,
                "every triangle is degenerate (zero area)".into(),
            ));
        }
        // Edges: each undirected edge and the triangles using it, in triangle order.
        let mut edges: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
        for (t, tri) in tris.iter().enumerate() {
            for j in 0..3 {
                edges
                    .entry(sorted_edge(tri[j], tri[(j + 1) % 3]))
                    .or_default()
                    .push(t as u32);
            }
        }
        // Scan in triangle order so that the edge named is the same on every run.
        for tri in &tris {
            for j in 0..3 {
                let e = sorted_edge(tri[j], tri[(j + 1) % 3]);
                let users = &edges[&e];
                let (pa, pb) = (fmt_p(&welded[e.0 as usize]), fmt_p(&welded[e.1 as usize]));
                let names: Vec<String> = users
                    .iter()
                    .map(|&t| file_index[t as usize].to_string())
                    .collect();
                if users.len() == 1 {
                    return Err(err(
                        origin,
                        format!(
                            "the mesh has a hole: the edge from {pa} to {pb} m belongs to triangle {} only (a closed surface is needed)",
                            names[0]
                        ),
                    ));
                }
                if users.len() > 2 {
                    return Err(err(
                        origin,
                        format!(
                            "non-manifold edge from {pa} to {pb} m, shared by {} triangles ({})",
                            users.len(),
                            names.join(", ")
                        ),
                    ));
                }
            }
        }
        // Orientation by propagation: flip[t] says whether t is reversed.
        let n = tris.len();
        let mut flip = vec![false; n];
        let mut component = vec![usize::MAX; n];
        let mut n_components = 0;
        let mut queue = std::collections::VecDeque::new();
        let directed = |tri: &[u32; 3], f: bool, j: usize| -> (u32, u32) {
            let (a, b) = (tri[j], tri[(j + 1) % 3]);
            if f { (b, a) } else { (a, b) }
        };
        for seed in 0..n {
            if component[seed] != usize::MAX {
                continue;
            }
            component[seed] = n_components;
            queue.push_back(seed);
            while let Some(t) = queue.pop_front() {
                for j in 0..3 {
                    let (a, b) = directed(&tris[t], flip[t], j);
                    let users = &edges[&sorted_edge(a, b)];
                    let o = if users[0] as usize == t {
                        users[1]
                    } else {
                        users[0]
                    } as usize;
                    // o is consistent with t when it runs the shared edge as (b, a).
                    let runs_ab = (0..3).any(|k| directed(&tris[o], false, k) == (a, b));
                    let want_flip = runs_ab;
                    if component[o] == usize::MAX {
                        component[o] = n_components;
                        flip[o] = want_flip;
                        queue.push_back(o);
                    } else if flip[o] != want_flip {
                        return Err(err(
                            origin,
                            format!(
                                "the surface cannot be oriented consistently (a Moebius-like band) around triangles {} and {}",
                                file_index[t], file_index[o]
                            ),
                        ));
                    }
                }
            }
            n_components += 1;
        }
        let oriented = |t: usize, flip: &[bool]| -> [u32; 3] {
            let [a, b, c] = tris[t];
            if flip[t] { [a, c, b] } else { [a, b, c] }
        };
        let mut volume = vec![0.0; n_components];
        for t in 0..n {
            let [a, b, c] = oriented(t, &flip).map(|i| welded[i as usize].coords - lo);
            volume[component[t]] += a.dot(&b.cross(&c)) / 6.0;
        }
        for (c, v) in volume.iter().enumerate() {
            // NaN-safe: a NaN volume is refused too.
            if v.abs().partial_cmp(&(1e-12 * diag * diag * diag))
                != Some(std::cmp::Ordering::Greater)
            {
                return Err(err(
                    origin,
                    format!(
                        "connected component {c} encloses no volume (a flat or self-cancelling surface)"
                    ),
                ));
            }
        }
        for t in 0..n {
            if volume[component[t]] < 0.0 {
                flip[t] = !flip[t];
            }
        }
        let mut total_volume = 0.0;
        for c in 0..n_components {
            total_volume += volume[c].abs();
            let members: Vec<usize> = (0..n).filter(|&t| component[t] == c).collect();
            let changed: Vec<usize> = members.iter().copied().filter(|&t| flip[t]).collect();
            if changed.len() == members.len() {
                repairs.push(Repair::InsideOut {
                    component: c,
                    triangles: members.len(),
                });
            } else if !changed.is_empty() {
                repairs.push(Repair::OrientationFixed {
                    component: c,
                    flipped: changed.len(),
                    first: file_index[changed[0]],
                });
            }
        }
        let tris: Vec<[u32; 3]> = (0..n).map(|t| oriented(t, &flip)).collect();
        let mesh = Mesh::build(welded, tris, options.normals, total_volume, origin)?;
        Ok((mesh, repairs))
    }

    /// Normals, areas and parry's copy of validated, oriented triangles.
    fn build(
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
        normals: NormalMode,
        volume: f64,
        origin: &Source,
    ) -> Result<Mesh> {
        let mut face_normals = Vec::with_capacity(triangles.len());
        let mut areas = Vec::with_capacity(triangles.len());
        for t in &triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let cr = (b - a).cross(&(c - a));
            areas.push(0.5 * cr.norm());
            face_normals.push(cr.normalize());
        }
        let corner_normals = match normals {
            NormalMode::Face => face_normals.iter().map(|n| [*n; 3]).collect(),
            NormalMode::Smooth { crease_angle } => {
                smooth_normals(&vertices, &triangles, &face_normals, crease_angle)
            }
        };
        let pv: Vec<PVec> = vertices.iter().map(|p| PVec::new(p.x, p.y, p.z)).collect();
        let tm = TriMesh::with_flags(
            pv,
            triangles.clone(),
            TriMeshFlags::HALF_EDGE_TOPOLOGY | TriMeshFlags::ORIENTED,
        )
        .map_err(|e| err(origin, format!("parry refused the mesh: {e:?}")))?;
        let half_size = vertices.iter().fold(0.0f64, |m, p| {
            m.max(p.x.abs()).max(p.y.abs()).max(p.z.abs())
        });
        Ok(Mesh {
            vertices,
            triangles,
            face_normals,
            corner_normals,
            areas,
            normals,
            half_size,
            volume,
            parry: SharedShape::new(tm),
        })
    }

    /// The vertices (m, in O).
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// The triangles, outward oriented (counter-clockwise seen from outside).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Outward unit facet normal of triangle `t`.
    pub fn face_normal(&self, t: usize) -> Vector3<f64> {
        self.face_normals[t]
    }

    /// Area of triangle `t` (m^2).
    pub fn area(&self, t: usize) -> f64 {
        self.areas[t]
    }

    /// Enclosed volume (m^3).
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// Total surface area (m^2).
    pub fn surface_area(&self) -> f64 {
        self.areas.iter().sum()
    }

    /// The normal mode this mesh was built with.
    pub fn normal_mode(&self) -> NormalMode {
        self.normals
    }

    /// The same mesh with another normal mode.
    pub fn with_normals(&self, normals: NormalMode) -> Mesh {
        let mut m = self.clone();
        m.normals = normals;
        m.corner_normals = match normals {
            NormalMode::Face => m.face_normals.iter().map(|n| [*n; 3]).collect(),
            NormalMode::Smooth { crease_angle } => {
                smooth_normals(&m.vertices, &m.triangles, &m.face_normals, crease_angle)
            }
        };
        m
    }

    /// The largest |coordinate| of a vertex (m).
    pub fn size(&self) -> f64 {
        self.half_size
    }

    pub(crate) fn parry(&self) -> &SharedShape {
        &self.parry
    }

    pub(crate) fn trimesh(&self) -> &TriMesh {
        self.parry
            .as_trimesh()
            .expect("a mesh's parry shape is a TriMesh")
    }

    pub(crate) fn check_point(&self, triangle: u32, bary: &[f64; 3]) -> Result<()> {
        let f = "surface point";
        if triangle as usize >= self.triangles.len() {
            return Err(Error::input(
                Source::Api,
                f,
                format!(
                    "triangle {triangle} does not exist (the mesh has {})",
                    self.triangles.len()
                ),
            ));
        }
        let s: f64 = bary.iter().sum();
        if bary.iter().any(|b| !b.is_finite() || *b < -1e-12) || (s - 1.0).abs() > 1e-9 {
            return Err(Error::input(
                Source::Api,
                f,
                format!("barycentric coordinates {bary:?} are not each >= 0 with sum 1"),
            ));
        }
        Ok(())
    }

    /// Position, inward normal and tangent hint at a checked point.
    pub(crate) fn geometry(&self, triangle: u32, bary: &[f64; 3]) -> SurfaceGeometry {
        let t = triangle as usize;
        let [a, b, c] = self.triangles[t].map(|i| self.vertices[i as usize].coords);
        let p = a * bary[0] + b * bary[1] + c * bary[2];
        let cn = &self.corner_normals[t];
        let n = (cn[0] * bary[0] + cn[1] * bary[1] + cn[2] * bary[2]).normalize();
        SurfaceGeometry {
            p_o: p.into(),
            n_in: -n,
            x_hint: Vector3::x(),
        }
    }

    /// The corners of triangle `t` (m, in O).
    pub fn corners(&self, t: usize) -> [Point3<f64>; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }
}

/// Per-corner smoothed normals: for corner (t, v) the sum over triangles s around v
/// with angle(n_s, n_t) <= crease of (corner angle of s at v) n_s, normalised.
fn smooth_normals(
    vertices: &[Point3<f64>],
    triangles: &[[u32; 3]],
    face_normals: &[Vector3<f64>],
    crease: f64,
) -> Vec<[Vector3<f64>; 3]> {
    let mut around: Vec<Vec<(u32, f64)>> = vec![Vec::new(); vertices.len()];
    for (t, tri) in triangles.iter().enumerate() {
        for j in 0..3 {
            let p = vertices[tri[j] as usize];
            let e1 = vertices[tri[(j + 1) % 3] as usize] - p;
            let e2 = vertices[tri[(j + 2) % 3] as usize] - p;
            around[tri[j] as usize].push((t as u32, e1.angle(&e2)));
        }
    }
    let cos_crease = crease.cos();
    triangles
        .iter()
        .enumerate()
        .map(|(t, tri)| {
            let nt = face_normals[t];
            tri.map(|v| {
                let mut sum = Vector3::zeros();
                for &(s, w) in &around[v as usize] {
                    let ns = face_normals[s as usize];
                    // The triangle itself always counts, whatever the rounding.
                    if s as usize == t || ns.dot(&nt) >= cos_crease {
                        sum += ns * w;
                    }
                }
                sum.normalize()
            })
        })
        .collect()
}

/// Where a mesh file named in a URDF or scenario lives: `file` relative to the folder
/// of `relative_to` unless absolute.
pub(crate) fn resolve(relative_to: &Path, file: &str) -> PathBuf {
    let p = Path::new(file);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        relative_to.parent().unwrap_or(Path::new("")).join(p)
    }
}
