//! PASCAL VOC export of visual feedback: a zip with `Annotations/{id}.xml` (one per labelled
//! frame, the boxes of every label on that frame), `JPEGImages/{id}.jpg` (the frame),
//! `ImageSets/Main/trainval.txt` (the image ids) with one `{class}_trainval.txt` per class
//! (`id 1` when the image has that class, `id -1` otherwise, as in the devkit), and
//! `labelmap.txt` (`name:r,g,b::`, the CVAT/Datumaro layout, background first). Class names
//! are the project's, free text: in file names they pass through [`super::safe_name`] (and a
//! suffix when two come out alike); in the XML and the label map they are kept as written.
//!
//! Stored boxes are continuous pixel edges `[x0, x1) × [y0, y1)` of the original frame; VOC
//! wants 1-based inclusive integer pixels, so a box covers `floor(x0)+1 ..= ceil(x1)`, clamped
//! to `1..=width` (and the same for y). The image id is the frame's global step, zero-padded.

use std::collections::BTreeMap;
use std::io::Write;

use quick_xml::escape::escape;
use zip::write::SimpleFileOptions;

use crate::feedback::VisualBox;

/// A labelled frame: its pixels (`H × W × C`, u8) and boxes.
pub struct VocImage<'a> {
    pub step: i64,
    pub pixels: &'a [u8],
    pub boxes: Vec<VisualBox>,
}

/// Image size `(width, height, depth)`.
pub type Size = (u32, u32, u32);

/// VOC's 1-based inclusive pixel box for a stored box, clamped to the image.
pub fn voc_box(b: &VisualBox, width: u32, height: u32) -> [u32; 4] {
    let clamp = |v: f64, hi: u32| (v.max(1.0) as u32).min(hi.max(1));
    let x0 = clamp(b.xmin.floor() + 1.0, width);
    let y0 = clamp(b.ymin.floor() + 1.0, height);
    let x1 = clamp(b.xmax.ceil(), width).max(x0);
    let y1 = clamp(b.ymax.ceil(), height).max(y0);
    [x0, y0, x1, y1]
}

pub fn image_id(step: i64) -> String {
    format!("{step:08}")
}

/// The annotation XML of one image, with the devkit's fields.
pub fn annotation_xml(
    id: &str,
    (w, h, depth): Size,
    boxes: &[VisualBox],
    database: &str,
) -> String {
    let mut x = String::new();
    x.push_str("<annotation>\n");
    x.push_str("  <folder>JPEGImages</folder>\n");
    x.push_str(&format!("  <filename>{id}.jpg</filename>\n"));
    x.push_str(&format!(
        "  <source>\n    <database>{}</database>\n    <annotation>unirlhf</annotation>\n    <image>{}</image>\n  </source>\n",
        escape(database),
        escape(database)
    ));
    x.push_str(&format!(
        "  <size>\n    <width>{w}</width>\n    <height>{h}</height>\n    <depth>{depth}</depth>\n  </size>\n"
    ));
    x.push_str("  <segmented>0</segmented>\n");
    for b in boxes {
        let [x0, y0, x1, y1] = voc_box(b, w, h);
        x.push_str(&format!(
            "  <object>\n    <name>{}</name>\n    <pose>Unspecified</pose>\n    <truncated>0</truncated>\n    <difficult>0</difficult>\n    <bndbox>\n      <xmin>{x0}</xmin>\n      <ymin>{y0}</ymin>\n      <xmax>{x1}</xmax>\n      <ymax>{y1}</ymax>\n    </bndbox>\n  </object>\n",
            escape(b.class.as_str())
        ));
    }
    x.push_str("</annotation>\n");
    x
}

/// A distinct colour per class for `labelmap.txt`.
fn colour(i: usize) -> [u8; 3] {
    let h = (i as u32).wrapping_mul(2_654_435_761);
    [(h >> 16) as u8, (h >> 8) as u8, h as u8]
}

pub fn labelmap(classes: &[String]) -> String {
    let mut s = String::from("# label:color_rgb:parts:actions\nbackground:0,0,0::\n");
    for (i, c) in classes.iter().enumerate() {
        let [r, g, b] = colour(i + 1);
        s.push_str(&format!("{c}:{r},{g},{b}::\n"));
    }
    s
}

