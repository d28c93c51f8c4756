//! LEB128 variable-length unsigned integers (7 bits a byte, low bits first), as postcard
//! writes them, for the hand-packed sparse entries.

/// Bytes that [`write`] uses for `value`.
pub(crate) fn len(value: u32) -> usize {
    match value {
        0..=0x7f => 1,
        0x80..=0x3fff => 2,
        0x4000..=0x1f_ffff => 3,
        0x20_0000..=0xfff_ffff => 4,
        _ => 5,
    }
}

/// Appends `value` to `out`.
pub(crate) fn write(mut value: u32, out: &mut Vec<u8>) {
    while value >= 0x80 {
        out.push((value as u8 & 0x7f) | 0x80);
        value >>= 7;
    }
    out.push(value as u8);
}

/// Reads one value from the front of `bytes`, returning it and the bytes it used; `None` when
/// the input ends inside the number or the number does not fit a `u32`.
pub(crate) fn read(bytes: &[u8]) -> Option<(u32, usize)> {
    let mut value: u64 = 0;
    for (i, &b) in bytes.iter().enumerate().take(5) {
        value |= u64::from(b & 0x7f) << (7 * i);
        if b & 0x80 == 0 {
            return u32::try_from(value).ok().map(|v| (v, i + 1));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_length_class_round_trips_and_len_matches_write() {
        for v in [
            0,
            1,
            127,
            128,
            16_383,
            16_384,
            2_097_151,
            2_097_152,
            u32::MAX,
        ] {
            let mut out = Vec::new();
            write(v, &mut out);
            assert_eq!(out.len(), len(v), "len of {v}");
            assert_eq!(read(&out), Some((v, out.len())));
        }
    }

    #[test]
    fn unterminated_and_oversized_numbers_are_rejected() {
        assert_eq!(read(&[0x80, 0x80]), None);
        assert_eq!(read(&[0xff, 0xff, 0xff, 0xff, 0x7f]), None);
        assert_eq!(read(&[]), None);
    }
}
