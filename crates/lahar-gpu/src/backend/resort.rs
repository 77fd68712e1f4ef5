//! The list check and the sort by (cell, id) on the device (see `kernels::sort`).

use super::*;

impl<R: Runtime> Gpu<R> {
    pub(super) fn lists_valid<const D: usize>(&self, model: &Model<D>) -> bool {
        let k = self.consts();
        let ok = self.empty(self.n, 4);
        step::lists_valid::launch::<f64, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            step::Moved::<f64>::bind(self),
            k.lo64.arg(),
            k.hi64.arg(),
            k.periodic.arg(),
            model.rebuild_displacement().powi(2),
            ok.arg(),
            D as u32,
        );
        self.all_ok(ok)
    }

    /// Sorts on the device (see `kernels::sort`); false when the host must sort: a particle
    /// jumped further than one cell, or a fluid particle left the domain (the host records
    /// it as it drops it).
    pub(super) fn device_sort<const D: usize>(&mut self, model: &Model<D>) -> bool {
        let c = model.particles.core;
        let ncells = self.consts().cells;
        let new_cell = self.empty(self.n, 4);
        let moved_ok = self.empty(self.n, 4);
        let old_grid = self.cell_start.clone();
        {
            let k = self.consts();
            sort::assign_cells::launch::<f32, R>(
                &self.client,
                Self::blocks(self.n),
                Self::dim(),
                self.x32.arg(),
                self.int[c.kind.0].arg(),
                self.cell.arg(),
                self.grid(&old_grid),
                k.lo.arg(),
                k.hi.arg(),
                new_cell.arg(),
                moved_ok.arg(),
                D as u32,
            );
        }
        if !self.all_ok(moved_ok) {
            return false;
        }
        let counts = self.empty(ncells, 4);
        sort::count_cells::launch::<f32, R>(
            &self.client,
            Self::blocks(ncells),
            Self::dim(),
            sort::MovingLaunch::new(new_cell.arg(), self.int[c.id.0].arg()),
            self.x32.arg(),
            self.grid(&old_grid),
            counts.arg(),
            D as u32,
        );
        let chunks = ncells.div_ceil(SCAN_CHUNK as usize);
        let sums = self.empty(chunks, 4);
        sort::chunk_sums::launch::<R>(
            &self.client,
            Self::blocks(chunks),
            Self::dim(),
            counts.arg(),
            SCAN_CHUNK,
            sums.arg(),
        );
        sort::scan_chunk_sums::launch::<R>(
            &self.client,
            CubeCount::Static(1, 1, 1),
            CubeDim::new_1d(1),
            sums.arg(),
        );
        let new_start = self.empty(ncells + 1, 4);
        sort::chunk_starts::launch::<R>(
            &self.client,
            Self::blocks(chunks),
            Self::dim(),
            counts.arg(),
            sums.arg(),
            SCAN_CHUNK,
            new_start.arg(),
        );
        let kept = self.read::<u32>(&[&new_start])[0][ncells] as usize;
        if kept < self.n {
            return false;
        }
        let source = self.empty(kept, 4);
        sort::destinations::launch::<f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            sort::MovingLaunch::new(new_cell.arg(), self.int[c.id.0].arg()),
            self.x32.arg(),
            self.grid(&old_grid),
            new_start.arg(),
            source.arg(),
            D as u32,
        );
        let gathered = |input: &Buf, comps: usize, bytes: usize| -> Buf {
            let out = self.empty(kept * comps, bytes);
            match bytes {
                8 => sort::gather::launch::<f64, R>(
                    &self.client,
                    Self::blocks(kept),
                    Self::dim(),
                    input.arg(),
                    source.arg(),
                    out.arg(),
                    comps as u32,
                ),
                _ => sort::gather::launch::<u32, R>(
                    &self.client,
                    Self::blocks(kept),
                    Self::dim(),
                    input.arg(),
                    source.arg(),
                    out.arg(),
                    comps as u32,
                ),
            }
            out
        };
        // f32 and u32 arrays move alike: a gather copies 4-byte words. The lists are built
        // from the new positions, so `x_built` receives the sorted `x`.
        let real: Vec<DeviceField> = self
            .real
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let from = if i == c.x_built.0 { c.x.0 } else { i };
                DeviceField {
                    buf: gathered(&self.real[from].buf, f.comps, if f.wide { 8 } else { 4 }),
                    comps: f.comps,
                    wide: f.wide,
                }
            })
            .collect();
        let int: Vec<Buf> = self.int.iter().map(|b| gathered(b, 1, 4)).collect();
        let x32 = gathered(&self.x32, D, 4);
        let copies: Vec<(usize, Buf)> = self
            .copies
            .iter()
            .map(|(i, b)| (*i, gathered(b, self.real[*i].comps, 4)))
            .collect();
        let cell = gathered(&new_cell, 1, 4);
        self.real = real;
        self.int = int;
        self.x32 = x32;
        self.copies = copies;
        self.cell = cell;
        self.cell_start = new_start;
        self.n = kept;
        self.device_sorts += 1;
        true
    }
}
