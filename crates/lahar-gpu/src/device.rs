//! The devices this machine offers: CUDA GPUs through the driver library (loaded at run time,
//! no toolkit needed) and wgpu adapters (Vulkan, Metal, DX12), software ones marked so.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum Api {
    Cuda,
    Wgpu(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Device {
    pub api: Api,
    /// Index among the devices of its API (and, for wgpu, of its device type).
    pub index: usize,
    pub name: String,
    /// A CPU rasteriser such as Mesa's lavapipe: correct, slow, never picked automatically.
    pub software: bool,
    pub kind: String,
}

impl fmt::Display for Device {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let api = match &self.api {
            Api::Cuda => "cuda".to_string(),
            Api::Wgpu(backend) => format!("wgpu/{backend}"),
        };
        write!(f, "{api} #{}: {} ({})", self.index, self.name, self.kind)?;
        if self.software {
            write!(f, ", software")?;
        }
        Ok(())
    }
}

/// CUDA devices, or why there are none (no driver, or no NVRTC to compile kernels with).
#[cfg(not(feature = "cuda"))]
pub fn cuda_devices() -> Result<Vec<Device>, String> {
    Err("this lahar was built without the `cuda` cargo feature".into())
}

/// CUDA devices, or why there are none (no driver, or no NVRTC to compile kernels with).
#[cfg(feature = "cuda")]
pub fn cuda_devices() -> Result<Vec<Device>, String> {
    // SAFETY: only tries to open the driver library and resolve its symbols; no driver call
    // is made unless it is present.
    if !unsafe { cudarc::driver::sys::is_culib_present() } {
        return Err("no CUDA driver library (libcuda) found".into());
    }
    // SAFETY: as above, for the run-time compiler library.
    if !unsafe { cudarc::nvrtc::sys::is_culib_present() } {
        return Err(
            "no NVRTC library (libnvrtc) found: CUDA kernels are compiled at run time with it (install the CUDA runtime's nvrtc, or use --backend wgpu)".into(),
        );
    }
    use cudarc::driver::result;
    result::init().map_err(|e| format!("the CUDA driver did not start: {e}"))?;
    let count = result::device::get_count().map_err(|e| format!("CUDA device count: {e}"))?;
    (0..count)
        .map(|i| {
            let dev = result::device::get(i).map_err(|e| format!("CUDA device {i}: {e}"))?;
            Ok(Device {
                api: Api::Cuda,
                index: i as usize,
                name: result::device::get_name(dev).unwrap_or_else(|e| format!("unnamed ({e})")),
                software: false,
                kind: "GPU".into(),
            })
        })
        .collect()
}

/// wgpu adapters: none in a build without the `wgpu` cargo feature.
#[cfg(not(feature = "wgpu"))]
pub fn wgpu_devices() -> Vec<Device> {
    Vec::new()
}

/// wgpu adapters, each with its index among adapters of the same device type (the index
/// cubecl's `WgpuDevice` takes).
#[cfg(feature = "wgpu")]
pub fn wgpu_devices() -> Vec<Device> {
    // Vulkan, Metal and DX12: the backends cubecl computes on (OpenGL is not one of them).
    let backends = wgpu::Backends::PRIMARY;
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapters = cubecl::future::block_on(instance.enumerate_adapters(backends));
    let mut seen: Vec<wgpu::DeviceType> = Vec::new();
    adapters
        .iter()
        .map(|a| {
            let info = a.get_info();
            let index = seen.iter().filter(|&&t| t == info.device_type).count();
            seen.push(info.device_type);
            Device {
                api: Api::Wgpu(format!("{:?}", info.backend).to_lowercase()),
                index,
                name: info.name.clone(),
                software: info.device_type == wgpu::DeviceType::Cpu,
                kind: format!("{:?}", info.device_type),
            }
        })
        .collect()
}
