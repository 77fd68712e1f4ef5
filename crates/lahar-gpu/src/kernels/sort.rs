//! Sorting particles by (cell, id) on the device, gather-only and deterministic.
//!
//! Between two builds no particle moves more than the lists' skin, far less than one cell
//! (cells are at least the search radius wide), so every particle's new cell is one of the
//! 3^D cells adjacent to its old one. Each new cell then counts its particles by walking the
//! adjacent old cells (the one neighbour walk of `cells`, from the cell's centre), and each particle finds its rank inside its new cell as the number of
//! particles of that cell with a smaller id, again from the adjacent old cells. Counts, a scan
//! and ranks give every particle its destination without atomics, so the order inside a cell
//! is by id, as on the CPU. A particle that did jump further (only an unstable run does) is
//! flagged, and the host sorts instead.

use super::cells::{
    Gather, Grid, adjacent_cell, adjacent_count, cell_count, cell_of, cell_size, cells_along,
    component, origin, periodic, walk,
};
use cubecl::prelude::*;
use lahar_physics::codes::FLUID;
use lahar_physics::vector::V3;

/// The coordinates of cell `index` (axis 0 fastest).
#[cube]
fn coords<F: Float>(index: u32, grid: &Grid<F>, #[comptime] dim: u32) -> (u32, u32, u32) {
    let c0 = index % cells_along::<F>(grid, 0usize);
    let c1 = (index / cells_along::<F>(grid, 0usize)) % cells_along::<F>(grid, 1usize);
    let mut c2 = 0u32;
    if dim == 3 {
        c2 = index / (cells_along::<F>(grid, 0usize) * cells_along::<F>(grid, 1usize));
    }
    (c0, c1, c2)
}

/// Whether `cell` is one of the 3^D cells adjacent to `around` (itself included).
#[cube]
fn is_adjacent<F: Float>(cell: u32, around: u32, grid: &Grid<F>, #[comptime] dim: u32) -> bool {
    let (c0, c1, c2) = coords::<F>(around, grid, dim);
    let mut found = false;
    for code in 0..adjacent_count(dim) {
        if adjacent_cell::<F>(code, c0, c1, c2, grid, dim) == cell {
            found = true;
        }
    }
    found
}

/// Each particle's new cell, or the cell count for a fluid particle outside the domain
/// `[lo, hi]` on the non-periodic axes (it is dropped). `moved_ok[i]` is 0 where a particle
/// left the 3^D cells around `old_cell[i]` (the host must sort), 1 elsewhere.
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn assign_cells<F: Float>(
    x: &Array<F>,
    kind: &Array<u32>,
    old_cell: &Array<u32>,
    grid: &Grid<F>,
    lo: &Array<F>,
    hi: &Array<F>,
    new_cell: &mut Array<u32>,
    moved_ok: &mut Array<u32>,
    #[comptime] dim: u32,
) {
    let i = ABSOLUTE_POS;
    if i < kind.len() {
        let mut inside = true;
        for k in 0..dim {
            let xk = component::<F>(x, i, k, dim);
            if periodic::<F>(grid, k as usize) == 0u32
                && (xk < lo[k as usize] || xk > hi[k as usize])
            {
                inside = false;
            }
        }
        let none = cell_count::<F>(grid, dim);
        let mut ok = 1u32;
        if kind[i] == FLUID && !inside {
            new_cell[i] = none;
        } else {
            let c0 = cell_of::<F>(component::<F>(x, i, 0u32, dim), grid, 0usize);
            let c1 = cell_of::<F>(component::<F>(x, i, 1u32, dim), grid, 1usize);
            let mut cell = c0 + cells_along::<F>(grid, 0usize) * c1;
            if dim == 3 {
                let c2 = cell_of::<F>(component::<F>(x, i, 2u32, dim), grid, 2usize);
                cell += cells_along::<F>(grid, 0usize) * cells_along::<F>(grid, 1usize) * c2;
            }
            new_cell[i] = cell;
            if !is_adjacent::<F>(cell, old_cell[i], grid, dim) {
                ok = 0u32;
            }
        }
        moved_ok[i] = ok;
    }
}

/// The particles on the move: each one's new cell and its id.
#[derive(CubeLaunch, CubeType)]
pub struct Moving {
    pub new_cell: Array<u32>,
    pub id: Array<u32>,
}

/// The new cell counted, and the id below which its members count.
#[derive(CubeType)]
pub struct MembersOf {
    pub cell: u32,
    pub below: u32,
}

#[derive(CubeType, CubeTypeMut)]
pub struct Count {
    pub n: u32,
}

#[cube]
impl<F: Float> Gather<F> for Moving {
    type Home = MembersOf;
    type Sums = Count;
    fn pair(
        this: &Self,
        home: &MembersOf,
        sums: &mut Count,
        b: usize,
        _r: V3<F>,
        _r2: F,
        #[comptime] _dim: u32,
    ) {
        if this.new_cell[b] == home.cell && this.id[b] < home.below {
            sums.n += 1u32;
        }
    }
}

