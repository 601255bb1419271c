//! Exact image-space ("frustum") grids over one capture's object triangles, with the
//! Möller–Trumbore triangle test and the scanner's closest-hit and shadow queries: every
//! camera ray starts at the camera centre and every shadow ray ends at the projector centre,
//! so a ray can only meet the triangles whose projections (seen from that centre) cover its
//! image point.

use nalgebra::{Matrix3, Point3, Vector3};

/// Barycentric slack: rays through a shared edge hit at least one of its triangles, so
/// shadow rays cannot leak through the cracks of a closed mesh.
const EDGE_SLACK: f32 = 1e-5;
/// Triangles with a corner at or behind this optical depth (metres) of a view do not
/// project to a bounded image region: every ray of that view tests them.
const Z_EPS: f32 = 1e-5;
/// Projections beyond this many pixels from the principal point count as unbounded.
const MAX_PX: f32 = 1e7;
/// Pixels a projected bounding box grows by on each side against rounding.
const MARGIN_PX: f32 = 1.0;
/// Camera grid cell size in pixels.
const CAMERA_CELL_PX: f32 = 4.0;
/// Projector grid cell size in (projector) pixels, before the size cap below.
const PROJECTOR_CELL_PX: f32 = 3.0;
/// Most cells along either side of the projector grid; its cells grow beyond that.
const MAX_GRID_SIDE: f32 = 512.0;
/// A triangle covering more cells than this goes to the everywhere list instead.
const MAX_TRI_CELLS: usize = 4096;
/// Relative slack of the depth bound that ends a cell's scan early, far above rounding.
const DEPTH_SLACK: f32 = 1e-3;

/// A triangle as its first corner and two edges.
#[derive(Debug, Clone, Copy)]
struct Tri {
    v0: Vector3<f32>,
    e1: Vector3<f32>,
    e2: Vector3<f32>,
}

impl Tri {
    fn new([a, b, c]: &[Point3<f32>; 3]) -> Self {
        Self { v0: a.coords, e1: b - a, e2: c - a }
    }

    /// The corners of the region `intersect` accepts (the triangle grown by the slack).
    fn grown_corners(&self) -> [Vector3<f32>; 3] {
        let (lo, hi) = (-EDGE_SLACK, 1.0 + 2.0 * EDGE_SLACK);
        [
            self.v0 + self.e1 * lo + self.e2 * lo,
            self.v0 + self.e1 * hi + self.e2 * lo,
            self.v0 + self.e1 * lo + self.e2 * hi,
        ]
    }
}

/// A ray: origin and unit direction.
#[derive(Debug, Clone, Copy)]
pub struct Ray {
    pub origin: Vector3<f32>,
    pub dir: Vector3<f32>,
}

impl Ray {
    pub fn new(origin: Vector3<f32>, dir: Vector3<f32>) -> Self {
        Self { origin, dir }
    }
}

/// Closest triangle hit: distance along the ray and the triangle's tag and unit normal.
#[derive(Debug, Clone, Copy)]
pub struct TriHit {
    pub t: f32,
    pub tag: u32,
    pub normal: Vector3<f32>,
}

/// A pinhole view: optical frame (z forward) to base frame, centre, and intrinsics.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// Optical frame to base frame.
    pub rotation: Matrix3<f32>,
    pub origin: Vector3<f32>,
    /// (1/fx, 1/fy, cx, cy).
    pinhole: [f32; 4],
    /// Base frame to optical frame.
    to_optical: Matrix3<f32>,
}

impl View {
    pub fn new(rotation: Matrix3<f32>, origin: Vector3<f32>, pinhole: [f32; 4]) -> Self {
        Self { rotation, origin, pinhole, to_optical: rotation.transpose() }
    }

    /// The same view moved to `origin`.
    pub fn moved_to(&self, origin: Vector3<f32>) -> Self {
        Self { origin, ..*self }
    }

