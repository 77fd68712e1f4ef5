//! The neighbour-cell walk every gather kernel shares: the cell grid, a particle's cell, its
//! 3^D adjacent cells in the order of `Space::for_each_adjacent_cell` (axis 0 fastest,
//! wrapping on periodic axes), nearest-image differences, and [`walk`], which hands every
//! candidate neighbour to a [`Gather`] (the device side of a `lahar_physics::interaction`).
//!
//! Vectors are stored with stride `dim`; the third component of a 2-D case reads as zero.

use cubecl::prelude::*;
use lahar_physics::matrix::{M3, symmetric, zero_matrix};
use lahar_physics::vector::{V3, dot};

/// A pass's view of the particles as one interaction reads them: `pair` loads candidate `b`
/// and calls the interaction's pair function with the home particle's values and sums.
#[cube]
pub trait Gather<F: Float>: CubeType {
    /// What the pair function needs of the home particle (or point) and its constants.
    type Home: CubeType;
    type Sums: CubeType;
    fn pair(
        this: &Self,
        home: &Self::Home,
        sums: &mut Self::Sums,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    );
}

/// Every particle of the 3^D cells around `at`, in the CPU lists' order (adjacent cells in
/// the order of `Space::for_each_adjacent_cell`, then by position in the (cell, id) sort), so
/// that CPU and GPU sum the same terms in the same order.
#[cube]
#[allow(clippy::too_many_arguments)]
pub fn walk<F: Float, G: Gather<F>>(
    gather: &G,
    home: &G::Home,
    sums: &mut G::Sums,
    at: V3<F>,
    x: &Array<F>,
    grid: &Grid<F>,
    #[comptime] dim: u32,
) {
    let (c0, c1, c2) = home_cell::<F>(at.x, at.y, at.z, grid, dim);
    let off_grid = cell_count::<F>(grid, dim);
    for code in 0..adjacent_count(dim) {
        let cell = adjacent_cell::<F>(code, c0, c1, c2, grid, dim);
        if cell != off_grid {
            let cell = cell as usize;
            for b32 in grid.cell_start[cell]..grid.cell_start[cell + 1] {
                let b = b32 as usize;
                let r = V3::<F> {
                    x: delta::<F>(at.x, x, b, 0u32, grid, dim),
                    y: delta::<F>(at.y, x, b, 1u32, grid, dim),
                    z: delta::<F>(at.z, x, b, 2u32, grid, dim),
                };
                G::pair(gather, home, sums, b, r, dot::<F>(r, r, dim), dim);
            }
        }
    }
}

/// Particle `i`'s vector (stride `dim`).
#[cube]
pub fn load<F: Float>(a: &Array<F>, i: usize, #[comptime] dim: u32) -> V3<F> {
    V3::<F> {
        x: component::<F>(a, i, 0u32, dim),
        y: component::<F>(a, i, 1u32, dim),
        z: component::<F>(a, i, 2u32, dim),
    }
}

/// Particle `i`'s symmetric matrix, stored as its upper triangle by rows
/// (`lahar_physics::matrix`).
#[cube]
pub fn load_upper<F: Float>(a: &Array<F>, i: usize, #[comptime] dim: u32) -> M3<F> {
    let mut m = zero_matrix::<F>();
    if dim == 3 {
        let base = i * 6;
        m.x.x = a[base];
        m.x.y = a[base + 1];
        m.x.z = a[base + 2];
        m.y.y = a[base + 3];
        m.y.z = a[base + 4];
        m.z.z = a[base + 5];
    } else {
        let base = i * 3;
        m.x.x = a[base];
        m.x.y = a[base + 1];
        m.y.y = a[base + 2];
    }
    symmetric::<F>(&m, dim)
}

