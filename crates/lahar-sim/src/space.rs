//! Positions and the space they live in: the domain, its periodic axes, and the cell grid of
//! the neighbour search. The CPU backend keeps positions in f64, so displacements of 1e-9 m
//! are not lost 1 m from the origin.

use crate::vector::Vector;

#[derive(Clone, Debug)]
pub struct Space<const D: usize> {
    /// The region fluid may occupy; on non-periodic axes a fluid particle outside it has left.
    pub min: Vector<D>,
    pub max: Vector<D>,
    pub periodic: [bool; D],
    grid: Grid<D>,
}

/// The cell grid: cells at least one search radius wide, covering the domain and every wall
/// particle; on periodic axes the cells tile the period exactly.
#[derive(Clone, Debug)]
pub struct Grid<const D: usize> {
    pub origin: Vector<D>,
    pub cell: Vector<D>,
    pub dims: [usize; D],
}

/// A periodic axis whose period holds fewer than 3 cells would visit one cell twice.
#[derive(Debug, Clone, PartialEq)]
pub struct TooFewPeriodicCells {
    pub axis: usize,
    pub cells: usize,
    pub period: f64,
    pub radius: f64,
}

impl<const D: usize> Space<D> {
    /// `extent_min/max` bound every particle (walls may lie outside the domain on
    /// non-periodic axes); `radius` is the neighbour search radius.
    pub fn new(
        min: Vector<D>,
        max: Vector<D>,
        periodic: [bool; D],
        extent_min: Vector<D>,
        extent_max: Vector<D>,
        radius: f64,
    ) -> Result<Self, TooFewPeriodicCells> {
        let mut origin = [0.0; D];
        let mut cell = [0.0; D];
        let mut dims = [0; D];
        for k in 0..D {
            if periodic[k] {
                let period = max[k] - min[k];
                let n = (period / radius).floor() as usize;
                if n < 3 {
                    return Err(TooFewPeriodicCells {
                        axis: k,
                        cells: n,
                        period,
                        radius,
                    });
                }
                origin[k] = min[k];
                cell[k] = period / n as f64;
                dims[k] = n;
            } else {
                let lo = min[k].min(extent_min[k]) - radius;
                let hi = max[k].max(extent_max[k]) + radius;
                origin[k] = lo;
                cell[k] = radius;
                dims[k] = (((hi - lo) / radius).ceil() as usize).max(1);
            }
        }
        Ok(Space {
            min,
            max,
            periodic,
            grid: Grid { origin, cell, dims },
        })
    }

    /// `x_a - x_b`, the nearest image across periodic axes.
    #[inline(always)]
    pub fn delta(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut r = [0.0; D];
        for k in 0..D {
            let mut d = a[k] - b[k];
            if self.periodic[k] {
                let period = self.max[k] - self.min[k];
                if d > 0.5 * period {
                    d -= period;
                } else if d < -0.5 * period {
                    d += period;
                }
            }
            r[k] = d;
        }
        r
    }

    /// Brings a position back into the period on periodic axes.
    #[inline(always)]
    pub fn wrap(&self, x: &mut Vector<D>) {
        for k in 0..D {
            if self.periodic[k] {
                let period = self.max[k] - self.min[k];
                if x[k] >= self.max[k] {
                    x[k] -= period;
                } else if x[k] < self.min[k] {
                    x[k] += period;
                }
            }
        }
    }

    /// Whether a position is inside the domain on every non-periodic axis.
    pub fn contains(&self, x: &Vector<D>) -> bool {
        (0..D).all(|k| self.periodic[k] || (x[k] >= self.min[k] && x[k] <= self.max[k]))
    }

    /// Integer cell coordinates, clamped into the grid.
    #[inline(always)]
    pub fn cell_coords(&self, x: &Vector<D>) -> [usize; D] {
        let g = &self.grid;
        std::array::from_fn(|k| {
            let c = ((x[k] - g.origin[k]) / g.cell[k]).floor();
            (c.max(0.0) as usize).min(g.dims[k] - 1)
        })
    }

    #[inline(always)]
    pub fn cell_index(&self, c: &[usize; D]) -> usize {
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.grid.dims[k] + c[k];
        }
        idx
    }

    pub fn grid(&self) -> &Grid<D> {
        &self.grid
    }

    pub fn cell_count(&self) -> usize {
        self.grid.dims.iter().product()
    }

    /// The cells around `c` (itself included) in a fixed order, wrapping on periodic axes;
    /// `visit` receives each cell index once.
    #[inline(always)]
    pub fn for_each_adjacent_cell(&self, c: &[usize; D], mut visit: impl FnMut(usize)) {
        let total = 3usize.pow(D as u32);
        'offsets: for code in 0..total {
            let mut rest = code;
            let mut n = [0usize; D];
            for k in 0..D {
                let off = (rest % 3) as isize - 1;
                rest /= 3;
                let dim = self.grid.dims[k] as isize;
                let mut v = c[k] as isize + off;
                if v < 0 || v >= dim {
                    if !self.periodic[k] {
                        continue 'offsets;
                    }
                    v = (v + dim) % dim;
                }
                n[k] = v as usize;
            }
            visit(self.cell_index(&n));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn periodic_x() -> Space<2> {
        Space::new(
            [0.0, 0.0],
            [1.0, 1.0],
            [true, false],
            [0.0, -0.1],
            [1.0, 1.1],
            0.2,
        )
        .unwrap()
    }

    #[test]
    fn differences_take_the_nearest_image_across_a_periodic_axis() {
        let s = periodic_x();
        let r = s.delta(&[0.95, 0.5], &[0.05, 0.5]);
        assert!((r[0] + 0.1).abs() < 1e-12 && r[1] == 0.0, "{r:?}");
        // Not across the non-periodic axis.
        assert!((s.delta(&[0.5, 0.95], &[0.5, 0.05])[1] - 0.9).abs() < 1e-12);
    }

    #[test]
    fn positions_wrap_into_the_period_and_cells_tile_it() {
        let s = periodic_x();
        let mut x = [1.02, 0.5];
        s.wrap(&mut x);
        assert!((x[0] - 0.02).abs() < 1e-12);
        // 1 m period, radius 0.2 m: 5 cells of exactly 0.2 m.
        assert_eq!(s.grid.dims[0], 5);
        let mut seen = Vec::new();
        s.for_each_adjacent_cell(&[0, 3], |c| seen.push(c));
        seen.sort();
        seen.dedup();
        assert_eq!(
            seen.len(),
            9,
            "the wrapped neighbourhood visits 9 distinct cells"
        );
    }

    #[test]
    fn a_period_shorter_than_three_cells_is_refused() {
        let e = Space::<2>::new(
            [0.0, 0.0],
            [0.5, 1.0],
            [true, false],
            [0.0, 0.0],
            [0.5, 1.0],
            0.2,
        )
        .unwrap_err();
        assert_eq!((e.axis, e.cells), (0, 2));
    }
}
