//! Picking a backend by name: `cpu`, `cuda`, `wgpu` or `auto`. Auto takes a real GPU when
//! there is one (CUDA first, then a hardware wgpu adapter) and the CPU otherwise; a software
//! adapter such as lavapipe is used only when named with `adapter`.

#[cfg(any(feature = "cuda", feature = "wgpu"))]
use crate::backend::Gpu;
use crate::device::{self, Device};
#[cfg(any(feature = "cuda", feature = "wgpu"))]
use cubecl::Runtime;
#[cfg(feature = "cuda")]
use cubecl::cuda::{CudaDevice, CudaRuntime};
#[cfg(feature = "wgpu")]
use cubecl::wgpu::{WgpuDevice, WgpuRuntime};
use lahar_sim::backend::{Backend, Backends, Cpu};
use std::fmt;
use std::str::FromStr;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    Cpu,
    Cuda,
    Wgpu,
    Auto,
}

impl FromStr for Choice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "cpu" => Ok(Choice::Cpu),
            "cuda" => Ok(Choice::Cuda),
            "wgpu" => Ok(Choice::Wgpu),
            "auto" => Ok(Choice::Auto),
            other => Err(format!(
                "unknown backend `{other}`: expected cpu, cuda, wgpu or auto"
            )),
        }
    }
}

impl fmt::Display for Choice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self {
            Choice::Cpu => "cpu",
            Choice::Cuda => "cuda",
            Choice::Wgpu => "wgpu",
            Choice::Auto => "auto",
        };
        f.write_str(name)
    }
}

/// The wgpu adapter named by `adapter` (a case-insensitive part of its name), or the first
/// hardware one.
fn wgpu_adapter(adapter: Option<&str>) -> Result<Device, String> {
    let all = device::wgpu_devices();
    let found = match adapter {
        Some(name) => all
            .iter()
            .find(|d| d.name.to_lowercase().contains(&name.to_lowercase())),
        None => all.iter().find(|d| !d.software),
    };
    found.cloned().ok_or_else(|| {
        let listed: Vec<String> = all.iter().map(|d| d.to_string()).collect();
        let seen = if listed.is_empty() {
            "none (no Vulkan, Metal or DX12 driver found)".to_string()
        } else {
            listed.join("; ")
        };
        match adapter {
            Some(name) => format!("no wgpu adapter named like `{name}`; adapters: {seen}"),
            None => format!(
                "no hardware wgpu adapter; adapters: {seen} (name a software one with --adapter, e.g. llvmpipe)"
            ),
        }
    })
}

#[cfg(feature = "wgpu")]
fn wgpu_device(d: &Device) -> WgpuDevice {
    match d.kind.as_str() {
        "DiscreteGpu" => WgpuDevice::DiscreteGpu(d.index),
        "IntegratedGpu" => WgpuDevice::IntegratedGpu(d.index),
        "VirtualGpu" => WgpuDevice::VirtualGpu(d.index),
        _ => WgpuDevice::Cpu,
    }
}

/// The backend `choice` names, and the device it runs on.
#[cfg(not(all(feature = "cuda", feature = "wgpu")))]
fn without(choice: Choice) -> String {
    format!("--backend {choice}: this lahar was built without the `{choice}` cargo feature")
}

pub fn backend<const D: usize>(
    choice: Choice,
    adapter: Option<&str>,
) -> Result<(Box<dyn Backend<D>>, String), String> {
    match choice {
        Choice::Cpu => Ok((Box::new(Cpu::default()), "cpu".into())),
        #[cfg(feature = "cuda")]
        Choice::Cuda => {
            let d = device::cuda_devices()
                .and_then(|mut list| {
                    if list.is_empty() {
                        Err("the CUDA driver reports no device".into())
                    } else {
                        Ok(list.remove(0))
                    }
                })
                .map_err(|e| format!("--backend cuda: {e}"))?;
            let gpu = Gpu::new(CudaRuntime::client(&CudaDevice { index: d.index }), "cuda");
            Ok((Box::new(gpu), d.to_string()))
        }
        #[cfg(feature = "wgpu")]
        Choice::Wgpu => {
            let d = wgpu_adapter(adapter).map_err(|e| format!("--backend wgpu: {e}"))?;
            let gpu = Gpu::new(WgpuRuntime::client(&wgpu_device(&d)), "wgpu");
            Ok((Box::new(gpu), d.to_string()))
        }
        #[cfg(not(feature = "cuda"))]
        Choice::Cuda => Err(without(choice)),
        #[cfg(not(feature = "wgpu"))]
        Choice::Wgpu => Err(without(choice)),
        Choice::Auto => {
            if let Ok(b) = backend::<D>(Choice::Cuda, None) {
                return Ok(b);
            }
            if adapter.is_some() || wgpu_adapter(None).is_ok() {
                return backend::<D>(Choice::Wgpu, adapter);
            }
            backend::<D>(Choice::Cpu, None)
        }
    }
}

/// A backend named by its choice and adapter, to be made in either dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    pub choice: Choice,
    pub adapter: Option<String>,
}

impl Selection {
    /// The backend, and the device it runs on.
    pub fn open<const D: usize>(&self) -> Result<(Box<dyn Backend<D>>, String), String> {
        backend::<D>(self.choice, self.adapter.as_deref())
    }
}

impl Backends for Selection {
    fn make2(&self) -> Result<Box<dyn Backend<2>>, String> {
        self.open::<2>().map(|b| b.0)
    }
    fn make3(&self) -> Result<Box<dyn Backend<3>>, String> {
        self.open::<3>().map(|b| b.0)
    }
}