/// Writes particle `i`'s symmetric matrix as its upper triangle by rows.
#[cube]
pub fn store_upper<F: Float>(a: &mut Array<F>, i: usize, m: &M3<F>, #[comptime] dim: u32) {
    if dim == 3 {
        let base = i * 6;
        a[base] = m.x.x;
        a[base + 1] = m.x.y;
        a[base + 2] = m.x.z;
        a[base + 3] = m.y.y;
        a[base + 4] = m.y.z;
        a[base + 5] = m.z.z;
    } else {
        let base = i * 3;
        a[base] = m.x.x;
        a[base + 1] = m.x.y;
        a[base + 2] = m.y.y;
    }
}

/// Writes particle `i`'s vector (stride `dim`).
#[cube]
pub fn store<F: Float>(a: &mut Array<F>, i: usize, v: V3<F>, #[comptime] dim: u32) {
    let base = i * dim as usize;
    a[base] = v.x;
    a[base + 1] = v.y;
    if dim == 3 {
        a[base + 2] = v.z;
    }
}

/// The number of cells, which also marks an adjacent cell off a non-periodic edge of the grid.
#[cube]
pub fn cell_count<F: Float>(grid: &Grid<F>, #[comptime] dim: u32) -> u32 {
    let mut n = cells_along::<F>(grid, 0usize) * cells_along::<F>(grid, 1usize);
    if dim == 3 {
        n *= cells_along::<F>(grid, 2usize);
    }
    n
}

/// Component `k` of particle `i`'s vector, zero beyond the dimension.
#[cube]
pub fn component<F: Float>(a: &Array<F>, i: usize, k: u32, #[comptime] dim: u32) -> F {
    let mut v = F::new(0.0);
    if k < dim {
        v = a[i * dim as usize + k as usize];
    }
    v
}

/// Nearest-image difference along one axis.
#[cube]
pub fn nearest<F: Float>(d: F, periodic: u32, period: F) -> F {
    let mut r = d;
    if periodic == 1u32 {
        if d > period * F::new(0.5) {
            r = d - period;
        } else if d < F::new(0.0) - period * F::new(0.5) {
            r = d + period;
        }
    }
    r
}

/// The cell grid and periodic axes in three arrays, so that a gather binds few of the storage
/// buffers a kernel may have (lavapipe allows 32): `axes` holds each axis's origin, cell size
/// and period ([`origin`], [`cell_size`], [`period`]), `shape` its number of cells and whether
/// it is periodic ([`cells_along`], [`periodic`]), [`AXES`] entries each.
#[derive(CubeLaunch, CubeType)]
pub struct Grid<F: Float> {
    pub axes: Array<F>,
    pub shape: Array<u32>,
    pub cell_start: Array<u32>,
}

/// Entries per quantity in [`Grid`]'s arrays, whatever the dimension.
pub const AXES: usize = 3;

/// [`Grid`]'s arrays as the host uploads them, from each axis's origin, cell size, period,
/// number of cells and periodicity (zeros beyond the dimension).
pub fn grid_arrays(
    origin: &[f64],
    cell: &[f64],
    period: &[f64],
    cells: &[usize],
    periodic: &[bool],
) -> (Vec<f32>, Vec<u32>) {
    let axes = [origin, cell, period]
        .iter()
        .flat_map(|q| (0..AXES).map(|k| q.get(k).map_or(0.0, |&x| x as f32)))
        .collect();
    let counts = (0..AXES).map(|k| cells.get(k).map_or(0, |&c| c as u32));
    let flags = (0..AXES).map(|k| periodic.get(k).map_or(0, |&p| u32::from(p)));
    (axes, counts.chain(flags).collect())
}

#[cube]
pub fn origin<F: Float>(grid: &Grid<F>, k: usize) -> F {
    grid.axes[k]
}

#[cube]
pub fn cell_size<F: Float>(grid: &Grid<F>, k: usize) -> F {
    grid.axes[AXES + k]
}

#[cube]
pub fn period<F: Float>(grid: &Grid<F>, k: usize) -> F {
    grid.axes[2 * AXES + k]
}

#[cube]
pub fn cells_along<F: Float>(grid: &Grid<F>, k: usize) -> u32 {
    grid.shape[k]
}