fn jpeg(pixels: &[u8], (w, h, depth): Size) -> anyhow::Result<Vec<u8>> {
    let color = match depth {
        1 => jpeg_encoder::ColorType::Luma,
        3 => jpeg_encoder::ColorType::Rgb,
        4 => jpeg_encoder::ColorType::Rgba,
        d => anyhow::bail!("frames with {d} channels cannot be written as JPEG"),
    };
    let mut out = Vec::new();
    jpeg_encoder::Encoder::new(&mut out, 95).encode(
        pixels,
        u16::try_from(w)?,
        u16::try_from(h)?,
        color,
    )?;
    Ok(out)
}

/// Merges boxes of several labels that fall on the same frame.
pub fn by_frame(
    labels: impl IntoIterator<Item = (i64, Vec<VisualBox>)>,
) -> BTreeMap<i64, Vec<VisualBox>> {
    let mut frames: BTreeMap<i64, Vec<VisualBox>> = BTreeMap::new();
    for (start, boxes) in labels {
        for b in boxes {
            frames.entry(start + b.t).or_default().push(b);
        }
    }
    frames
}

/// Each class's name in `ImageSets/Main/{name}_trainval.txt`: one safe path component, unique
/// (a zip may not hold two entries of one name).
fn class_files(classes: &[String]) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    classes
        .iter()
        .map(|c| {
            let base = super::safe_name(c, "class");
            let mut name = base.clone();
            let mut n = 2;
            while !seen.insert(name.to_ascii_lowercase()) {
                name = format!("{base}_{n}");
                n += 1;
            }
            name
        })
        .collect()
}

