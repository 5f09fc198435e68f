//! Reading back the floats that JSON cannot hold. serde_json writes a NaN or an infinity as
//! `null` (JSON has no such numbers); these deserialisers read `null` as NaN, so that a file
//! the tool wrote is read back whatever its floats were (an infinity comes back as NaN).
//! Use them with `#[serde(deserialize_with = "...")]`; writing needs nothing extra.

use serde::{Deserialize, Deserializer};

/// A number, `null` as NaN.
pub fn f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// An array of numbers, each `null` as NaN.
pub fn vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|x| x.unwrap_or(f64::NAN))
        .collect())
}

/// An array of numbers or `null` (None); inside the array, `null` as NaN. Needs
/// `#[serde(default)]` beside it for a missing field to be None.
pub fn option_vec<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    Ok(Option::<Vec<Option<f64>>>::deserialize(d)?
        .map(|v| v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()))
}

/// A point `[x, y, z]`, each `null` as NaN.
pub fn point<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let p = <[Option<f64>; 3]>::deserialize(d)?;
    Ok(p.map(|x| x.unwrap_or(f64::NAN)))
}
