//! FNV-1a (64 bits): the identity of a sweep's design and of a cycle's data. Not for security:
//! it tells apart inputs that differ, cheaply and the same on every machine.

/// A running FNV-1a hash.
pub(crate) struct Fnv1a(u64);

impl Fnv1a {
    pub(crate) fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    pub(crate) fn eat(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// Numbers, bit for bit, with the count first (so that columns cannot run into each other).
    pub(crate) fn eat_f64s(&mut self, values: &[f64]) {
        self.eat(&(values.len() as u64).to_le_bytes());
        for x in values {
            self.eat(&x.to_bits().to_le_bytes());
        }
    }

    pub(crate) fn finish(&self) -> u64 {
        self.0
    }
}

/// The hash of columns of numbers, as `fnv1a64:` and 16 hexadecimal digits.
pub(crate) fn columns_hash(columns: &[&[f64]]) -> String {
    let mut h = Fnv1a::new();
    for c in columns {
        h.eat_f64s(c);
    }
    format!("fnv1a64:{:016x}", h.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_and_sensitivity() {
        // FNV-1a's published test vectors: "" and "a".
        assert_eq!(Fnv1a::new().finish(), 0xcbf2_9ce4_8422_2325);
        let mut h = Fnv1a::new();
        h.eat(b"a");
        assert_eq!(h.finish(), 0xaf63_dc4c_8601_ec8c);
        // A change of one bit in one value, or a value moved between columns, changes it.
        let a = columns_hash(&[&[1.0, 2.0], &[3.0]]);
        assert_ne!(
            a,
            columns_hash(&[&[1.0, f64::from_bits(2.0f64.to_bits() + 1)], &[3.0]])
        );
        assert_ne!(a, columns_hash(&[&[1.0], &[2.0, 3.0]]));
        assert_eq!(a, columns_hash(&[&[1.0, 2.0], &[3.0]]));
    }
}