    /// Unit base-frame direction of the ray through the centre of pixel `(col, row)`.
    #[inline]
    pub fn ray_dir(&self, col: u32, row: u32) -> Vector3<f32> {
        let [ifx, ify, cx, cy] = self.pinhole;
        let d = Vector3::new((col as f32 - cx) * ifx, (row as f32 - cy) * ify, 1.0);
        self.rotation * d.normalize()
    }

    /// Image coordinates (pixel centres at integers) and optical depth of a base-frame point.
    #[inline]
    fn project(&self, p: &Vector3<f32>) -> (f32, f32, f32) {
        let q = self.to_optical * (p - self.origin);
        let [ifx, ify, cx, cy] = self.pinhole;
        (q.x / (q.z * ifx) + cx, q.y / (q.z * ify) + cy, q.z)
    }
}

/// A triangle as `intersect_from` takes it for rays from one fixed origin: the parts of the
/// Möller–Trumbore test that only depend on the origin, computed once (the same floats).
#[derive(Debug, Clone, Copy)]
struct FixedOriginTri {
    e1: Vector3<f32>,
    e2: Vector3<f32>,
    /// origin - v0.
    s: Vector3<f32>,
    /// s x e1.
    q: Vector3<f32>,
    /// e2 . q.
    t_num: f32,
}

impl FixedOriginTri {
    fn new(tri: &Tri, origin: &Vector3<f32>) -> Self {
        let s = origin - tri.v0;
        let q = s.cross(&tri.e1);
        Self { e1: tri.e1, e2: tri.e2, s, q, t_num: tri.e2.dot(&q) }
    }
}

/// A triangle copied into a cell: the triangle, a lower bound of its optical depth in the
/// grid's view (cells are sorted by it) and its index.
#[derive(Debug, Clone, Copy)]
struct Item<T> {
    tri: T,
    depth: f32,
    index: u32,
}

/// Triangle lists per image cell of one view, cell-major (CSR), each cell nearest first.
#[derive(Debug)]
struct Grid<T> {
    view: View,
    /// Image coordinates of the grid's corner and cells per pixel.
    x0: f32,
    y0: f32,
    per_px: f32,
    cols: usize,
    rows: usize,
    /// Cell `c` holds `items[cell_start[c]..cell_start[c + 1]]`.
    cell_start: Vec<u32>,
    items: Vec<Item<T>>,
    /// Triangles every ray of the view tests.
    everywhere: Vec<Item<T>>,
}

/// A triangle's projection: its grown bounding box in pixels and its least optical depth.
#[derive(Debug, Clone, Copy)]
struct Footprint {
    lo: [f32; 2],
    hi: [f32; 2],
    depth: f32,
}

/// The footprint of `tri` in `view`, `None` when it has no bounded projection.
fn footprint(view: &View, tri: &Tri) -> Option<Footprint> {
    let mut f = Footprint { lo: [f32::INFINITY; 2], hi: [f32::NEG_INFINITY; 2], depth: f32::INFINITY };
    for corner in tri.grown_corners() {
        let (u, v, z) = view.project(&corner);
        if !(z > Z_EPS && u.abs() < MAX_PX && v.abs() < MAX_PX) {
            return None;
        }
        f.lo = [f.lo[0].min(u), f.lo[1].min(v)];
        f.hi = [f.hi[0].max(u), f.hi[1].max(v)];
        f.depth = f.depth.min(z);
    }
    f.lo = f.lo.map(|c| c - MARGIN_PX);
    f.hi = f.hi.map(|c| c + MARGIN_PX);
    f.depth -= DEPTH_SLACK * f.depth;
    Some(f)
}

