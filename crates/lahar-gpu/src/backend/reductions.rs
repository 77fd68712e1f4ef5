//! Reductions on the device: the minimum with its key, and whether every flag is set.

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

    /// Whether every entry of a 0/1 flag array is 1.
    pub(super) fn all_ok(&self, flags: Buf) -> bool {
        let keys = flags.clone();
        let (v, _) = self.min_with_key::<u32>(flags, keys, 1, 4);
        self.read::<u32>(&[&v])[0][0] == 1
    }
}
