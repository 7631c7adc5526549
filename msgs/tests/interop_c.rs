//! Interop with the C code that Debian's `lcm-gen -c` writes from the same `.lcm` files:
//! fingerprints agree, bytes written by C decode in Rust field for field, and bytes written
//! by Rust decode in C field for field.

mod support;

use lcm_rs::sample::SampleGen;
use lcm_rs::DecodeLimits;

const SEEDS: u64 = 12;

#[test]
fn every_fingerprint_equals_lcm_gen_c() {
    let out = support::harness_output(&["hashes"]).unwrap();
    let mut seen = 0;
    for line in out.lines() {
        let (name, hash) = line.split_once(' ').expect("name and hash");
        let c_hash = u64::from_str_radix(hash, 16).expect("hex");
        let info = msgs::type_named(name).unwrap_or_else(|| panic!("Rust lacks {name}"));
        assert_eq!(info.fingerprint, c_hash, "fingerprint of {name}");
        seen += 1;
    }
    assert_eq!(seen, msgs::ALL_TYPES.len());
}

#[test]
fn bytes_written_by_c_decode_in_rust() {
    let dir = tempfile::tempdir().unwrap();
    for info in msgs::ALL_TYPES {
        for seed in 1..=SEEDS {
            let file = dir.path().join(format!("{}-{seed}.bin", info.name));
            let file_s = file.to_str().unwrap();
            let max_len = (seed % 4).to_string();
            let c_dump = support::harness_output(&[
                "encode",
                info.name,
                &seed.to_string(),
                &max_len,
                file_s,
            ])
            .unwrap();
            let bytes = std::fs::read(&file).unwrap();
            let value = (info.decode_value)(&bytes, DecodeLimits::default())
                .unwrap_or_else(|e| panic!("{} seed {seed}: {e}", info.name));
            assert_eq!(value.canonical_dump(), c_dump, "{} seed {seed}", info.name);
            let again = (info.reencode)(&bytes, DecodeLimits::default()).unwrap();
            assert_eq!(
                again, bytes,
                "{} seed {seed}: Rust re-encodes C's bytes",
                info.name
            );
        }
    }
}

#[test]
fn bytes_written_by_rust_decode_in_c() {
    let dir = tempfile::tempdir().unwrap();
    for info in msgs::ALL_TYPES {
        for seed in 1..=SEEDS {
            let (bytes, value) = (info.sample)(&mut SampleGen::new(seed, (seed % 4) as usize));
            let file = dir.path().join(format!("{}-{seed}.bin", info.name));
            std::fs::write(&file, &bytes).unwrap();
            let c_dump =
                support::harness_output(&["decode", info.name, file.to_str().unwrap()]).unwrap();
            assert_eq!(c_dump, value.canonical_dump(), "{} seed {seed}", info.name);
        }
    }
}
