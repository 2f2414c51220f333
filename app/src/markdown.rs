//! Safe Markdown rendering for project instructions, on the server (the browser gets the HTML).
//!
//! Instructions are written by admins but shown to every annotator through `inner_html`, so the
//! output must not be able to run script: raw HTML is shown as text, and link or image targets
//! with a scheme other than http, https or mailto are dropped (relative URLs stay).

use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd, html};

/// Renders Markdown to HTML that is safe to insert into the page.
pub fn render_markdown(src: &str) -> String {
    let options = Options::ENABLE_TABLES
        | Options::ENABLE_STRIKETHROUGH
        | Options::ENABLE_TASKLISTS
        | Options::ENABLE_SMART_PUNCTUATION;
    // One entry per open link or image: whether its start tag was kept, so the matching end tag
    // is dropped along with it. Links and images nest properly, so a stack is enough.
    let mut kept: Vec<bool> = Vec::new();
    let events = Parser::new_ext(src, options).filter_map(|event| match event {
        Event::Html(s) | Event::InlineHtml(s) => Some(Event::Text(s)),
        // The escaped HTML of a block becomes ordinary paragraph text.
        Event::Start(Tag::HtmlBlock) => Some(Event::Start(Tag::Paragraph)),
        Event::End(TagEnd::HtmlBlock) => Some(Event::End(TagEnd::Paragraph)),
        Event::Start(Tag::Link { ref dest_url, .. })
        | Event::Start(Tag::Image { ref dest_url, .. }) => {
            let keep = is_safe_url(dest_url);
            kept.push(keep);
            keep.then_some(event)
        }
        Event::End(TagEnd::Link) | Event::End(TagEnd::Image) => {
            kept.pop().unwrap_or(false).then_some(event)
        }
        other => Some(other),
    });
    let mut out = String::with_capacity(src.len() * 3 / 2);
    html::push_html(&mut out, events);
    out
}

/// Whether a link target may be kept: relative, or with an allowed scheme.
pub fn is_safe_url(url: &str) -> bool {
    // Browsers ignore ASCII whitespace and control characters when they parse a scheme
    // ("java\tscript:" is javascript:), so look at the URL without them.
    let cleaned: String = url
        .chars()
        .filter(|c| !c.is_ascii_whitespace() && !c.is_ascii_control())
        .collect::<String>()
        .to_ascii_lowercase();
    match cleaned.find([':', '/', '?', '#']) {
        Some(i) if cleaned.as_bytes()[i] == b':' => {
            matches!(&cleaned[..i], "http" | "https" | "mailto")
        }
        // No colon before the path, query or fragment: a relative reference.
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_ordinary_markdown() {
        let html = render_markdown("# Title\n\nSome *emphasis* and a [link](https://example.org).");
        assert!(html.contains("<h1>Title</h1>"));
        assert!(html.contains("<em>emphasis</em>"));
        assert!(html.contains(r#"<a href="https://example.org">link</a>"#));
    }

    #[test]
    fn block_script_is_escaped() {
        let html = render_markdown("<script>alert(1)</script>\n\nafter");
        assert!(!html.contains("<script"), "{html}");
        assert!(
            html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"),
            "{html}"
        );
        assert!(html.contains("<p>after</p>"));
    }

    #[test]
    fn inline_html_is_escaped() {
        let html = render_markdown("text <img src=x onerror=alert(1)> more <b>bold</b>");
        assert!(!html.contains("<img"), "{html}");
        assert!(!html.contains("<b>"), "{html}");
        assert!(
            html.contains("&lt;img src=x onerror=alert(1)&gt;"),
            "{html}"
        );
    }

    #[test]
    fn block_img_onerror_is_escaped() {
        let html = render_markdown("<img src=x onerror=alert(1)>");
        assert!(!html.contains("<img"), "{html}");
        assert!(html.contains("&lt;img"), "{html}");
    }

    #[test]
    fn javascript_links_are_dropped_but_text_kept() {
        let html = render_markdown("[x](javascript:alert(1))");
        assert!(!html.to_ascii_lowercase().contains("javascript"), "{html}");
        assert!(!html.contains("<a"), "{html}");
        assert!(html.contains('x'));
    }

    #[test]
    fn obfuscated_schemes_are_dropped() {
        for src in [
            "[x](JaVaScRiPt:alert(1))",
            "[x](&#106;avascript:alert(1))",
            "[x](<java\tscript:alert(1)>)",
            "[x]( vbscript:msgbox(1))",
            "[x](data:text/html;base64,PHNjcmlwdD5hbGVydCgxKTwvc2NyaXB0Pg==)",
            "<javascript:alert(1)>",
            "[x][r]\n\n[r]: javascript:alert(1)",
        ] {
            let html = render_markdown(src);
            assert!(!html.contains("href"), "{src} -> {html}");
        }
    }

    #[test]
    fn unsafe_images_are_dropped_and_safe_ones_kept() {
        let html = render_markdown("![alt](javascript:alert(1))");
        assert!(!html.contains("<img"), "{html}");
        assert!(html.contains("alt"));
        let html = render_markdown("![pic](/static/a.png)");
        assert!(
            html.contains(r#"<img src="/static/a.png" alt="pic""#),
            "{html}"
        );
    }

    #[test]
    fn image_inside_dropped_link_keeps_its_own_fate() {
        let html = render_markdown("[![pic](/a.png)](javascript:alert(1))");
        assert!(!html.contains("<a"), "{html}");
        assert!(html.contains(r#"<img src="/a.png""#), "{html}");
    }

    #[test]
    fn safe_urls() {
        for url in [
            "https://a.b/c",
            "http://a",
            "mailto:x@y.z",
            "/rel",
            "rel/x",
            "#frag",
            "?q=1",
            "a/b:c",
        ] {
            assert!(is_safe_url(url), "{url}");
        }
        for url in [
            "javascript:x",
            "JAVASCRIPT:x",
            "java\nscript:x",
            "file:///etc",
            "data:x",
            "\u{1}javascript:x",
        ] {
            assert!(!is_safe_url(url), "{url:?}");
        }
    }

    #[test]
    fn email_autolinks_survive() {
        let html = render_markdown("<someone@example.org>");
        assert!(
            html.contains(r#"href="mailto:someone@example.org""#),
            "{html}"
        );
    }
}