#[cube]
pub fn periodic<F: Float>(grid: &Grid<F>, k: usize) -> u32 {
    grid.shape[AXES + k]
}

/// Cell coordinate of `x` along axis `k`, clamped into the grid (as `Space::cell_coords`).
#[cube]
pub fn cell_of<F: Float>(x: F, grid: &Grid<F>, k: usize) -> u32 {
    let c = F::floor((x - origin::<F>(grid, k)) / cell_size::<F>(grid, k));
    let mut ci = 0u32;
    if c > F::new(0.0) {
        ci = u32::cast_from(c);
    }
    if ci > cells_along::<F>(grid, k) - 1u32 {
        ci = cells_along::<F>(grid, k) - 1u32;
    }
    ci
}

/// The cell coordinates of the point `(x0, x1, x2)` (the third is 0 in 2-D).
#[cube]
pub fn home_cell<F: Float>(
    x0: F,
    x1: F,
    x2: F,
    grid: &Grid<F>,
    #[comptime] dim: u32,
) -> (u32, u32, u32) {
    let c0 = cell_of::<F>(x0, grid, 0usize);
    let c1 = cell_of::<F>(x1, grid, 1usize);
    let mut c2 = 0u32;
    if dim == 3 {
        c2 = cell_of::<F>(x2, grid, 2usize);
    }
    (c0, c1, c2)
}

/// Number of adjacent cells, the particle's own included.
#[cube]
pub fn adjacent_count(#[comptime] dim: u32) -> u32 {
    let mut total = 9u32;
    if dim == 3 {
        total = 27u32;
    }
    total
}

/// Neighbour coordinate `c + offset - 1` along axis `k`, wrapped on a periodic axis, or
/// `off_grid`.
#[cube]
fn shifted<F: Float>(c: u32, offset: u32, grid: &Grid<F>, k: usize, off_grid: u32) -> u32 {
    let n = c + offset;
    let mut out = off_grid;
    if n >= 1u32 && n <= cells_along::<F>(grid, k) {
        out = n - 1u32;
    } else if periodic::<F>(grid, k) == 1u32 {
        out = (n + cells_along::<F>(grid, k) - 1u32) % cells_along::<F>(grid, k);
    }
    out
}

/// Index of adjacent cell number `code` (`0..adjacent_count`) of the cell `(c0, c1, c2)`, or
/// [`cell_count`].
#[cube]
pub fn adjacent_cell<F: Float>(
    code: u32,
    c0: u32,
    c1: u32,
    c2: u32,
    grid: &Grid<F>,
    #[comptime] dim: u32,
) -> u32 {
    let none = cell_count::<F>(grid, dim);
    let n0 = shifted::<F>(c0, code % 3u32, grid, 0usize, none);
    let n1 = shifted::<F>(c1, (code / 3u32) % 3u32, grid, 1usize, none);
    let mut cell = none;
    if dim == 3 {
        let n2 = shifted::<F>(c2, code / 9u32, grid, 2usize, none);
        if n0 != none && n1 != none && n2 != none {
            cell = n0 + cells_along::<F>(grid, 0usize) * (n1 + cells_along::<F>(grid, 1usize) * n2);
        }
    } else if n0 != none && n1 != none {
        cell = n0 + cells_along::<F>(grid, 0usize) * n1;
    }
    cell
}

/// Component `k` of `x_a - x_b`, the nearest image on periodic axes (zero beyond `dim`).
#[cube]
pub fn delta<F: Float>(
    xa: F,
    x: &Array<F>,
    b: usize,
    k: u32,
    grid: &Grid<F>,
    #[comptime] dim: u32,
) -> F {
    let mut r = F::new(0.0);
    if k < dim {
        r = nearest::<F>(
            xa - component::<F>(x, b, k, dim),
            periodic::<F>(grid, k as usize),
            period::<F>(grid, k as usize),
        );
    }
    r
}