impl<T: Copy> Grid<T> {
    /// The grid of `tris` seen from `view`: over the image `[0, width) x [0, height)` when
    /// `image` is given (rays only pass through pixel centres there), else over the bounding
    /// box of all footprints. Cells hold `make(triangle)`.
    fn build(view: View, tris: &[Tri], image: Option<(u32, u32)>, make: impl Fn(&Tri) -> T) -> Self {
        let footprints: Vec<Option<Footprint>> = tris.iter().map(|tri| footprint(&view, tri)).collect();
        let (lo, hi, cell_px) = match image {
            Some((w, h)) => ([0.0, 0.0], [w as f32 - 1.0, h as f32 - 1.0], CAMERA_CELL_PX),
            None => {
                let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
                for f in footprints.iter().flatten() {
                    lo = [lo[0].min(f.lo[0]), lo[1].min(f.lo[1])];
                    hi = [hi[0].max(f.hi[0]), hi[1].max(f.hi[1])];
                }
                let side = (hi[0] - lo[0]).max(hi[1] - lo[1]);
                (lo, hi, PROJECTOR_CELL_PX.max(side / MAX_GRID_SIDE))
            }
        };
        let per_px = 1.0 / cell_px;
        let (cols, rows) = if lo[0] <= hi[0] && lo[1] <= hi[1] {
            (((hi[0] - lo[0]) * per_px) as usize + 1, ((hi[1] - lo[1]) * per_px) as usize + 1)
        } else {
            (0, 0)
        };
        let mut grid = Self {
            view,
            x0: lo[0],
            y0: lo[1],
            per_px,
            cols,
            rows,
            cell_start: vec![0; cols * rows + 1],
            items: Vec::new(),
            everywhere: Vec::new(),
        };
        // Cell ranges, nearest triangles first so that a cell's scan can stop early.
        let mut placed: Vec<(f32, u32, [usize; 4])> = Vec::with_capacity(tris.len());
        for (index, f) in footprints.iter().enumerate() {
            let everywhere = |grid: &mut Self| {
                grid.everywhere.push(Item { tri: make(&tris[index]), depth: f32::NEG_INFINITY, index: index as u32 })
            };
            let Some(f) = f else {
                everywhere(&mut grid);
                continue;
            };
            let (a, b) = ([f.lo[0].max(lo[0]), f.lo[1].max(lo[1])], [f.hi[0].min(hi[0]), f.hi[1].min(hi[1])]);
            if !(a[0] <= b[0] && a[1] <= b[1]) {
                continue; // Outside the image: no ray meets it.
            }
            let range = [grid.cell_x(a[0]), grid.cell_x(b[0]), grid.cell_y(a[1]), grid.cell_y(b[1])];
            if (range[1] - range[0] + 1) * (range[3] - range[2] + 1) > MAX_TRI_CELLS {
                everywhere(&mut grid);
                continue;
            }
            placed.push((f.depth, index as u32, range));
        }
        placed.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let cells = |&[c0, c1, r0, r1]: &[usize; 4]| (r0..=r1).flat_map(move |r| (c0..=c1).map(move |c| r * cols + c));
        for (_, _, range) in &placed {
            for cell in cells(range) {
                grid.cell_start[cell + 1] += 1;
            }
        }
        for c in 0..cols * rows {
            grid.cell_start[c + 1] += grid.cell_start[c];
        }
        let Some(&(depth, index, _)) = placed.first() else { return grid };
        let mut cursor = grid.cell_start.clone();
        grid.items =
            vec![Item { tri: make(&tris[index as usize]), depth, index }; grid.cell_start[cols * rows] as usize];
        for &(depth, index, ref range) in &placed {
            let item = Item { tri: make(&tris[index as usize]), depth, index };
            for cell in cells(range) {
                grid.items[cursor[cell] as usize] = item;
                cursor[cell] += 1;
            }
        }
        grid
    }

    /// Column of image coordinate `u` (clamped to the grid; `u` within its bounds).
    #[inline]
    fn cell_x(&self, u: f32) -> usize {
        (((u - self.x0) * self.per_px) as usize).min(self.cols - 1)
    }

    #[inline]
    fn cell_y(&self, v: f32) -> usize {
        (((v - self.y0) * self.per_px) as usize).min(self.rows - 1)
    }

    /// The triangles in the cell containing image point `(u, v)`, empty outside the grid.
    #[inline]
    fn cell(&self, u: f32, v: f32) -> &[Item<T>] {
        let (x, y) = ((u - self.x0) * self.per_px, (v - self.y0) * self.per_px);
        if !(x >= 0.0 && y >= 0.0 && x < self.cols as f32 && y < self.rows as f32) {
            return &[];
        }
        let cell = (y as usize).min(self.rows - 1) * self.cols + (x as usize).min(self.cols - 1);
        &self.items[self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize]
    }
}

