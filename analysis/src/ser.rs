//! Serialization of numbers in result types: JSON has no NaN or infinity, so an undefined value
//! (a frequency where no operating point was found, a growth rate that could not be fitted) is
//! written as `null`. And the text form of a number in messages and CSV files ([`number_text`]).

/// A number as text: the shortest decimal that reads back to the same `f64`, in exponent form
/// outside 1e-4 ≤ |v| < 1e15 (so `1e300` never prints as 301 digits); `NaN`, `inf`, `-inf`.
pub fn number_text(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Serialize an `f64` as a number, or `null` when it is NaN or infinite. Use with
/// `#[serde(serialize_with = "ser_f64")]`.
pub fn ser_f64<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_none()
    }
}
