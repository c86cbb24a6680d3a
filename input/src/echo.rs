//! Quoting user input in messages: every piece of input a message echoes (a key, a value, a
//! command-line argument, a path named by `base`) goes through [`echo`], so that no message
//! grows with its input (a 1 MB key gives a line of about [`ECHO_CHARS`] characters, not of
//! 1 MB) and none spans lines.

use std::borrow::Cow;

/// Most characters [`echo`] keeps of a piece of input (its start and its end, around `…`).
pub const ECHO_CHARS: usize = 80;

/// `text` as a message quotes it: control characters escaped (`\n`, `\t`, `\u{1b}`), and when
/// that is longer than [`ECHO_CHARS`] characters, its first and last characters around `…`
/// (the start and the end of a path or a key are what tells it apart).
pub fn echo(text: &str) -> Cow<'_, str> {
    let escaped: Cow<str> = if text.chars().any(char::is_control) {
        Cow::Owned(
            text.chars()
                .map(|c| {
                    if c.is_control() {
                        c.escape_debug().to_string()
                    } else {
                        c.to_string()
                    }
                })
                .collect(),
        )
    } else {
        Cow::Borrowed(text)
    };
    let n = escaped.chars().count();
    if n <= ECHO_CHARS {
        return escaped;
    }
    let head = ECHO_CHARS / 2;
    let tail = ECHO_CHARS - head - 1;
    let start = escaped
        .char_indices()
        .nth(head)
        .map_or(escaped.len(), |(i, _)| i);
    let end = escaped
        .char_indices()
        .nth(n - tail)
        .map_or(escaped.len(), |(i, _)| i);
    Cow::Owned(format!("{}…{}", &escaped[..start], &escaped[end..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_input_keeps_its_ends_and_short_input_is_unchanged() {
        assert_eq!(echo("P_net"), "P_net");
        assert!(matches!(echo("P_net"), Cow::Borrowed(_)));
        let key = format!("a{}z", "x".repeat(1 << 20));
        let e = echo(&key);
        assert_eq!(e.chars().count(), ECHO_CHARS);
        assert!(
            e.starts_with("ax") && e.ends_with("xz") && e.contains('…'),
            "{e}"
        );
        // exactly the limit: unchanged
        let k = "y".repeat(ECHO_CHARS);
        assert_eq!(echo(&k), k);
        // multi-byte characters are cut at character boundaries
        let wide = "é".repeat(200);
        assert_eq!(echo(&wide).chars().count(), ECHO_CHARS);
        assert_eq!(echo("a\nb\tc"), "a\\nb\\tc");
    }
}
