//! The Clean-Offline-RLHF label files: a zip of three pickled numpy arrays in the folder and
//! under the names its loader looks for: `{env}_human_labels/human_label_domain_{domain}_env_
//! {env}_num_{N}_len_{H}_{id}.pkl` (int64 `(N,)`: 0 = first better, 1 = second better, -1 =
//! equal) and `indices_1_...` / `indices_2_...` (int32 `(N,)` segment starts). The starts are
//! positions in D4RL's `qlearning_dataset` output, which that loader indexes, not in the raw
//! file ([`crate::dataset::qlearning`]); a label whose segment holds a step that function drops
//! cannot be written there and is left out (the caller reports how many). Domain and env are
//! the dataset's, chosen by whoever uploaded it: they pass through [`super::safe_name`].

pub mod read;

use super::pickle;
use crate::dataset::qlearning::QIndex;
use crate::feedback;
use crate::store::labels::LabelRow;
use std::io::Write;
use zip::write::SimpleFileOptions;

/// The zip entries: the folder, then the label, `indices_1` and `indices_2` files.
pub fn file_names(domain: &str, env: &str, n: usize, h: i32, id: i32) -> [String; 3] {
    let (domain, env) = (
        super::safe_name(domain, "custom"),
        super::safe_name(env, "custom"),
    );
    let tail = format!("domain_{domain}_env_{env}_num_{n}_len_{h}_{id}.pkl");
    let dir = format!("{env}_human_labels");
    [
        format!("{dir}/human_label_{tail}"),
        format!("{dir}/indices_1_{tail}"),
        format!("{dir}/indices_2_{tail}"),
    ]
}

/// A built export.
pub struct Export {
    pub zip: Vec<u8>,
    /// Labels written.
    pub written: usize,
    /// Labels left out: a segment holds a step `qlearning_dataset` drops.
    pub left_out: usize,
}

/// Builds the zip. Rows must be comparative labels of one project of segments of length `h`;
/// `index` is its dataset's ([`crate::store::datasets::qindex`]).
pub fn write_zip(
    rows: &[LabelRow],
    domain: &str,
    env: &str,
    h: i32,
    id: i32,
    index: &QIndex,
) -> anyhow::Result<Export> {
    let mut labels = Vec::with_capacity(rows.len());
    let mut i1 = Vec::with_capacity(rows.len());
    let mut i2 = Vec::with_capacity(rows.len());
    let len = i64::from(h);
    for row in rows {
        let (Ok(a), Ok(b)) = (
            index.to_q(row.query.start_0, len),
            index.to_q(row.query.start_1, len),
        ) else {
            continue;
        };
        let value: serde_json::Value = serde_json::from_str(&row.label.value)?;
        let pair = feedback::comparative(&value).map_err(anyhow::Error::msg)?;
        labels.push(feedback::comparative_code(pair));
        i1.push(i32::try_from(a)?);
        i2.push(i32::try_from(b)?);
    }
    let names = file_names(domain, env, labels.len(), h, id);
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in names.iter().zip([
        pickle::i64_array(&labels),
        pickle::i32_array(&i1),
        pickle::i32_array(&i2),
    ]) {
        zip.start_file(name.as_str(), opts)?;
        zip.write_all(&bytes)?;
    }
    Ok(Export {
        zip: zip.finish()?.into_inner(),
        written: labels.len(),
        left_out: rows.len() - labels.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::file_names;

    #[test]
    fn hostile_domain_and_env_stay_inside_the_file_name() {
        let names = file_names("../../evil", "C:\\x/y", 3, 50, 7);
        assert_eq!(
            names[0],
            "C_x_y_human_labels/human_label_domain_evil_env_C_x_y_num_3_len_50_7.pkl"
        );
        for n in &names {
            let (dir, file) = n.split_once('/').unwrap();
            for part in [dir, file] {
                assert!(
                    !part.contains(['/', '\\', ':']) && !part.contains(".."),
                    "{n}"
                );
            }
        }
    }
}
