//! Where the login sends the browser afterwards (`next`): a path on this site, or `/`. The one
//! validator, used by the server's form login and by the login page alike.
//!
//! The target is resolved with the URL parser browsers follow (WHATWG, the `url` crate) against
//! the site's origin, and kept only when it stays on that origin. Before that, anything a
//! browser or proxy might read differently from the parser is refused: backslashes (browsers
//! read `/\host` as `//host`), control characters and whitespace (tabs and newlines are dropped
//! by the parser, so `/\t/host` would become `//host`), and their percent-encoded forms, which
//! a decoding proxy could turn back into them.

use url::Url;

/// Stands in for the site's origin: only "same origin or not" matters here, and the answer is
/// the path, so which origin it is does not.
const SITE: &str = "https://site.invalid/";

/// `next` as a same-origin path (`/path?query#fragment`, normalized), or `/`.
pub fn safe_next(next: &str) -> String {
    same_origin_path(next).unwrap_or_else(|| "/".to_owned())
}

fn same_origin_path(next: &str) -> Option<String> {
    if !next.starts_with('/') || next.starts_with("//") || next.len() > 2048 {
        return None;
    }
    if next.chars().any(suspicious) || decoded_has_suspicious(next) {
        return None;
    }
    let base = Url::parse(SITE).ok()?;
    let target = base.join(next).ok()?;
    if target.origin() != base.origin() || target.username() != "" || target.password().is_some() {
        return None;
    }
    // `/..//host` normalizes to the path `//host`, which a `Location` header would read as a
    // host: check the result, not only the input.
    let path = target.path();
    if !path.starts_with('/') || path.starts_with("//") {
        return None;
    }
    let mut out = path.to_owned();
    if let Some(q) = target.query() {
        out.push('?');
        out.push_str(q);
    }
    if let Some(f) = target.fragment() {
        out.push('#');
        out.push_str(f);
    }
    Some(out)
}

fn suspicious(c: char) -> bool {
    c == '\\' || c.is_control() || c.is_whitespace()
}

/// Whether percent-decoding (once, as a proxy might) gives a suspicious character or a `//`.
fn decoded_has_suspicious(s: &str) -> bool {
    let bytes = s.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%'
            && let (Some(h), Some(l)) = (
                bytes.get(i + 1).copied().and_then(hex),
                bytes.get(i + 2).copied().and_then(hex),
            )
        {
            decoded.push((h * 16 + l) as u8);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    let text = String::from_utf8_lossy(&decoded);
    text.chars().any(suspicious) || text.contains("//")
}

#[cfg(test)]
mod tests {
    use super::safe_next;

    #[test]
    fn same_origin_paths_pass() {
        for (given, want) in [
            ("/", "/"),
            ("/projects/3/annotate", "/projects/3/annotate"),
            ("/?a=1", "/?a=1"),
            (
                "/projects/1/annotate?expert=gold#top",
                "/projects/1/annotate?expert=gold#top",
            ),
            ("/a/./b/../c", "/a/c"),
            ("/caf%C3%A9", "/caf%C3%A9"),
        ] {
            assert_eq!(safe_next(given), want, "{given:?}");
        }
    }

    #[test]
    fn hostile_targets_fall_back_to_the_root() {
        for hostile in [
            "",
            "//evil.example",
            "///evil.example",
            "/\\evil.example",
            "\\/\\/evil.example",
            "\\\\evil.example",
            "/%09/evil.example",
            "/\t/evil.example",
            "/\n/evil.example",
            "/\r\n/evil.example",
            " /evil",
            "/%2F/evil.example",
            "/%2f%2fevil.example",
            "/%5Cevil.example",
            "/%5cevil.example",
            "/%0d%0aSet-Cookie:x=1",
            "/..//evil.example",
            "/.//evil.example",
            "/a/../..//evil.example",
            "https://evil.example",
            "http://evil.example/",
            "https:evil.example",
            "HTTPS://evil.example",
            "javascript:alert(1)",
            "JaVaScRiPt:alert(1)",
            " javascript:alert(1)",
            "data:text/html,<script>alert(1)</script>",
            "evil.example",
            "projects/1",
            "/\u{3000}/evil.example",
            "/\u{0}/evil",
            "/x\u{7f}",
        ] {
            assert_eq!(safe_next(hostile), "/", "{hostile:?}");
        }
        assert_eq!(safe_next(&format!("/{}", "a".repeat(5000))), "/");
    }
}
