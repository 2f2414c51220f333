//! Login throttling. Every attempt on an account is counted BEFORE its password is checked
//! (reserved, then verified, then cleared on success), so a parallel burst gets no more guesses
//! than a sequential one. The first [`Policy::free_failures`] attempts since the last success
//! are free; after the n-th (n ≥ K) the account takes no attempt for `base · 2^(n-K)`, capped
//! at `max_delay`, even with the right password (429 with `Retry-After`). Failures forgotten
//! after [`FORGET_AFTER`] of quiet.
//!
//! Real accounts keep this state in their `users` row (`failed_logins`,
//! `login_blocked_until`): it holds across replicas and `unirlhf user unlock` clears it from
//! another process. Made-up names get the same treatment in a bounded in-memory table
//! ([`UnknownNames`], oldest entries evicted first), so answers do not tell which names exist.

use crate::store::{StoreResult, users};
use sea_orm::ConnectionTrait;
use std::collections::{BTreeMap, HashMap};
use std::sync::Mutex;
use std::time::Duration;

/// Quiet time after which an account's failures are forgotten.
pub const FORGET_AFTER: Duration = Duration::from_secs(24 * 3600);
/// Entries of [`UnknownNames`]; a spray of made-up names evicts the oldest.
pub const MAX_UNKNOWN_NAMES: usize = 10_000;

/// How hard failures are punished (from `Settings`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Policy {
    /// K: attempts without a delay.
    pub free_failures: u32,
    pub base_delay: Duration,
    pub max_delay: Duration,
}

/// An account's counter: attempts since the last success, and Unix ms before which no attempt
/// is taken (the last attempt's time while below K).
pub type State = (i32, i64);

impl Policy {
    /// How long the account is closed after its `attempts`-th attempt since the last success.
    pub fn delay(&self, attempts: u32) -> Duration {
        let Some(over) = attempts.checked_sub(self.free_failures) else {
            return Duration::ZERO;
        };
        let factor = 1u32.checked_shl(over.min(31)).unwrap_or(u32::MAX);
        self.base_delay
            .checked_mul(factor)
            .unwrap_or(self.max_delay)
            .min(self.max_delay)
    }

    /// The state after one more attempt at `now`, or how long to wait for it.
    pub fn reserve(&self, (attempts, until): State, now: i64) -> Result<State, Duration> {
        if until > now {
            return Err(Duration::from_millis((until - now) as u64));
        }
        let forget = i64::try_from(FORGET_AFTER.as_millis()).unwrap_or(i64::MAX);
        let previous = if now.saturating_sub(until) > forget {
            0
        } else {
            attempts.max(0)
        };
        let attempts = previous.saturating_add(1);
        let delay = self.delay(attempts as u32).as_millis();
        let until = now.saturating_add(i64::try_from(delay).unwrap_or(i64::MAX));
        Ok((attempts, until))
    }
}

/// Reserves an attempt on account `user_id` whose row read `seen`: `Err(wait)` while it is
/// closed. A compare-and-swap on the row, retried when another attempt got there first, so it
/// needs no lock and holds across replicas.
pub async fn reserve_account(
    db: &impl ConnectionTrait,
    policy: &Policy,
    user_id: i32,
    mut seen: State,
) -> StoreResult<Result<(), Duration>> {
    // Each retry means another attempt was counted meanwhile; a burst of N retries N times
    // at most, so the bound is only a guard.
    for _ in 0..1000 {
        let next = match policy.reserve(seen, crate::now_ms()) {
            Ok(next) => next,
            Err(wait) => return Ok(Err(wait)),
        };
        if users::swap_login_state(db, user_id, seen, next).await? {
            return Ok(Ok(()));
        }
        match users::login_state(db, user_id).await? {
            Some(s) => seen = s,
            // The account is gone: nothing to guess.
            None => return Ok(Err(policy.max_delay)),
        }
    }
    Ok(Err(policy.base_delay.max(Duration::from_secs(1))))
}

/// The same counters for names no account has, by a hash of the name, in this process only.
#[derive(Default)]
pub struct UnknownNames {
    table: Mutex<Table>,
}

