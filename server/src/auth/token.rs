//! Random bearer secrets (session cookies, API tokens) and the hashes the store keeps of them.

use base64::Engine;
use rand::RngCore;
use sha2::{Digest, Sha256};

/// 256 random bits, URL-safe base64.
pub fn generate() -> String {
    let mut bytes = [0u8; 32];
    rand::rngs::OsRng.fill_bytes(&mut bytes);
    base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(bytes)
}

/// A fresh session token for account `user_id`: the id in front lets the annotators' hot routes
/// check the session inside their first statement ([`crate::auth::Caller`]); the hash the store
/// keeps covers the whole token, so the id cannot be changed.
pub fn session_token(user_id: i32) -> String {
    format!("{user_id}.{}", generate())
}

/// The account id a session token names, if it has the form of [`session_token`] (older
/// sessions do not).
pub fn session_user_id(token: &str) -> Option<i32> {
    let (digits, secret) = token.split_once('.')?;
    let id: i32 = digits.parse().ok()?;
    // One spelling per id ("07" or "+7" is no claim).
    (id > 0 && !secret.is_empty() && id.to_string() == digits).then_some(id)
}

/// A fresh API token; the prefix lets secret scanners and people recognize it.
pub fn generate_api_token() -> String {
    format!("urlhf_{}", generate())
}

/// SHA-256, hex. Tokens are high-entropy, so a fast hash is enough (unlike passwords).
pub fn hash(token: &str) -> String {
    hex::encode(Sha256::digest(token.as_bytes()))
}

/// A random password for the first admin on a loopback-only start.
pub fn generate_password() -> String {
    let mut bytes = [0u8; 12];
    rand::rngs::OsRng.fill_bytes(&mut bytes);
    base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn session_tokens_name_their_account() {
        let t = session_token(42);
        assert_eq!(session_user_id(&t), Some(42));
        assert_ne!(session_token(42), t);
        for other in [
            "", "abc", "42", "42.", ".x", "0.x", "-1.x", "07.x", "+7.x", "x.y",
        ] {
            assert_eq!(session_user_id(other), None, "{other}");
        }
        // Older sessions are plain base64 (no dot).
        assert_eq!(session_user_id(&generate()), None);
    }
}
