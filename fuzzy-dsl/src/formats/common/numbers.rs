//! Numbers in files: read as the importers accept them, written so that they read back
//! exactly.

/// Parses a number as the importers accept it: Rust's `f64` syntax plus `inf`, `-inf`,
/// `Inf`, `nan`, `NaN` (case-insensitive).
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let t = text.strip_prefix('+').unwrap_or(text);
    if let Ok(v) = t.parse::<f64>() {
        return Some(v);
    }
    match t.to_ascii_lowercase().as_str() {
        "inf" | "infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        "nan" | "-nan" => Some(f64::NAN),
        _ => None,
    }
}

/// Formats a number so that it reads back exactly, in its shortest round-trip form:
/// plain decimals for exponents from -7 to 20 (`0.1`, `2.5`, `100`), scientific notation
/// outside (`1e308`, `1.5e-9`), and `inf`, `-inf`, `nan` for the specials. Every number
/// the crate and the `fuzzy` tool write goes through here, so NaN is written one way.
#[must_use]
pub fn number(v: f64) -> String {
    let mut text = String::new();
    write_number(&mut text, v);
    text
}

/// [`number`], appended to `out` (no allocation once `out` has room: for CSV writers).
pub fn write_number(out: &mut String, v: f64) {
    use std::fmt::Write as _;
    let magnitude = v.abs();
    // Writing into a String cannot fail.
    let _ = if v.is_nan() {
        out.write_str("nan")
    } else if v.is_infinite() {
        out.write_str(if v > 0.0 { "inf" } else { "-inf" })
    } else if magnitude == 0.0 || (1e-7..1e21).contains(&magnitude) {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_parse_and_print_back() {
        for text in ["1", "-2.5", "1e-3", "inf", "-inf", "Inf", "+3"] {
            let v = parse_number(text).unwrap();
            assert_eq!(parse_number(&number(v)), Some(v));
        }
        assert!(parse_number("nan").unwrap().is_nan());
        assert!(parse_number("1.2.3").is_none());
        assert!(parse_number("").is_none());
    }
}
