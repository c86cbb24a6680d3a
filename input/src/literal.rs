//! Number literals: a decimal literal that does not survive conversion to `f64` is refused
//! rather than silently changed ([`check_float_literal`]), text is read as a finite number by
//! one rule ([`parse_number`]), and a float is written so that TOML reads it back bit for bit
//! ([`toml_float`]).

/// Why a number literal does not survive conversion to `f64` ([`check_float_literal`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum LiteralRange {
    /// The literal's magnitude exceeds `f64::MAX` (it parsed as ±infinity).
    #[error("overflows a 64-bit float (largest magnitude 1.8e308)")]
    Overflow,
    /// Non-zero digits that parsed as zero or as a subnormal number (below 2.2e-308, where
    /// precision is lost).
    #[error("underflows a 64-bit float (smallest normal magnitude 2.2e-308)")]
    Underflow,
}

/// Check that the decimal literal `literal` was not changed beyond rounding when it parsed to
/// `value`: an infinite `value` from a literal that is not `inf` is an overflow, a zero or
/// subnormal `value` from a literal with a non-zero digit before its exponent an underflow.
/// NaN and `inf` literals pass (callers reject non-finite values separately).
pub fn check_float_literal(literal: &str, value: f64) -> Result<(), LiteralRange> {
    let lower = literal.trim().to_ascii_lowercase();
    if value.is_infinite() && !lower.contains("inf") {
        return Err(LiteralRange::Overflow);
    }
    if value == 0.0 || value.is_subnormal() {
        let mantissa = lower.split('e').next().unwrap_or("");
        if mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
            return Err(LiteralRange::Underflow);
        }
    }
    Ok(())
}

/// Why a text is not a finite number ([`parse_number`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum NumberError {
    /// Not a decimal number at all.
    #[error("is not a number")]
    NotANumber,
    /// `inf`, `nan` and their spellings.
    #[error("must be a finite number")]
    NonFinite,
    /// A literal that overflows or underflows `f64` ([`check_float_literal`]).
    #[error("{0}")]
    Range(LiteralRange),
}

/// `text` (trimmed) as a finite `f64`: a decimal number whose value survives conversion
/// ([`check_float_literal`]; `1e-400` is refused, not read as 0).
pub fn parse_number(text: &str) -> Result<f64, NumberError> {
    let t = text.trim();
    let v: f64 = t.parse().map_err(|_| NumberError::NotANumber)?;
    if !v.is_finite() {
        return Err(match check_float_literal(t, v) {
            Err(r) => NumberError::Range(r),
            Ok(()) => NumberError::NonFinite,
        });
    }
    check_float_literal(t, v).map_err(NumberError::Range)?;
    Ok(v)
}

/// Format an `f64` so that TOML reads it back as the same float (always with `.` or an
/// exponent so it is never taken for an integer; `nan`, `inf`, `-inf` as TOML spells them).
pub fn toml_float(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) {
        s
    } else {
        format!("{s}.0")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_their_problems() {
        assert_eq!(parse_number(" 1.5e3 "), Ok(1500.0));
        assert_eq!(parse_number("0e-400"), Ok(0.0));
        assert_eq!(parse_number("abc"), Err(NumberError::NotANumber));
        assert_eq!(parse_number("inf"), Err(NumberError::NonFinite));
        assert_eq!(parse_number("NaN"), Err(NumberError::NonFinite));
        assert_eq!(
            parse_number("1e400"),
            Err(NumberError::Range(LiteralRange::Overflow))
        );
        assert_eq!(
            parse_number("1e-400"),
            Err(NumberError::Range(LiteralRange::Underflow))
        );
        assert_eq!(toml_float(1.0), "1.0");
        assert_eq!(toml_float(1e-5), "1e-5");
        assert_eq!(toml_float(-3.5), "-3.5");
        assert_eq!(toml_float(f64::NEG_INFINITY), "-inf");
    }
}
