//! A scrambled Halton sequence over the unit cube, deterministic from a seed.
//!
//! Coordinate k is the radical inverse of the point index in the k-th prime base, each
//! digit position passed through its own random permutation of the base's digits
//! (Owen-style digit scrambling with one permutation per position, as in Braaten and
//! Weller's scrambled Halton). The permutations are drawn from SplitMix64 seeded with
//! the planner's seed, so the same seed always gives the same points and a different
//! seed a different point set of the same uniformity. Unscrambled Halton points in
//! high bases line up on a few hyperplanes for the first hundreds of points; the
//! scrambling removes that.

/// SplitMix64 (Steele, Lea and Flood 2014): a tiny seeded generator with good mixing.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform integer in 0..n (n > 0), by rejection (no modulo bias).
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let v = self.next_u64();
            if v < zone {
                return v % n;
            }
        }
    }
}

/// The first `n` primes.
fn primes(n: usize) -> Vec<u64> {
    let mut out: Vec<u64> = Vec::with_capacity(n);
    let mut c = 2u64;
    while out.len() < n {
        if out.iter().take_while(|&&p| p * p <= c).all(|&p| c % p != 0) {
            out.push(c);
        }
        c += 1;
    }
    out
}

/// A scrambled Halton sequence in `dim` dimensions.
#[derive(Debug, Clone)]
pub(crate) struct ScrambledHalton {
    bases: Vec<u64>,
    /// Digit positions used per coordinate: base^digits >= 2^53, so the points resolve
    /// to double precision.
    digits: Vec<usize>,
    /// perms[k][position * base + digit]: the scrambled digit.
    perms: Vec<Vec<u64>>,
}

impl ScrambledHalton {
    pub fn new(dim: usize, seed: u64) -> Self {
        let bases = primes(dim);
        // Decorrelate nearby seeds (seed 1 and 2 share no prefix of the stream).
        let mut rng = SplitMix64::new(seed ^ 0x5DEE_CE66_D1CE_4E5B);
        let mut digits = Vec::with_capacity(dim);
        let mut perms = Vec::with_capacity(dim);
        for &b in &bases {
            let mut n = 0usize;
            let mut span = 1.0f64;
            while span < 2f64.powi(53) {
                span *= b as f64;
                n += 1;
            }
            let mut p = Vec::with_capacity(n * b as usize);
            for _ in 0..n {
                let start = p.len();
                p.extend(0..b);
                // Fisher-Yates.
                for i in (1..b as usize).rev() {
                    let j = rng.below(i as u64 + 1) as usize;
                    p.swap(start + i, start + j);
                }
            }
            digits.push(n);
            perms.push(p);
        }
        ScrambledHalton {
            bases,
            digits,
            perms,
        }
    }

    pub fn dim(&self) -> usize {
        self.bases.len()
    }

    /// Point `index` of the sequence into `out` (length `dim`), every coordinate in
    /// [0, 1).
    pub fn point(&self, index: u64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.dim());
        for (k, o) in out.iter_mut().enumerate() {
            let b = self.bases[k];
            let perm = &self.perms[k];
            let inv_b = 1.0 / b as f64;
            let mut i = index;
            let mut scale = inv_b;
            let mut x = 0.0;
            for pos in 0..self.digits[k] {
                let d = i % b;
                i /= b;
                x += perm[pos * b as usize + d as usize] as f64 * scale;
                scale *= inv_b;
            }
            // The sum is < 1 exactly; rounding may reach 1.
            *o = x.min(1.0 - f64::EPSILON);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primes_are_primes() {
        assert_eq!(primes(8), vec![2, 3, 5, 7, 11, 13, 17, 19]);
    }

    #[test]
    fn points_are_stratified_and_seeded() {
        // In base 2, any 2^m consecutive points from 0 put one point in each of the 2^m
        // dyadic intervals (digit scrambling preserves that); in base 3 likewise.
        let h = ScrambledHalton::new(2, 7);
        let mut p = [0.0; 2];
        let mut bins2 = [0usize; 16];
        let mut bins3 = [0usize; 9];
        for i in 0..144u64 {
            h.point(i, &mut p);
            assert!((0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1]));
            if i < 16 {
                bins2[(p[0] * 16.0) as usize] += 1;
            }
            if i < 9 {
                bins3[(p[1] * 9.0) as usize] += 1;
            }
        }
        assert!(bins2.iter().all(|&c| c == 1), "{bins2:?}");
        assert!(bins3.iter().all(|&c| c == 1), "{bins3:?}");
        let g = ScrambledHalton::new(2, 8);
        let mut q = [0.0; 2];
        h.point(3, &mut p);
        g.point(3, &mut q);
        assert_ne!(p, q);
        let h2 = ScrambledHalton::new(2, 7);
        h2.point(3, &mut q);
        assert_eq!(p, q);
    }
}