#[derive(Default)]
struct Table {
    /// Name hash → (state, serial of its last touch).
    entries: HashMap<[u8; 32], (State, u64)>,
    /// Serial → name hash, oldest first.
    by_age: BTreeMap<u64, [u8; 32]>,
    serial: u64,
}

impl UnknownNames {
    fn key(name: &str) -> [u8; 32] {
        use sha2::{Digest, Sha256};
        Sha256::digest(name.trim().to_lowercase().as_bytes()).into()
    }

    /// Whether `name` is closed now, without counting an attempt.
    pub fn closed(&self, policy: &Policy, name: &str, now: i64) -> Option<Duration> {
        let table = self.table.lock().ok()?;
        let (state, _) = table.entries.get(&Self::key(name))?;
        policy.reserve(*state, now).err()
    }

    /// Counts an attempt on `name`, or says how long to wait.
    pub fn reserve(&self, policy: &Policy, name: &str, now: i64) -> Result<(), Duration> {
        let Ok(mut table) = self.table.lock() else {
            return Ok(());
        };
        let key = Self::key(name);
        let (seen, old_serial) = table.entries.get(&key).copied().unwrap_or(((0, 0), 0));
        let next = policy.reserve(seen, now)?;
        table.by_age.remove(&old_serial);
        while table.entries.len() >= MAX_UNKNOWN_NAMES && !table.entries.contains_key(&key) {
            let Some((_, oldest)) = table.by_age.pop_first() else {
                break;
            };
            table.entries.remove(&oldest);
        }
        table.serial += 1;
        let serial = table.serial;
        table.entries.insert(key, (next, serial));
        table.by_age.insert(serial, key);
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.table.lock().map_or(0, |t| t.entries.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const POLICY: Policy = Policy {
        free_failures: 3,
        base_delay: Duration::from_secs(1),
        max_delay: Duration::from_secs(60),
    };

    #[test]
    fn delays_double_after_the_free_failures_up_to_the_cap() {
        let secs: Vec<u64> = (0..12).map(|n| POLICY.delay(n).as_secs()).collect();
        assert_eq!(secs, [0, 0, 0, 1, 2, 4, 8, 16, 32, 60, 60, 60]);
        assert_eq!(POLICY.delay(u32::MAX), POLICY.max_delay);
    }

    #[test]
    fn reserving_counts_first_and_refuses_while_closed() {
        let mut s = (0, 0);
        let now = 1_000_000;
        for n in 1..=3 {
            s = POLICY.reserve(s, now).expect("free attempt");
            assert_eq!(s.0, n);
        }
        // The third attempt closed the account for 1 s, whatever its password was.
        assert_eq!(s.1, now + 1000);
        assert_eq!(
            POLICY.reserve(s, now + 400),
            Err(Duration::from_millis(600))
        );
        s = POLICY.reserve(s, now + 1000).expect("open again");
        assert_eq!(s, (4, now + 1000 + 2000));
        // A day of quiet forgets the failures.
        let later = now + 3000 + FORGET_AFTER.as_millis() as i64 + 1;
        assert_eq!(POLICY.reserve(s, later), Ok((1, later)));
    }

    #[test]
    fn unknown_names_are_throttled_alike_and_bounded() {
        let t = UnknownNames::default();
        let now = 5_000_000;
        for _ in 0..3 {
            assert!(t.reserve(&POLICY, "Nobody", now).is_ok());
        }
        assert!(t.closed(&POLICY, " nobody ", now).is_some());
        assert!(t.reserve(&POLICY, "nobody", now).is_err());
        assert!(t.closed(&POLICY, "somebody", now).is_none());
        for i in 0..MAX_UNKNOWN_NAMES + 10 {
            let _ = t.reserve(&POLICY, &format!("spray-{i}"), now);
        }
        assert_eq!(t.len(), MAX_UNKNOWN_NAMES);
        // The oldest went first: the first name and the first sprayed ones.
        assert!(t.closed(&POLICY, "nobody", now).is_none());
        assert!(t.reserve(&POLICY, "spray-0", now).is_ok());
        let last = format!("spray-{}", MAX_UNKNOWN_NAMES + 9);
        let table = t.table.lock().unwrap();
        assert!(table.entries.contains_key(&UnknownNames::key(&last)));
        assert_eq!(table.entries.len(), table.by_age.len());
    }
}