/// The object triangles of one capture, gridded for the camera's rays and for the shadow
/// rays to the projector.
#[derive(Debug)]
pub struct FrustumGrid {
    tris: Vec<Tri>,
    tags: Vec<u32>,
    camera: Grid<FixedOriginTri>,
    projector: Grid<Tri>,
}

impl FrustumGrid {
    /// Grids `(corners, tag)` triangles for the pixel rays of `camera` over a
    /// `width x height` image and for segments ending at `projector`'s centre (any
    /// orientation and focal length that see the scene in front work; the camera's do).
    /// Degenerate triangles are kept (they never report a hit).
    pub fn build(
        triangles: &[([Point3<f32>; 3], u32)],
        camera: View,
        width: u32,
        height: u32,
        projector: View,
    ) -> Self {
        let tris: Vec<Tri> = triangles.iter().map(|(corners, _)| Tri::new(corners)).collect();
        let tags = triangles.iter().map(|&(_, tag)| tag).collect();
        let (camera, projector) = rayon::join(
            || Grid::build(camera, &tris, Some((width, height)), |tri| FixedOriginTri::new(tri, &camera.origin)),
            || Grid::build(projector, &tris, None, |tri| *tri),
        );
        Self { tris, tags, camera, projector }
    }

    /// The nearest triangle in `(0, t_hi)` along `ray`, the camera ray through the centre of
    /// pixel `(col, row)` (`View::ray_dir`).
    #[inline]
    pub fn closest(&self, col: u32, row: u32, ray: &Ray, t_hi: f32) -> Option<TriHit> {
        debug_assert_eq!(ray.origin, self.camera.view.origin, "camera rays start at the camera centre");
        let mut best = t_hi;
        let mut hit = None;
        for item in &self.camera.everywhere {
            if let Some(t) = intersect_from(&item.tri, &ray.dir, 0.0, best) {
                best = t;
                hit = Some(item.index);
            }
        }
        // A unit ray reaches optical depth z no sooner than t = z.
        for item in self.camera.cell(col as f32, row as f32) {
            if item.depth > best {
                break;
            }
            if let Some(t) = intersect_from(&item.tri, &ray.dir, 0.0, best) {
                best = t;
                hit = Some(item.index);
            }
        }
        hit.map(|i| {
            let tri = &self.tris[i as usize];
            TriHit { t: best, tag: self.tags[i as usize], normal: tri.e1.cross(&tri.e2).normalize() }
        })
    }

    /// Whether a triangle meets `ray` in `(t_lo, t_hi)`, where the ray runs from `ray.origin`
    /// towards the projector's centre and `t_hi` is at most the distance to it.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_lo: f32, t_hi: f32) -> bool {
        let hits = |items: &[Item<Tri>]| items.iter().any(|item| intersect(&item.tri, ray, t_lo, t_hi).is_some());
        let (u, v, z) = self.projector.view.project(&ray.origin);
        if !(z > Z_EPS && u.is_finite() && v.is_finite()) {
            return self.tris.iter().any(|tri| intersect(tri, ray, t_lo, t_hi).is_some());
        }
        if hits(&self.projector.everywhere) {
            return true;
        }
        // The segment to the projector only gets nearer to it than the origin's depth z.
        self.projector
            .cell(u, v)
            .iter()
            .take_while(|item| item.depth <= z)
            .any(|item| intersect(&item.tri, ray, t_lo, t_hi).is_some())
    }
}

