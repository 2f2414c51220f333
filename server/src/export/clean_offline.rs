//! The Clean-Offline-RLHF label files: a zip of three pickled numpy arrays named as its loader
//! expects: `human_label_domain_{domain}_env_{env}_num_{N}_len_{H}_{id}.pkl` (int64 `(N,)`:
//! 0 = first better, 1 = second better, -1 = equal) and `indices_1_...` / `indices_2_...`
//! (int32 `(N,)` segment start steps in the dataset's flat order). Domain and env are the
//! dataset's, chosen by whoever uploaded it: they pass through [`super::safe_name`].

use super::pickle;
use crate::feedback;
use crate::store::labels::LabelRow;
use std::io::Write;
use zip::write::SimpleFileOptions;

pub fn file_names(domain: &str, env: &str, n: usize, h: i32, id: i32) -> [String; 3] {
    let (domain, env) = (
        super::safe_name(domain, "custom"),
        super::safe_name(env, "custom"),
    );
    let tail = format!("domain_{domain}_env_{env}_num_{n}_len_{h}_{id}.pkl");
    [
        format!("human_label_{tail}"),
        format!("indices_1_{tail}"),
        format!("indices_2_{tail}"),
    ]
}

/// Builds the zip. Rows must be comparative labels of one project.
pub fn write_zip(
    rows: &[LabelRow],
    domain: &str,
    env: &str,
    h: i32,
    id: i32,
) -> anyhow::Result<Vec<u8>> {
    let mut labels = Vec::with_capacity(rows.len());
    let mut i1 = Vec::with_capacity(rows.len());
    let mut i2 = Vec::with_capacity(rows.len());
    for row in rows {
        let value: serde_json::Value = serde_json::from_str(&row.label.value)?;
        let pair = feedback::comparative(&value).map_err(anyhow::Error::msg)?;
        labels.push(feedback::comparative_code(pair));
        i1.push(i32::try_from(row.query.start_0)?);
        i2.push(i32::try_from(row.query.start_1)?);
    }
    let names = file_names(domain, env, rows.len(), h, id);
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
    Ok(zip.finish()?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::file_names;

    #[test]
    fn hostile_domain_and_env_stay_inside_the_file_name() {
        let names = file_names("../../evil", "C:\\x/y", 3, 50, 7);
        assert_eq!(
            names[0],
            "human_label_domain_evil_env_C_x_y_num_3_len_50_7.pkl"
        );
        for n in &names {
            assert!(!n.contains(['/', '\\', ':']) && !n.contains(".."), "{n}");
        }
    }
}
