//! Reductions on the device: the minimum with its key, column sums, whether every flag is
//! set, and the dt limits.

use super::*;

impl<R: Runtime> Gpu<R> {
    /// The minimum of `values` (ties to the smaller key) and its key, through stages that
    /// each cut the count by [`REDUCE_SPAN`].
    pub(super) fn min_with_key<V: Numeric + CubeElement>(
        &self,
        values: Buf,
        keys: Buf,
        none: V,
        bytes: usize,
    ) -> (Buf, Buf) {
        let (mut values, mut keys) = (values, keys);
        loop {
            let count = values.len;
            let threads = count.div_ceil(REDUCE_SPAN).max(1);
            let out_v = self.empty(threads, bytes);
            let out_k = self.empty(threads, 4);
            reduce::min_stage::launch::<V, R>(
                &self.client,
                Self::blocks(threads),
                Self::dim(),
                values.arg(),
                keys.arg(),
                count as u32,
                threads as u32,
                none,
                out_v.arg(),
                out_k.arg(),
            );
            values = out_v;
            keys = out_k;
            if threads == 1 {
                return (values, keys);
            }
        }
    }

    /// The column sums of `rows` rows of `comps` values (`bytes` each), through stages that
    /// each cut the rows by [`REDUCE_SPAN`]: one row.
    pub(super) fn sum_rows<P: Float + CubeElement>(
        &self,
        input: Buf,
        rows: usize,
        comps: usize,
        bytes: usize,
    ) -> Buf {
        let (mut input, mut rows) = (input, rows);
        while rows > 1 {
            let threads = rows.div_ceil(REDUCE_SPAN);
            let out = self.empty(comps * threads, bytes);
            reduce::sum_stage::launch::<P, R>(
                &self.client,
                Self::blocks(threads),
                Self::dim(),
                input.arg(),
                threads as u32,
                out.arg(),
                comps as u32,
            );
            input = out;
            rows = threads;
        }
        input
    }

    /// Each fluid's volume and centroid where the case has several fluids; none with one.
    pub(super) fn fluid_shares<const D: usize>(&self, model: &Model<D>) -> Vec<FluidShare> {
        let fluids = model.fluids.len();
        if fluids < 2 {
            return Vec::new();
        }
        let threads = self.n.div_ceil(REDUCE_SPAN).max(1);
        let rows = fluids * reduce::SHARE_ROWS as usize;
        let partial = self.empty(rows * threads, 8);
        reduce::shares_stage::launch::<f32, f64, R>(
            &self.client,
            Self::blocks(threads),
            Self::dim(),
            reduce::Shared::<f32, f64>::bind(self),
            threads as u32,
            partial.arg(),
            fluids as u32,
            D as u32,
        );
        let total = self.sum_rows::<f64>(partial, threads, rows, 8);
        let s = self.read::<f64>(&[&total]).remove(0);
        s.chunks_exact(reduce::SHARE_ROWS as usize)
            .map(|r| FluidShare::of_sums(r[0], [r[1], r[2], r[3]]))
            .collect()
    }

    /// Whether every entry of a 0/1 flag array is 1.
    pub(super) fn all_ok(&self, flags: Buf) -> bool {
        let keys = flags.clone();
        let (v, _) = self.min_with_key::<u32>(flags, keys, 1, 4);
        self.read::<u32>(&[&v])[0][0] == 1
    }

    /// Each limit of `LIMITS`, one launch and one reduction each, read back together.
    pub(super) fn core_limits<const D: usize>(&self, model: &Model<D>) -> [Limit; LIMITS.len()] {
        let c = model.particles.core;
        let ids = &self.int[c.id.0];
        let coefficients = model.physics.dt.of_limits();
        let reduced: Vec<Buf> = (0..LIMITS.len())
            .flat_map(|which| {
                let out = self.empty(self.n, 4);
                step::limit::launch::<f32, R>(
                    &self.client,
                    Self::blocks(self.n),
                    Self::dim(),
                    step::Limited::<f32>::bind(self),
                    coefficients[which] as f32,
                    model.h() as f32,
                    f32::MAX,
                    out.arg(),
                    which as u32,
                    D as u32,
                );
                let (v, key) = self.min_with_key::<f32>(out, ids.clone(), f32::MAX, 4);
                [v, key]
            })
            .collect();
        // One read for every minimum (f32 bits) and its id.
        let words = self.read::<u32>(&reduced.iter().collect::<Vec<_>>());
        std::array::from_fn(|j| further::device_limit(words[2 * j][0], words[2 * j + 1][0]))
    }
}
