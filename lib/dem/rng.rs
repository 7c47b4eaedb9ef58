//! The seeded generator of the DEM stage (particle sizes, lattice jitter) with an exactly
//! exportable state, so a checkpoint restores the stream bit for bit (docs/design.md §5, `/rng`).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Everything needed to recreate a [`ChaCha8Rng`] at the same position: the 32-byte key, the
/// stream number and the word position (in 32-bit words from the start of the stream).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RngState {
    pub seed: [u8; 32],
    pub stream: u64,
    pub word_pos: u128,
}

/// A ChaCha8 generator whose state can be exported and restored exactly.
#[derive(Clone, Debug)]
pub struct DemRng {
    pub rng: ChaCha8Rng,
}

impl DemRng {
    /// Seed from a u64 (ChaCha's `seed_from_u64` key expansion) on a given stream.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        DemRng { rng }
    }

    pub fn export(&self) -> RngState {
        RngState {
            seed: self.rng.get_seed(),
            stream: self.rng.get_stream(),
            word_pos: self.rng.get_word_pos(),
        }
    }

    pub fn import(s: &RngState) -> Self {
        let mut rng = ChaCha8Rng::from_seed(s.seed);
        rng.set_stream(s.stream);
        rng.set_word_pos(s.word_pos);
        DemRng { rng }
    }
}
