//! Test data shared by the tests of every crate (cargo feature `testkit`, which their
//! dev-dependencies enable): the one family of absurd numbers that every numeric input — a
//! configuration key, a mission or scenario value, a command-line flag — is tried against.

/// Absurd numbers, as text (each a valid TOML number and a valid flag value): zero, -1,
/// not-a-number, both infinities, the hugest and tiniest of either sign, the largest double,
/// 1e12 (days of seconds) and 2^64 - 1 (the largest 64-bit number).
pub const ABSURD_NUMBERS: &[&str] = &[
    "0",
    "-1",
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e-300",
    "-1e-300",
    "1e308",
    "1e12",
    "18446744073709551615",
];

/// The family a test tries: [`ABSURD_NUMBERS`], then the values of its own `domain` (the
/// edges and near misses of its ranges) not already among them.
pub fn family(domain: &[&'static str]) -> Vec<&'static str> {
    let mut all = ABSURD_NUMBERS.to_vec();
    for v in domain {
        if !all.contains(v) {
            all.push(v);
        }
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_absurd_number_is_a_number_and_the_family_keeps_its_domain_once() {
        for v in ABSURD_NUMBERS {
            assert!(v.parse::<f64>().is_ok(), "{v}");
        }
        let f = family(&["0", "0.5", "359.9"]);
        assert_eq!(f.len(), ABSURD_NUMBERS.len() + 2);
        assert_eq!(&f[f.len() - 2..], ["0.5", "359.9"]);
    }
}