/// Builds the zip.
pub fn write_zip(
    images: &[VocImage],
    size: Size,
    classes: &[String],
    database: &str,
) -> anyhow::Result<Vec<u8>> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let deflate = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let stored = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let mut ids = Vec::with_capacity(images.len());
    for img in images {
        let id = image_id(img.step);
        zip.start_file(format!("Annotations/{id}.xml"), deflate)?;
        zip.write_all(annotation_xml(&id, size, &img.boxes, database).as_bytes())?;
        zip.start_file(format!("JPEGImages/{id}.jpg"), stored)?;
        zip.write_all(&jpeg(img.pixels, size)?)?;
        ids.push(id);
    }
    zip.start_file("ImageSets/Main/trainval.txt", deflate)?;
    zip.write_all(
        ids.iter()
            .map(|i| format!("{i}\n"))
            .collect::<String>()
            .as_bytes(),
    )?;
    for (c, file) in classes.iter().zip(class_files(classes)) {
        zip.start_file(format!("ImageSets/Main/{file}_trainval.txt"), deflate)?;
        let lines: String = images
            .iter()
            .zip(&ids)
            .map(|(img, id)| {
                let has = img.boxes.iter().any(|b| &b.class == c);
                format!("{id} {}\n", if has { " 1" } else { "-1" })
            })
            .collect();
        zip.write_all(lines.as_bytes())?;
    }
    zip.start_file("labelmap.txt", deflate)?;
    zip.write_all(labelmap(classes).as_bytes())?;
    Ok(zip.finish()?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(class: &str, c: [f64; 4]) -> VisualBox {
        VisualBox {
            t: 0,
            class: class.into(),
            xmin: c[0],
            ymin: c[1],
            xmax: c[2],
            ymax: c[3],
        }
    }

    #[test]
    fn boxes_become_one_based_inclusive_pixels_clamped_to_the_image() {
        assert_eq!(
            voc_box(&b("a", [0.0, 0.0, 16.0, 12.0]), 16, 12),
            [1, 1, 16, 12]
        );
        assert_eq!(voc_box(&b("a", [2.0, 3.0, 5.0, 7.0]), 16, 12), [3, 4, 5, 7]);
        assert_eq!(voc_box(&b("a", [2.4, 3.6, 4.2, 7.0]), 16, 12), [3, 4, 5, 7]);
        // A sliver inside one pixel still covers that pixel.
        assert_eq!(
            voc_box(&b("a", [15.2, 11.5, 15.9, 11.9]), 16, 12),
            [16, 12, 16, 12]
        );
    }

    /// The devkit's annotation fields (VOCdevkit `VOCreadxml` / the VOC2012 XML files).
    #[test]
    fn annotation_has_the_devkit_fields() {
        let x = annotation_xml(
            "00000042",
            (16, 12, 3),
            &[b("a<b", [1.0, 2.0, 8.0, 9.0])],
            "demo & co",
        );
        for field in [
            "<annotation>",
            "<folder>JPEGImages</folder>",
            "<filename>00000042.jpg</filename>",
            "<source>",
            "<database>demo &amp; co</database>",
            "<size>",
            "<width>16</width>",
            "<height>12</height>",
            "<depth>3</depth>",
            "<segmented>0</segmented>",
            "<object>",
            "<name>a&lt;b</name>",
            "<pose>Unspecified</pose>",
            "<truncated>0</truncated>",
            "<difficult>0</difficult>",
            "<bndbox>",
            "<xmin>2</xmin>",
            "<ymin>3</ymin>",
            "<xmax>8</xmax>",
            "<ymax>9</ymax>",
        ] {
            assert!(x.contains(field), "missing {field} in\n{x}");
        }
        assert_eq!(x.matches("<object>").count(), 1);
    }

    #[test]
    fn hostile_class_names_stay_inside_image_sets() -> anyhow::Result<()> {
        let px = vec![0u8; 4 * 4 * 3];
        let images = [VocImage {
            step: 1,
            pixels: &px,
            boxes: vec![b("a/b", [0.0, 0.0, 2.0, 2.0])],
        }];
        let classes: Vec<String> = ["../../evil", "a/b", "a_b", "C:\\x", "..", "\0"]
            .map(String::from)
            .to_vec();
        let bytes = write_zip(&images, (4, 4, 3), &classes, "../../db")?;
        let z = zip::ZipArchive::new(std::io::Cursor::new(bytes))?;
        let mut sets: Vec<&str> = z
            .file_names()
            .filter_map(|n| n.strip_prefix("ImageSets/Main/"))
            .collect();
        sets.sort();
        assert_eq!(
            sets,
            [
                "C_x_trainval.txt",
                "a_b_2_trainval.txt",
                "a_b_trainval.txt",
                "class_2_trainval.txt",
                "class_trainval.txt",
                "evil_trainval.txt",
                "trainval.txt",
            ]
        );
        Ok(())
    }

    #[test]
    fn zip_layout_and_class_lists() -> anyhow::Result<()> {
        let px = vec![128u8; 16 * 12 * 3];
        let images = [
            VocImage {
                step: 7,
                pixels: &px,
                boxes: vec![b("agent", [0.0, 0.0, 4.0, 4.0])],
            },
            VocImage {
                step: 9,
                pixels: &px,
                boxes: vec![b("goal", [1.0, 1.0, 3.0, 3.0])],
            },
        ];
        let classes = vec!["agent".to_string(), "goal".to_string()];
        let bytes = write_zip(&images, (16, 12, 3), &classes, "demo")?;
        let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes))?;
        let mut names: Vec<String> = z.file_names().map(String::from).collect();
        names.sort();
        assert_eq!(
            names,
            [
                "Annotations/00000007.xml",
                "Annotations/00000009.xml",
                "ImageSets/Main/agent_trainval.txt",
                "ImageSets/Main/goal_trainval.txt",
                "ImageSets/Main/trainval.txt",
                "JPEGImages/00000007.jpg",
                "JPEGImages/00000009.jpg",
                "labelmap.txt",
            ]
        );
        let read = |z: &mut zip::ZipArchive<_>, n: &str| -> anyhow::Result<Vec<u8>> {
            let mut f = z.by_name(n)?;
            let mut v = Vec::new();
            std::io::Read::read_to_end(&mut f, &mut v)?;
            Ok(v)
        };
        assert_eq!(
            read(&mut z, "ImageSets/Main/agent_trainval.txt")?,
            b"00000007  1\n00000009 -1\n"
        );
        assert_eq!(
            &read(&mut z, "JPEGImages/00000007.jpg")?[..2],
            &[0xFF, 0xD8]
        );
        assert!(
            String::from_utf8(read(&mut z, "labelmap.txt")?)?
                .starts_with("# label:color_rgb:parts:actions\nbackground:0,0,0::\nagent:")
        );
        Ok(())
    }
}
