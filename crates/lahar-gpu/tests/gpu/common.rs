//! What the GPU tests share: shipped cases, the lavapipe device, scratch directories.

#![allow(dead_code)]

use cubecl::Runtime;
use cubecl::wgpu::{WgpuDevice, WgpuRuntime};
use lahar_gpu::backend::Gpu;
use lahar_gpu::select::{Choice, Selection};
use lahar_sim::case::Case;
use std::path::{Path, PathBuf};

pub fn shipped(name: &str) -> Case {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
    Case::load(&root.join(format!("{name}.toml"))).unwrap()
}

/// A shipped case at another particle spacing.
pub fn shipped_at(name: &str, dp: f64) -> Case {
    let mut case = shipped(name);
    case.file.particles.dp = dp;
    case
}

/// `case` with particle shifting on, at its default strength.
pub fn shifted(case: &Case) -> Case {
    Case::parse(&case.path, format!("{}\n[shifting]\n", case.source)).unwrap()
}

/// The GPU backend on Mesa's lavapipe.
pub fn lavapipe() -> Gpu<WgpuRuntime> {
    Gpu::new(WgpuRuntime::client(&WgpuDevice::Cpu), "wgpu")
}

/// The same, as validations build it.
pub fn lavapipe_selection() -> Selection {
    Selection {
        choice: Choice::Wgpu,
        adapter: Some("llvmpipe".into()),
    }
}

/// An empty directory of its own for this test process.
pub fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lahar-gpu-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
