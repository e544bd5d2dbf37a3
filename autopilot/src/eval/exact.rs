//! Numbers written so that reading them back gives the same bits: an `f64` as the shortest
//! decimal that round-trips (Rust's `Display`, `NaN`, `inf`), in a string. Shards and their
//! merge go through it, so a merged evaluation is bit for bit the one-run evaluation.

use serde::{Deserialize, Deserializer, Serializer};

/// Writes `v` exactly.
pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}

/// Reads what [`serialize`] wrote; the error names the text.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let text = String::deserialize(d)?;
    text.parse::<f64>()
        .map_err(|_| serde::de::Error::custom(format!("expected a number, got {text:?}")))
}

#[cfg(test)]
mod tests {
    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct N(#[serde(with = "super")] f64);

    #[test]
    fn every_value_comes_back_bit_for_bit() {
        for v in [
            0.1 + 0.2,
            15.299999999999997,
            -0.0,
            f64::MIN_POSITIVE,
            1e300 / 3.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            2.0_f64.sqrt(),
        ] {
            let text = serde_json::to_string(&N(v)).expect("write");
            let back: N = serde_json::from_str(&text).expect("read");
            assert_eq!(back.0.to_bits(), v.to_bits(), "{text}");
        }
        let nan: N =
            serde_json::from_str(&serde_json::to_string(&N(f64::NAN)).expect("w")).expect("read");
        assert!(nan.0.is_nan());
        let e = serde_json::from_str::<N>("\"x1\"").expect_err("refused");
        assert!(
            e.to_string().contains("expected a number, got \"x1\""),
            "{e}"
        );
    }
}
