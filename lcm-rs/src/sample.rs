//! Deterministic pseudo-random message contents, for round-trip, interop and fuzz tests.
//! Generated types implement `random_sample(&mut SampleGen)` on top of this.

/// A splitmix64 generator with a bound on generated array lengths.
#[derive(Debug, Clone)]
pub struct SampleGen {
    state: u64,
    max_len: usize,
}

impl SampleGen {
    pub fn new(seed: u64, max_len: usize) -> Self {
        SampleGen {
            state: seed,
            max_len,
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A length for a variable-size array, in 0..=max_len.
    pub fn array_len(&mut self) -> usize {
        (self.next_u64() % (self.max_len as u64 + 1)) as usize
    }

    pub fn i8(&mut self) -> i8 {
        self.next_u64() as i8
    }
    pub fn u8(&mut self) -> u8 {
        self.next_u64() as u8
    }
    pub fn i16(&mut self) -> i16 {
        self.next_u64() as i16
    }
    pub fn i32(&mut self) -> i32 {
        self.next_u64() as i32
    }
    pub fn i64(&mut self) -> i64 {
        self.next_u64() as i64
    }
    pub fn bool(&mut self) -> bool {
        self.next_u64() & 1 == 1
    }

    /// An edge value one time in eight (NaN, infinities, -0, subnormals, extremes), else a
    /// plain number. Quiet NaN only: a signalling NaN may legally be quietened by any
    /// implementation that passes a float through a register, which is not a codec bug.
    pub fn f32(&mut self) -> f32 {
        const SPECIAL: [f32; 8] = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            f32::MIN_POSITIVE,
            1.0e-40,
            f32::MAX,
            f32::MIN,
        ];
        let bits = self.next_u64();
        if bits % 8 == 0 {
            SPECIAL[((bits >> 8) % 8) as usize]
        } else {
            ((bits >> 11) as f64 / (1u64 << 53) as f64 * 200.0 - 100.0) as f32
        }
    }

    pub fn f64(&mut self) -> f64 {
        const SPECIAL: [f64; 8] = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            f64::MIN_POSITIVE,
            5.0e-324,
            f64::MAX,
            f64::MIN,
        ];
        let bits = self.next_u64();
        if bits % 8 == 0 {
            SPECIAL[((bits >> 8) % 8) as usize]
        } else {
            (bits >> 11) as f64 / (1u64 << 53) as f64 * 200.0 - 100.0
        }
    }

    /// A short string mixing ASCII and multi-byte characters.
    pub fn string(&mut self) -> String {
        const CHARS: &[char] = &['a', 'Z', '0', ' ', '_', '/', 'é', 'θ', '→', '🤖'];
        let n = self.array_len();
        (0..n)
            .map(|_| CHARS[(self.next_u64() % CHARS.len() as u64) as usize])
            .collect()
    }
}

/// Types that can make a deterministic pseudo-random instance of themselves.
pub trait RandomSample {
    fn random_sample(g: &mut SampleGen) -> Self;
}
