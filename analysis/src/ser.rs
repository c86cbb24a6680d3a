//! Serialization of numbers in result types: JSON has no NaN or infinity, so an undefined value
//! (a frequency where no operating point was found, a growth rate that could not be fitted) is
//! written as `null`.

/// Serialize an `f64` as a number, or `null` when it is NaN or infinite. Use with
/// `#[serde(serialize_with = "ser_f64")]`.
pub fn ser_f64<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_none()
    }
}
