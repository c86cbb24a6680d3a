//! Rendering of the analyses' results as the command line writes them: text tables, CSV
//! tables, JSON bodies and the data of the figures. Nothing here computes physics.
//!
//! Numbers in text meant for people (summaries, notes, titles, listings) go through [`number`];
//! data files keep every digit (`crate::csv::format_number`, JSON).

pub mod boundary;
pub mod continuation;
pub mod cycles;
pub mod ensemble;
pub mod map;
pub mod models;
pub mod modes;
pub mod montecarlo;
pub mod params;
pub mod point;
pub mod sensitivity;
pub mod simulate;
pub mod sweep;

/// Significant digits [`number`] keeps: `f64::DIGITS`, the most that every decimal survives
/// a round trip through `f64` with.
const TEXT_DIGITS: usize = f64::DIGITS as usize;

/// Magnitudes [`number`] writes as decimals; outside, in exponent form (as `%g` does).
const DECIMAL_RANGE: std::ops::Range<f64> = 1e-4..1e6;

/// `v` as an engineer writes it: the shortest decimal of at most 15 significant digits that
/// rounds to `v` at that precision, in exponent form outside 1e-4 ≤ |v| < 1e6 (`1e9`, not
/// `1000000000`). A value typed with up to 15 digits prints as typed; a computed one loses its
/// last-ulp noise (3 × 1e-5 prints `3e-5`, not `0.000030000000000000004`), and 1e300 prints as
/// `1e300`, not 301 digits.
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return squeal_analysis::ser::number_text(v);
    }
    let rounded: f64 = format!("{v:.prec$e}", prec = TEXT_DIGITS - 1)
        .parse()
        .expect("a formatted f64 parses");
    // rounding up next to f64::MAX overflows: the value itself then
    let r = if rounded.is_finite() { rounded } else { v };
    if r == 0.0 || DECIMAL_RANGE.contains(&r.abs()) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn numbers_print_as_typed_without_round_off_noise() {
        assert_eq!(number(3.0 * 1e-5), "3e-5");
        assert_eq!(number(0.000030000000000000004), "3e-5");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(-1e-300), "-1e-300");
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(number(2000.0), "2000");
        assert_eq!(number(0.0254), "0.0254");
        assert_eq!(number(1.0 / 3.0), "0.333333333333333");
        assert_eq!(number(123456.789012345), "123456.789012345");
        assert_eq!(number(1e9), "1e9");
        assert_eq!(number(-37040000.0), "-3.704e7");
        assert_eq!(number(999999.0), "999999");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(number(f64::MAX), "1.7976931348623157e308");
    }
}
