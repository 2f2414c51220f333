//! Label exports: the JSONL format (which also imports back; raw or aggregated per query), the zip of pickled numpy
//! arrays the released Clean-Offline-RLHF label sets use, and PASCAL VOC for visual feedback.

pub mod aggregated;
pub mod clean_offline;
pub mod jsonl;
pub mod pickle;
pub mod voc;