/// Möller–Trumbore; the hit distance if it lies in `(t_lo, t_hi)`.
#[inline]
fn intersect(tri: &Tri, ray: &Ray, t_lo: f32, t_hi: f32) -> Option<f32> {
    let p = ray.dir.cross(&tri.e2);
    let det = tri.e1.dot(&p);
    if det.abs() < 1e-20 {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - tri.v0;
    let u = s.dot(&p) * inv;
    if !(-EDGE_SLACK..=1.0 + EDGE_SLACK).contains(&u) {
        return None;
    }
    let q = s.cross(&tri.e1);
    let v = ray.dir.dot(&q) * inv;
    if v < -EDGE_SLACK || u + v > 1.0 + EDGE_SLACK {
        return None;
    }
    let t = tri.e2.dot(&q) * inv;
    (t > t_lo && t < t_hi).then_some(t)
}

/// `intersect` for a ray from the origin `tri` was made for, with the same floats.
#[inline]
fn intersect_from(tri: &FixedOriginTri, dir: &Vector3<f32>, t_lo: f32, t_hi: f32) -> Option<f32> {
    let p = dir.cross(&tri.e2);
    let det = tri.e1.dot(&p);
    if det.abs() < 1e-20 {
        return None;
    }
    let inv = 1.0 / det;
    let u = tri.s.dot(&p) * inv;
    if !(-EDGE_SLACK..=1.0 + EDGE_SLACK).contains(&u) {
        return None;
    }
    let v = dir.dot(&tri.q) * inv;
    if v < -EDGE_SLACK || u + v > 1.0 + EDGE_SLACK {
        return None;
    }
    let t = tri.t_num * inv;
    (t > t_lo && t < t_hi).then_some(t)
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    type Tagged = ([Point3<f32>; 3], u32);

    /// A grid of small triangles in the plane z = height, spanning [0, n) in x and y.
    fn tiles(n: usize, height: f32) -> Vec<Tagged> {
        let mut tris = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (i as f32, j as f32);
                let p = |dx: f32, dy: f32| Point3::new(x + dx, y + dy, height);
                let tag = (i * n + j) as u32;
                tris.push(([p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)], tag));
                tris.push(([p(0.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)], tag));
            }
        }
        tris
    }

    fn brute_closest(tris: &[Tagged], ray: &Ray, t_hi: f32) -> Option<(f32, u32)> {
        let mut best = None;
        for (corners, tag) in tris {
            if let Some(t) = intersect(&Tri::new(corners), ray, 0.0, best.map_or(t_hi, |(t, _)| t)) {
                best = Some((t, *tag));
            }
        }
        best
    }

    fn brute_occluded(tris: &[Tagged], ray: &Ray, t_lo: f32, t_hi: f32) -> bool {
        tris.iter().any(|(corners, _)| intersect(&Tri::new(corners), ray, t_lo, t_hi).is_some())
    }

    #[test]
    fn intersect_finds_the_nearest_tiles() {
        let mut tris = tiles(16, 0.0);
        tris.extend(tiles(8, 2.0).into_iter().map(|(c, t)| (c, t + 1000)));
        for k in 0..200 {
            let (x, y) = ((k * 37 % 160) as f32 * 0.1 + 0.03, (k * 53 % 160) as f32 * 0.1 + 0.07);
            let ray = Ray::new(Vector3::new(x, y, 5.0), Vector3::new(0.0, 0.0, -1.0));
            let (t, tag) = brute_closest(&tris, &ray, 100.0).expect("every ray over the tiles hits");
            let expected_tag =
                if x < 8.0 && y < 8.0 { 1000 + x as u32 * 8 + y as u32 } else { x as u32 * 16 + y as u32 };
            assert_eq!(tag, expected_tag, "ray at ({x}, {y})");
            let expected_t = if expected_tag >= 1000 { 3.0 } else { 5.0 };
            assert!((t - expected_t).abs() < 1e-5);
            assert!(!brute_occluded(&tris, &ray, 0.0, expected_t - 0.01));
            assert!(brute_occluded(&tris, &ray, 0.0, expected_t + 0.01));
        }
    }

    #[test]
    fn shared_edges_do_not_leak() {
        let tris = tiles(4, 0.0);
        // Straight down the diagonals and grid lines, where only shared edges are.
        for k in 0..40 {
            let s = k as f32 * 0.1;
            for (x, y) in [(s, s), (1.0, s), (s, 2.0)] {
                let ray = Ray::new(Vector3::new(x, y, 1.0), Vector3::new(0.0, 0.0, -1.0));
                assert!(brute_occluded(&tris, &ray, 0.0, 2.0), "ray at ({x}, {y}) leaked");
            }
        }
    }

    /// A camera 1 m above the origin looking straight down (optical z = -base z), its
    /// projector 0.2 m to the side, 64 x 48 pixels over a wide field of view.
    fn views() -> (View, View, u32, u32) {
        let rotation = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        let camera = View::new(rotation, Vector3::new(0.0, 0.0, 1.0), [1.0 / 40.0, 1.0 / 40.0, 31.5, 23.5]);
        (camera, camera.moved_to(Vector3::new(0.2, 0.0, 1.0)), 64, 48)
    }

    /// Random triangles in front of both centres, plus some crossing their origin planes.
    fn random_triangles(rng: &mut ChaCha8Rng) -> Vec<Tagged> {
        let mut tris = Vec::new();
        for k in 0..600u32 {
            let centre =
                Vector3::new(rng.random_range(-0.6..0.6), rng.random_range(-0.5..0.5), rng.random_range(0.0..0.6));
            let size = if k % 10 == 0 { 0.3 } else { 0.05 };
            let corner = |rng: &mut ChaCha8Rng| {
                Point3::from(
                    centre
                        + Vector3::new(
                            rng.random_range(-1.0..1.0),
                            rng.random_range(-1.0..1.0),
                            rng.random_range(-1.0..1.0),
                        ) * size,
                )
            };
            tris.push(([corner(rng), corner(rng), corner(rng)], k));
        }
        // Across the camera's and the projector's origin plane z = 1, and one far beyond.
        for k in 0..12u32 {
            let x = -0.5 + 0.1 * k as f32;
            tris.push((
                [Point3::new(x, -0.3, 1.3), Point3::new(x + 0.2, 0.1, 0.7), Point3::new(x - 0.1, 0.3, 0.9)],
                1000 + k,
            ));
        }
        tris.push((
            [Point3::new(-0.1, -0.1, 0.99), Point3::new(0.1, -0.1, 0.99), Point3::new(0.0, 0.2, 0.999_99)],
            2000,
        ));
        tris
    }

    #[test]
    fn grid_agrees_with_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (camera, projector, width, height) = views();
        let tris = random_triangles(&mut rng);
        let grid = FrustumGrid::build(&tris, camera, width, height, projector);
        assert!(!grid.camera.everywhere.is_empty() && !grid.projector.everywhere.is_empty());
        let (mut hits, mut shadowed) = (0, 0);
        for row in 0..height {
            for col in 0..width {
                let ray = Ray::new(camera.origin, camera.ray_dir(col, row));
                let got = grid.closest(col, row, &ray, 10.0).map(|h| (h.t, h.tag));
                assert_eq!(got, brute_closest(&tris, &ray, 10.0), "pixel ({col}, {row})");
                hits += got.is_some() as usize;
            }
        }
        // Shadow segments from points all over the scene, some behind the projector plane.
        for _ in 0..20_000 {
            let p = Vector3::new(rng.random_range(-0.8..0.8), rng.random_range(-0.8..0.8), rng.random_range(-0.1..1.2));
            let to_projector = projector.origin - p;
            let distance = to_projector.norm();
            let ray = Ray::new(p, to_projector / distance);
            let got = grid.occluded(&ray, 1e-4, distance);
            assert_eq!(got, brute_occluded(&tris, &ray, 1e-4, distance), "point {p:?}");
            shadowed += got as usize;
        }
        assert!(hits > 1000 && shadowed > 2000 && shadowed < 18_000, "{hits} hits, {shadowed} shadowed");
    }

    #[test]
    fn empty_grid_hits_nothing() {
        let (camera, projector, width, height) = views();
        let grid = FrustumGrid::build(&[], camera, width, height, projector);
        let ray = Ray::new(camera.origin, camera.ray_dir(3, 4));
        assert!(grid.closest(3, 4, &ray, 10.0).is_none());
        let ray = Ray::new(Vector3::zeros(), (projector.origin).normalize());
        assert!(!grid.occluded(&ray, 0.0, 10.0));
    }
}
