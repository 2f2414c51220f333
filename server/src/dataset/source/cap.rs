//! The cap on one array's size once read, checked from the headers before anything is
//! allocated. A zip member or HDF5 chunk compresses up to ~1000:1, so a few-megabyte upload
//! can declare gigabytes of zeros; the format checks bound the ratio to the stored bytes, this
//! bounds the absolute size, so the server (and the reader child, whose memory is limited
//! too) never tries to hold such an array.

use super::{ArrayInfo, Dtype, ImportError, bad_key};
use std::path::Path;

/// Default of `Settings::dataset_limits.max_array_bytes`: a 1M-step dataset with 1000 float
/// observation dimensions, or 1M 32×32 RGB frames, fits.
pub const DEFAULT_MAX_ARRAY_BYTES: u64 = 4 << 30;

/// Bytes `info` takes in memory once read: the stored element size, or the `f32` it becomes
/// when larger (`image` arrays stay `u8`, flags `bool`). `None` when it overflows.
fn bytes_once_read(info: &ArrayInfo, out_bytes: u64) -> Option<u64> {
    let stored = match info.dtype {
        Dtype::Int { bytes, .. } | Dtype::Float { bytes } => bytes as u64,
        Dtype::Bool | Dtype::Other(_) => 1,
    };
    (info.len()? as u64).checked_mul(stored.max(out_bytes))
}

/// Refuses an array that would be larger than `cap` once read, naming it.
pub(super) fn check(
    path: &Path,
    key: &str,
    info: &ArrayInfo,
    out_bytes: u64,
    cap: u64,
) -> Result<(), ImportError> {
    match bytes_once_read(info, out_bytes) {
        Some(b) if b <= cap => Ok(()),
        size => Err(bad_key(
            path,
            key,
            format_args!(
                "shape {:?} of {} is {} once read, over the limit of {} per array",
                info.shape,
                info.dtype,
                size.map_or_else(|| "more than 16 EiB".to_owned(), human),
                human(cap)
            ),
        )),
    }
}

/// `1.5 GiB`, `12 MiB`, `300 B`.
pub fn human(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["KiB", "MiB", "GiB", "TiB", "PiB"];
    if bytes < 1024 {
        return format!("{bytes} B");
    }
    let mut v = bytes as f64 / 1024.0;
    let mut unit = 0;
    while v >= 1024.0 && unit + 1 < UNITS.len() {
        v /= 1024.0;
        unit += 1;
    }
    if v < 10.0 && v.fract() > 0.05 {
        format!("{v:.1} {}", UNITS[unit])
    } else {
        format!("{v:.0} {}", UNITS[unit])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(shape: &[usize], dtype: Dtype) -> ArrayInfo {
        ArrayInfo {
            shape: shape.to_vec(),
            dtype,
        }
    }

    #[test]
    fn sizes_count_the_larger_of_stored_and_read_elements() {
        let p = Path::new("f.npz");
        let f64s = info(&[1000, 10], Dtype::Float { bytes: 8 });
        assert!(check(p, "actions", &f64s, 4, 80_000).is_ok());
        let e = check(p, "actions", &f64s, 4, 79_999)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "f.npz: key `actions`: shape [1000, 10] of float64 is 78 KiB once read, over the \
             limit of 78 KiB per array"
        );
        // int8 becomes f32: four bytes each in memory.
        let i8s = info(
            &[1000],
            Dtype::Int {
                signed: true,
                bytes: 1,
            },
        );
        assert!(check(p, "rewards", &i8s, 4, 3999).is_err());
        assert!(check(p, "rewards", &i8s, 1, 3999).is_ok());
        let huge = info(&[usize::MAX, 2], Dtype::Bool);
        let e = check(p, "terminals", &huge, 1, u64::MAX)
            .unwrap_err()
            .to_string();
        assert!(e.contains("more than 16 EiB"), "{e}");
        assert_eq!(human(4 << 30), "4 GiB");
        assert_eq!(human(1536 << 20), "1.5 GiB");
        assert_eq!(human(100), "100 B");
    }
}
