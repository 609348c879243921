//! Where the LATTE network runs: `--device cpu|cuda[:N]|metal`. CUDA and Metal are opt-in cargo
//! features (`cargo build --release --features cuda`), so the default build and CI never need
//! a GPU toolkit; asking for a device that is not compiled in, or not present, is an error that
//! names the feature. The sentence encoder stays on the CPU (about 6 ms a command here).

use anyhow::{Result, bail};
use candle_core::Device;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DeviceChoice {
    #[default]
    Cpu,
    Cuda(usize),
    Metal,
}

impl std::str::FromStr for DeviceChoice {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s.trim().to_lowercase().as_str() {
            "cpu" => Ok(DeviceChoice::Cpu),
            "metal" => Ok(DeviceChoice::Metal),
            "cuda" => Ok(DeviceChoice::Cuda(0)),
            other => match other.strip_prefix("cuda:").map(str::parse::<usize>) {
                Some(Ok(n)) => Ok(DeviceChoice::Cuda(n)),
                _ => Err(format!("{s:?}: give cpu, cuda, cuda:N or metal")),
            },
        }
    }
}

impl std::fmt::Display for DeviceChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DeviceChoice::Cpu => write!(f, "cpu"),
            DeviceChoice::Cuda(n) => write!(f, "cuda:{n}"),
            DeviceChoice::Metal => write!(f, "metal"),
        }
    }
}

impl DeviceChoice {
    /// The candle device, or why it cannot be had.
    pub fn open(self) -> Result<Device> {
        match self {
            DeviceChoice::Cpu => Ok(Device::Cpu),
            DeviceChoice::Cuda(n) => open_cuda(n),
            DeviceChoice::Metal => open_metal(),
        }
    }
}

#[cfg(feature = "cuda")]
fn open_cuda(n: usize) -> Result<Device> {
    // cudarc loads the driver library on first use and panics when it is missing (a build
    // with the toolkit run on a machine without the NVIDIA driver): that is an error here.
    let opened = std::panic::catch_unwind(|| Device::new_cuda(n)).unwrap_or_else(|panic| {
        let why = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "the CUDA driver could not be loaded".into());
        Err(candle_core::Error::Msg(why))
    });
    opened.map_err(|e| {
        anyhow::anyhow!(
            "--device cuda:{n}: no usable CUDA device ({e}); is the NVIDIA driver installed? use --device cpu"
        )
    })
}

#[cfg(not(feature = "cuda"))]
fn open_cuda(n: usize) -> Result<Device> {
    bail!(
        "--device cuda:{n}: this latte was built without CUDA; rebuild with `cargo build --release --features cuda` (needs the CUDA toolkit), or use --device cpu"
    )
}

#[cfg(feature = "metal")]
fn open_metal() -> Result<Device> {
    Device::new_metal(0).map_err(|e| {
        anyhow::anyhow!("--device metal: no usable Metal device ({e}); use --device cpu")
    })
}

#[cfg(not(feature = "metal"))]
fn open_metal() -> Result<Device> {
    bail!(
        "--device metal: this latte was built without Metal; rebuild with `cargo build --release --features metal` (macOS), or use --device cpu"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_parse_and_missing_ones_name_the_feature() {
        assert_eq!("cpu".parse(), Ok(DeviceChoice::Cpu));
        assert_eq!("cuda".parse(), Ok(DeviceChoice::Cuda(0)));
        assert_eq!("CUDA:1".parse(), Ok(DeviceChoice::Cuda(1)));
        assert_eq!("metal".parse(), Ok(DeviceChoice::Metal));
        assert!("gpu".parse::<DeviceChoice>().is_err());
        assert!(DeviceChoice::Cpu.open().unwrap().is_cpu());
        #[cfg(not(feature = "cuda"))]
        assert!(
            DeviceChoice::Cuda(0)
                .open()
                .unwrap_err()
                .to_string()
                .contains("--features cuda")
        );
        #[cfg(not(feature = "metal"))]
        assert!(
            DeviceChoice::Metal
                .open()
                .unwrap_err()
                .to_string()
                .contains("--features metal")
        );
    }
}
