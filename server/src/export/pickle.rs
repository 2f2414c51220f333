//! Python pickles of numpy arrays, the file format of the Clean-Offline-RLHF label sets: a
//! writer for the arrays our export produces ([`write`]) and a restricted reader for the ones
//! researchers bring ([`read`]). The reader is its own small machine because no crate fits:
//! `serde-pickle` forgets which global a `REDUCE` called and replaces an object by its `BUILD`
//! state, which loses the dtype of every numpy array, and candle's reader lacks the bytes and
//! framing opcodes of protocols 3 to 5.

pub mod read;
mod write;

pub use read::{Array, Elements, PickleError, read_array};
pub use write::{i32_array, i64_array};
