//! Feeds arbitrary bytes to every generated decoder. A decode may fail; it must not panic, and
//! whatever decodes must re-encode to bytes that decode to the same message.
#![no_main]

use lcm_rs::DecodeLimits;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let limits = DecodeLimits::default();
    for info in msgs::ALL_TYPES {
        // Also try each type with a correct fingerprint in front, so the bodies get exercised.
        let mut framed = info.fingerprint.to_be_bytes().to_vec();
        framed.extend_from_slice(data);
        for bytes in [data, &framed[..]] {
            if let Ok(value) = (info.decode_value)(bytes, limits) {
                let again = (info.reencode)(bytes, limits).expect("decoded once, decodes again");
                let back = (info.decode_value)(&again, limits).expect("re-encoded bytes decode");
                assert_eq!(back.canonical_dump(), value.canonical_dump());
            }
        }
    }
});
