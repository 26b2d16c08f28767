//! Values echoed into error messages, cut to a readable length.
//!
//! A user's value (a CSV field, a command-line argument, a TOML line) can be megabytes long; an
//! error message quotes at most `MAX_SHOWN` characters of it and says how long it was.

/// The most characters of a user's value quoted in a message.
pub(crate) const MAX_SHOWN: usize = 60;

/// `s` as quoted in a message: whole if short, else its first `MAX_SHOWN` characters and its
/// length in bytes. Control characters are escaped so that a message stays one line.
pub fn shown(s: &str) -> String {
    let mut out = String::new();
    for (n, c) in s.chars().enumerate() {
        if n == MAX_SHOWN {
            out.push_str(&format!("... ({} bytes in all)", s.len()));
            return out;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

fn shown_whole(s: &str) -> String {
    s.chars().flat_map(|c| if c.is_control() { c.escape_default().collect::<Vec<_>>() } else { vec![c] }).collect()
}

/// A number as quoted in a message: Rust's shortest round-trip form, in exponent notation
/// when that is shorter to read (`1e308`, not 309 digits).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) { format!("{x:e}") } else { format!("{x}") }
}

/// A whole message (which may quote user input, e.g. a parser's excerpt of a TOML line) cut so
/// that no run of characters without a space is longer than `2 * MAX_SHOWN` (longer ones are cut
/// to `MAX_SHOWN` with their length) and the message is at
/// most `16 * MAX_SHOWN` characters per line and 20 lines; control characters escaped.
pub fn shorten_message(msg: &str) -> String {
    let lines: Vec<&str> = msg.lines().collect();
    let mut out: Vec<String> = lines
        .iter()
        .take(20)
        .map(|l| {
            // a word already cut by `shown` (60 characters, a note of its length) stays as is
            let words: Vec<String> =
                l.split(' ').map(|w| if w.chars().count() <= 2 * MAX_SHOWN { shown_whole(w) } else { shown(w) }).collect();
            let line = words.join(" ");
            if line.chars().count() > 16 * MAX_SHOWN {
                let cut: String = line.chars().take(16 * MAX_SHOWN).collect();
                format!("{cut}...")
            } else {
                line
            }
        })
        .collect();
    if lines.len() > 20 {
        out.push(format!("... ({} more lines)", lines.len() - 20));
    }
    out.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_short() {
        assert_eq!(num(1e308), "1e308");
        assert_eq!(num(0.001), "0.001");
        assert_eq!(num(1e-10), "1e-10");
        assert_eq!(num(-2.5e9), "-2.5e9");
        assert_eq!(num(f64::NAN), "NaN");
    }

    #[test]
    fn long_values_are_cut_and_measured() {
        assert_eq!(shown("1.5"), "1.5");
        let long = "9".repeat(10_000_000);
        let s = shown(&long);
        assert!(s.len() < 100 && s.ends_with("(10000000 bytes in all)"), "{s}");
        assert_eq!(shown("a\nb\u{7}"), "a\\nb\\u{7}");
        let m = shorten_message(&format!("line 3: `x` = `{long}` is not a number"));
        assert!(m.len() < 200 && m.starts_with("line 3: `x` = `999") && m.ends_with("is not a number"), "{m}");
        // a value `shown` already cut is not cut again
        let once = format!("`{}` is not a number", shown(&long));
        assert_eq!(shorten_message(&once), once);
    }
}
