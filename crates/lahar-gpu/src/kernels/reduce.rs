//! Minimum with its key over an array, in stages of fixed shape: thread `t` of `threads`
//! takes entries `t, t + threads, ...`, then the next stage reduces the partial results.
//! The minimum of (value, key) pairs, ties to the smaller key, is one and the same whatever
//! the grouping, so the result does not depend on the device or the launch shape.

use cubecl::prelude::*;

#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn min_stage<V: Numeric + CubeElement>(
    values: &Array<V>,
    keys: &Array<u32>,
    count: u32,
    threads: u32,
    none: V,
    out_values: &mut Array<V>,
    out_keys: &mut Array<u32>,
) {
    let t = ABSOLUTE_POS as u32;
    if t < threads {
        let mut best = none;
        let mut best_key = 0xFFFF_FFFFu32;
        let mut i = t;
        loop {
            if i >= count {
                break;
            }
            let v = values[i as usize];
            let k = keys[i as usize];
            if v < best || (v == best && k < best_key) {
                best = v;
                best_key = k;
            }
            i += threads;
        }
        out_values[t as usize] = best;
        out_keys[t as usize] = best_key;
    }
}
