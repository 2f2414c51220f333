//! Where reward models train: the CPU (default) or a CUDA GPU, chosen by the server's
//! `UNIRLHF_TRAINING_DEVICE` or the CLI's `--device` (`cpu`, `cuda` = `cuda:0`, `cuda:N`).
//!
//! The setting is parsed once into a [`TrainingDevice`] and opened once into a candle
//! [`Device`] ([`TrainingDevice::open`]), so a server asked for a GPU fails at startup with a
//! clear message instead of falling back to the CPU or failing its first training run. Only
//! candle's runtime API is used (no `#[cfg(feature = "cuda")]`): a build without the `cuda`
//! feature compiles the same code, and `Device::new_cuda` reports that CUDA is missing.

use std::fmt;
use std::str::FromStr;

use candle_core::{DType, Device, Tensor};

/// What `UNIRLHF_TRAINING_DEVICE` / `--device` accept, for error messages and help texts.
pub const ACCEPTED: &str = "cpu, cuda or cuda:N (N = GPU ordinal, cuda = cuda:0)";

/// A validated training-device setting (not yet opened).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TrainingDevice {
    #[default]
    Cpu,
    /// The CUDA GPU with this ordinal.
    Cuda(usize),
}

#[derive(Debug, thiserror::Error)]
pub enum DeviceError {
    #[error("unknown training device {0:?}: expected {ACCEPTED}")]
    Parse(String),
    #[error(
        "training device cuda:{0} requested, but this binary was built without CUDA support; \
         rebuild with `cargo build --release -p server --features cuda` on a machine with the \
         CUDA toolkit, or use the cpu"
    )]
    NotCompiled(usize),
    #[error(
        "cannot open training device cuda:{ordinal} (is a GPU present and the driver loaded?): {source}"
    )]
    Open {
        ordinal: usize,
        #[source]
        source: candle_core::Error,
    },
}

impl FromStr for TrainingDevice {
    type Err = DeviceError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let v = s.trim().to_ascii_lowercase();
        match v.as_str() {
            "cpu" => Ok(TrainingDevice::Cpu),
            "cuda" => Ok(TrainingDevice::Cuda(0)),
            _ => v
                .strip_prefix("cuda:")
                .filter(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
                .and_then(|n| n.parse().ok())
                .map(TrainingDevice::Cuda)
                .ok_or_else(|| DeviceError::Parse(s.to_string())),
        }
    }
}

impl fmt::Display for TrainingDevice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrainingDevice::Cpu => f.write_str("cpu"),
            TrainingDevice::Cuda(n) => write!(f, "cuda:{n}"),
        }
    }
}

impl TrainingDevice {
    pub fn is_cpu(self) -> bool {
        self == TrainingDevice::Cpu
    }

    /// Open the device. For CUDA this also runs one tiny allocation, so a broken driver shows
    /// up here and not in the middle of the first run.
    pub fn open(self) -> Result<Device, DeviceError> {
        match self {
            TrainingDevice::Cpu => Ok(Device::Cpu),
            TrainingDevice::Cuda(ordinal) => {
                if !candle_core::utils::cuda_is_available() {
                    return Err(DeviceError::NotCompiled(ordinal));
                }
                let open = |ordinal| -> candle_core::Result<Device> {
                    let dev = Device::new_cuda(ordinal)?;
                    Tensor::zeros(1, DType::F32, &dev)?.to_vec1::<f32>()?;
                    Ok(dev)
                };
                open(ordinal).map_err(|source| DeviceError::Open { ordinal, source })
            }
        }
    }
}

/// A short name of an opened device for reports (`cpu`, `cuda:0`).
pub fn name(device: &Device) -> String {
    match device.location() {
        candle_core::DeviceLocation::Cpu => "cpu".to_string(),
        candle_core::DeviceLocation::Cuda { gpu_id } => format!("cuda:{gpu_id}"),
        candle_core::DeviceLocation::Metal { gpu_id } => format!("metal:{gpu_id}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_accepted_spellings() {
        for (s, want) in [
            ("cpu", TrainingDevice::Cpu),
            (" CPU ", TrainingDevice::Cpu),
            ("cuda", TrainingDevice::Cuda(0)),
            ("cuda:0", TrainingDevice::Cuda(0)),
            ("CUDA:3", TrainingDevice::Cuda(3)),
        ] {
            assert_eq!(s.parse::<TrainingDevice>().ok(), Some(want), "{s:?}");
        }
        assert_eq!(TrainingDevice::default(), TrainingDevice::Cpu);
    }

    #[test]
    fn rejects_anything_else_naming_the_accepted_values() {
        for s in [
            "", "cuda:", "cuda:-1", "cuda:x", "cuda:1:2", "gpu", "cuda 0", "cuda:+1",
        ] {
            let err = s.parse::<TrainingDevice>().expect_err(s).to_string();
            assert!(
                err.contains(&format!("{s:?}")) && err.contains(ACCEPTED),
                "{s:?}: {err}"
            );
        }
    }

    #[test]
    fn display_round_trips() {
        for d in [
            TrainingDevice::Cpu,
            TrainingDevice::Cuda(0),
            TrainingDevice::Cuda(7),
        ] {
            assert_eq!(d.to_string().parse::<TrainingDevice>().ok(), Some(d));
        }
    }

    #[test]
    fn opening_follows_the_build() -> Result<(), DeviceError> {
        assert!(TrainingDevice::Cpu.open()?.is_cpu());
        assert_eq!(name(&Device::Cpu), "cpu");
        match TrainingDevice::Cuda(0).open() {
            // Without the `cuda` feature (CI): a clear error, never a silent CPU fallback.
            Err(DeviceError::NotCompiled(0)) => assert!(!candle_core::utils::cuda_is_available()),
            // A CUDA build: a GPU that opens is a CUDA device; a missing one is `Open`.
            Ok(dev) => assert!(dev.is_cuda()),
            Err(DeviceError::Open { ordinal: 0, .. }) => {
                assert!(candle_core::utils::cuda_is_available())
            }
            Err(e) => panic!("unexpected error: {e}"),
        }
        Ok(())
    }
}
