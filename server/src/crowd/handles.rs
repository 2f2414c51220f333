//! Opaque query handles: the number an annotator sees for a query is an FF1 encryption of its
//! id, tweaked by the annotator's id, so neither the order ids were made in nor a comparison
//! between colluding annotators gives a gold query away. Admins see the real ids.
//!
//! FF1 (NIST SP 800-38G) over 31 binary digits keeps a handle a non-negative `i32`, so the wire
//! types and paths keep their shape; the permutation is keyed by the store's secret
//! (`store::secrets`), so every replica agrees.

use aes::Aes256;
use fpe::ff1::{FF1, FlexibleNumeralString};

/// Binary digits of a handle: every non-negative `i32`.
const BITS: usize = 31;

pub struct QueryHandles {
    cipher: FF1<Aes256>,
}

impl std::fmt::Debug for QueryHandles {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("QueryHandles(..)")
    }
}

impl QueryHandles {
    pub fn new(key: &[u8; 32]) -> Self {
        Self {
            // Radix 2 is always valid for FF1.
            cipher: FF1::new(key, 2).expect("radix 2"),
        }
    }

    /// From a hex key as the store keeps it.
    pub fn from_hex(key: &str) -> anyhow::Result<Self> {
        let bytes: [u8; 32] = hex::decode(key.trim())?
            .try_into()
            .map_err(|_| anyhow::anyhow!("the query-handle key must be 32 bytes"))?;
        Ok(Self::new(&bytes))
    }

    /// What `user` sees for query `id` (ids are non-negative).
    pub fn seal(&self, user: i32, id: i32) -> i32 {
        self.run(user, id, true).unwrap_or(id)
    }

    /// The query id behind a handle `user` was given; `None` for a negative number, which
    /// nobody is ever given.
    pub fn open(&self, user: i32, handle: i32) -> Option<i32> {
        self.run(user, handle, false)
    }

    fn run(&self, user: i32, x: i32, encrypt: bool) -> Option<i32> {
        let x = u32::try_from(x).ok()?;
        let digits: Vec<u16> = (0..BITS).map(|i| ((x >> i) & 1) as u16).collect();
        let ns = FlexibleNumeralString::from(digits);
        let tweak = user.to_le_bytes();
        // Both only fail on digits outside the radix or a length FF1 refuses, neither of
        // which 31 binary digits can be.
        let out = if encrypt {
            self.cipher.encrypt(&tweak, &ns)
        } else {
            self.cipher.decrypt(&tweak, &ns)
        }
        .ok()?;
        let out: Vec<u16> = out.into();
        let v = out
            .iter()
            .enumerate()
            .fold(0u32, |acc, (i, &d)| acc | (u32::from(d & 1) << i));
        i32::try_from(v).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn handles() -> QueryHandles {
        QueryHandles::new(&[7; 32])
    }

    #[test]
    fn opening_a_sealed_id_gives_it_back() {
        let h = handles();
        for user in [1, 2, 99] {
            for id in [0, 1, 2, 3, 1000, 123_456, i32::MAX] {
                let sealed = h.seal(user, id);
                assert!(sealed >= 0);
                assert_eq!(h.open(user, sealed), Some(id), "user {user} id {id}");
            }
        }
    }

    #[test]
    fn handles_hide_the_order_and_differ_between_annotators() {
        let h = handles();
        let a: Vec<i32> = (1..=50).map(|id| h.seal(3, id)).collect();
        let b: Vec<i32> = (1..=50).map(|id| h.seal(4, id)).collect();
        // Consecutive ids do not give increasing handles...
        let rising = a.windows(2).filter(|w| w[1] > w[0]).count();
        assert!((10..=40).contains(&rising), "{rising} of 49 steps rise");
        // ...are all distinct (a permutation)...
        let mut sorted = a.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 50);
        // ...and another annotator's handles for the same queries share nothing.
        assert!(a.iter().zip(&b).all(|(x, y)| x != y));
        assert_ne!(h.seal(3, 5), QueryHandles::new(&[8; 32]).seal(3, 5));
    }

    #[test]
    fn negative_numbers_open_to_nothing() {
        assert_eq!(handles().open(1, -5), None);
    }
}
