//! Term indices of `[Rules]` lines: 1-based, 0 for don't care, negative for NOT, and
//! fuzzylite's hedge decimals.

use fuzzy_core::Hedge;

use crate::ast::Span;
use crate::diagnostics::Diagnostic;
use crate::formats::common::{number, parse_number, Line};

use super::ini::MAX_COUNT;

/// Decodes a rule index: term index (1-based, 0 = don't care), NOT from the sign, and
/// fuzzylite's hedge decimals.
///
/// # Errors
/// The message for a decimal that encodes no hedge.
pub(crate) fn decode_index(code: f64) -> Result<(usize, Vec<Hedge>), String> {
    if !code.is_finite() || code.abs() > MAX_COUNT as f64 {
        return Err(format!("invalid term index {code}"));
    }
    let negated = code < 0.0;
    let magnitude = code.abs();
    let index = magnitude.floor();
    let fraction = magnitude - index;
    let mut hedges = Vec::new();
    if negated {
        hedges.push(Hedge::Not);
    }
    let hundredths = (fraction * 100.0).round() as i64;
    if hundredths == 99 {
        hedges.push(Hedge::Any);
    } else if hundredths % 10 != 0 {
        return Err(format!(
            "term index {code} has a decimal that encodes no hedge"
        ));
    } else {
        match hundredths / 10 {
            0 => {}
            1 => hedges.push(Hedge::Somewhat),
            2 => hedges.push(Hedge::Very),
            3 => hedges.push(Hedge::Extremely),
            4 => hedges.extend([Hedge::Very, Hedge::Very]),
            _ => {
                return Err(format!(
                    "term index {code} has a decimal that encodes no hedge"
                ))
            }
        }
    }
    Ok((index as usize, hedges))
}

/// The inverse of [`decode_index`] (term 1-based).
pub(super) fn encode_index(term: usize, hedges: &[Hedge]) -> Option<String> {
    let (negated, rest) = match hedges.first() {
        Some(Hedge::Not) => (true, &hedges[1..]),
        _ => (false, hedges),
    };
    let decimal = match rest {
        [] => 0.0,
        [Hedge::Somewhat] => 0.1,
        [Hedge::Very] => 0.2,
        [Hedge::Extremely] => 0.3,
        [Hedge::Very, Hedge::Very] => 0.4,
        [Hedge::Any] => {
            return Some(if negated {
                "-0.99".to_owned()
            } else {
                "0.99".to_owned()
            })
        }
        _ => return None,
    };
    let value = term as f64 + decimal;
    Some(number(if negated { -value } else { value }))
}

/// The term indices of `part` (a part of `line`), each with its span.
///
/// # Errors
/// A diagnostic (made by `err`) at the first word that is no number.
pub(crate) fn term_indices(
    line: &Line<'_>,
    part: &str,
    err: impl Fn(Span, String) -> Diagnostic,
) -> Result<Vec<(f64, Span)>, Diagnostic> {
    part.split_whitespace()
        .map(|w| {
            parse_number(w)
                .map(|v| (v, line.span_of(w)))
                .ok_or_else(|| {
                    err(
                        line.span_of(w),
                        format!("expected a term index, found '{w}'"),
                    )
                })
        })
        .collect()
}

/// Checks that the 1-based `term` is one of the `n_terms` terms of the `kind` variable
/// `name`.
///
/// # Errors
/// The message (the caller locates it).
pub(crate) fn check_term(
    kind: &str,
    name: &str,
    n_terms: usize,
    term: usize,
) -> Result<(), String> {
    if term > n_terms {
        return Err(format!(
            "{kind} '{name}' has {n_terms} terms, no term {term}"
        ));
    }
    Ok(())
}

/// A rule's connection: 1 is AND, 2 is OR (`true`).
///
/// # Errors
/// The message (the caller locates it).
pub(crate) fn connection(text: &str) -> Result<bool, &'static str> {
    match parse_number(text) {
        Some(1.0) => Ok(false),
        Some(2.0) => Ok(true),
        _ => Err("expected the connection 1 (and) or 2 (or)"),
    }
}
