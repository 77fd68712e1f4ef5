//! Neighbour lists: particles sorted by (cell, id), then for each particle the list of
//! particles within the search radius `2h + skin`, in a canonical order (adjacent cells in a
//! fixed order, each cell in id order). One list serves both force evaluations of a step; the
//! skin covers the half-step displacement and is checked.

use crate::space::Space;
use crate::vector::{Vector, dot};
use rayon::prelude::*;

/// Particles per chunk of the parallel build: fixed, so the result never depends on the
/// number of threads.
const CHUNK: usize = 1024;

#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Neighbours of particle `a` are `list[start[a]..start[a + 1]]`.
    pub start: Vec<u32>,
    pub list: Vec<u32>,
    /// Particles of cell `c` (as sorted when the lists were built) are
    /// `cell_start[c]..cell_start[c + 1]`.
    pub cell_start: Vec<u32>,
}

impl NeighbourList {
    #[inline(always)]
    pub fn of(&self, a: usize) -> &[u32] {
        &self.list[self.start[a] as usize..self.start[a + 1] as usize]
    }

    pub fn pair_count(&self) -> usize {
        self.list.len()
    }
}

/// The permutation that sorts particles by (cell, id): new particle `i` is old `order[i]`.
pub fn sort_order<const D: usize>(space: &Space<D>, x: &[Vector<D>], id: &[u32]) -> Vec<u32> {
    let mut keys: Vec<(u64, u32)> = x
        .par_iter()
        .zip(id.par_iter())
        .enumerate()
        .map(|(i, (x, &id))| {
            let cell = space.cell_index(&space.cell_coords(x)) as u64;
            ((cell << 32) | id as u64, i as u32)
        })
        .collect();
    keys.par_sort_unstable();
    keys.into_iter().map(|(_, i)| i).collect()
}

/// The cell of each position.
pub fn cells_of<const D: usize>(space: &Space<D>, x: &[Vector<D>]) -> Vec<u32> {
    x.iter()
        .map(|p| space.cell_index(&space.cell_coords(p)) as u32)
        .collect()
}

/// For particles sorted by cell, the particles of cell `c` are `start[c]..start[c + 1]`.
pub fn cell_ranges(cells: &[u32], ncells: usize) -> Vec<u32> {
    let mut start = vec![0u32; ncells + 1];
    for &c in cells {
        start[c as usize + 1] += 1;
    }
    for c in 0..ncells {
        start[c + 1] += start[c];
    }
    start
}

/// Builds the lists for particles already sorted by (cell, id). Only pairs with at least one
/// fluid particle are listed: walls need only their fluid neighbours, and a wall particle
/// skips cells that hold no fluid.
pub fn build<const D: usize>(
    space: &Space<D>,
    x: &[Vector<D>],
    radius: f64,
    is_fluid: impl Fn(usize) -> bool + Sync,
) -> NeighbourList {
    let n = x.len();
    let ncells = space.cell_count();
    let cells = cells_of(space, x);
    let cell_start = cell_ranges(&cells, ncells);
    let mut cell_fluid = vec![false; ncells];
    for (i, &cell) in cells.iter().enumerate() {
        cell_fluid[cell as usize] |= is_fluid(i);
    }
    let r2max = radius * radius;
    let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let lo = chunk * CHUNK;
            let hi = (lo + CHUNK).min(n);
            let mut counts = Vec::with_capacity(hi - lo);
            let mut list = Vec::new();
            for a in lo..hi {
                let before = list.len();
                let c = space.cell_coords(&x[a]);
                let fluid_a = is_fluid(a);
                space.for_each_adjacent_cell(&c, |cell| {
                    if !fluid_a && !cell_fluid[cell] {
                        return;
                    }
                    for b in cell_start[cell] as usize..cell_start[cell + 1] as usize {
                        if b != a && (fluid_a || is_fluid(b)) {
                            let r = space.delta(&x[a], &x[b]);
                            if dot(&r, &r) < r2max {
                                list.push(b as u32);
                            }
                        }
                    }
                });
                counts.push((list.len() - before) as u32);
            }
            (counts, list)
        })
        .collect();
    let mut start = Vec::with_capacity(n + 1);
    let mut list = Vec::with_capacity(chunks.iter().map(|c| c.1.len()).sum());
    start.push(0u32);
    for (counts, l) in chunks {
        for c in counts {
            let last = *start.last().unwrap();
            start.push(last + c);
        }
        list.extend_from_slice(&l);
    }
    NeighbourList {
        start,
        list,
        cell_start,
    }
}