/// The centre of cell `c`.
#[cube]
fn centre<F: Float>(c: u32, grid: &Grid<F>, #[comptime] dim: u32) -> V3<F> {
    let (c0, c1, c2) = coords::<F>(c, grid, dim);
    let half = F::new(0.5);
    let mut z = F::new(0.0);
    if dim == 3 {
        z = origin::<F>(grid, 2usize) + (F::cast_from(c2) + half) * cell_size::<F>(grid, 2usize);
    }
    V3::<F> {
        x: origin::<F>(grid, 0usize) + (F::cast_from(c0) + half) * cell_size::<F>(grid, 0usize),
        y: origin::<F>(grid, 1usize) + (F::cast_from(c1) + half) * cell_size::<F>(grid, 1usize),
        z,
    }
}

/// The number of particles whose new cell is `c` and whose id is below `below`: the
/// neighbour walk from the centre of `c` visits the 3^D old cells around it (grid holds the
/// old cell ranges; the offsets it works out on the way go unused).
#[cube]
fn members_below<F: Float>(
    c: u32,
    below: u32,
    moving: &Moving,
    x: &Array<F>,
    grid: &Grid<F>,
    #[comptime] dim: u32,
) -> u32 {
    let home = MembersOf { cell: c, below };
    let mut count = Count { n: 0u32 };
    walk::<F, Moving>(
        moving,
        &home,
        &mut count,
        centre::<F>(c, grid, dim),
        x,
        grid,
        dim,
    );
    count.n
}

/// The number of particles whose new cell is `c`, for every cell `c` (ids are below
/// `u32::MAX`).
#[cube(launch)]
pub fn count_cells<F: Float>(
    moving: &Moving,
    x: &Array<F>,
    grid: &Grid<F>,
    counts: &mut Array<u32>,
    #[comptime] dim: u32,
) {
    let c = ABSOLUTE_POS as u32;
    if c < cell_count::<F>(grid, dim) {
        counts[c as usize] = members_below::<F>(c, 0xFFFF_FFFFu32, moving, x, grid, dim);
    }
}

/// One past the last entry of chunk `t` of `chunk` entries out of `len`.
#[cube]
fn chunk_end(t: u32, chunk: u32, len: u32) -> u32 {
    let mut end = (t + 1) * chunk;
    if end > len {
        end = len;
    }
    end
}

/// Sums of `chunk` consecutive entries of `counts`, one per thread.
#[cube(launch)]
pub fn chunk_sums(counts: &Array<u32>, chunk: u32, sums: &mut Array<u32>) {
    let t = ABSOLUTE_POS;
    if t < sums.len() {
        let start = t as u32 * chunk;
        let end = chunk_end(t as u32, chunk, counts.len() as u32);
        let mut s = 0u32;
        for k in start..end {
            s += counts[k as usize];
        }
        sums[t] = s;
    }
}

/// Exclusive prefix sums of the chunk sums, in place, on one thread: there are few chunks.
#[cube(launch)]
pub fn scan_chunk_sums(sums: &mut Array<u32>) {
    if ABSOLUTE_POS == 0 {
        let mut running = 0u32;
        for k in 0..sums.len() {
            let s = sums[k];
            sums[k] = running;
            running += s;
        }
    }
}

/// `starts[c]`: exclusive prefix sum of `counts`, from each chunk's offset; the last entry
/// (one past the cells) receives the total.
#[cube(launch)]
pub fn chunk_starts(
    counts: &Array<u32>,
    offsets: &Array<u32>,
    chunk: u32,
    starts: &mut Array<u32>,
) {
    let t = ABSOLUTE_POS;
    if t < offsets.len() {
        let start = t as u32 * chunk;
        let end = chunk_end(t as u32, chunk, counts.len() as u32);
        let mut running = offsets[t];
        for k in start..end {
            starts[k as usize] = running;
            running += counts[k as usize];
        }
        if end == counts.len() as u32 {
            starts[counts.len()] = running;
        }
    }
}

/// `source[k]`: the old index of the particle that goes to sorted position `k`, from its new
/// cell's start and its rank by id inside that cell (grid holds the old cell ranges).
#[cube(launch)]
pub fn destinations<F: Float>(
    moving: &Moving,
    x: &Array<F>,
    grid: &Grid<F>,
    new_start: &Array<u32>,
    source: &mut Array<u32>,
    #[comptime] dim: u32,
) {
    let i = ABSOLUTE_POS;
    if i < moving.new_cell.len() && moving.new_cell[i] != cell_count::<F>(grid, dim) {
        let c = moving.new_cell[i];
        let rank = members_below::<F>(c, moving.id[i], moving, x, grid, dim);
        let dest = new_start[c as usize] + rank;
        source[dest as usize] = i as u32;
    }
}

/// `out[k] = input[source[k]]`, `comps` values per particle.
#[cube(launch)]
pub fn gather<T: Numeric>(
    input: &Array<T>,
    source: &Array<u32>,
    out: &mut Array<T>,
    #[comptime] comps: u32,
) {
    let k = ABSOLUTE_POS;
    if k < source.len() {
        let from = source[k] as usize;
        for c in 0..comps {
            out[k * comps as usize + c as usize] = input[from * comps as usize + c as usize];
        }
    }
}
