//! `exp` for the membrane update, written so that a loop over neurons can inline it.
//!
//! Why not `f64::exp`: it is a call into libm, which keeps the per-neuron loop from being
//! inlined and vectorised, and costs several ns per neuron. This version is table-driven:
//! x = (128 e + j) ln2/128 + r with |r| ≤ ln2/256 (Cody–Waite reduction, ln2/128 split so that
//! the product with the integer is exact), e^x = 2^e · 2^(j/128) · e^r, with 2^(j/128) from a
//! table of the correctly rounded values (written out below, so that results do not depend
//! on any libm) and e^r − 1 from its degree-5 Taylor polynomial (truncation error < 6e-19
//! relative), evaluated in Estrin form so that the dependency chain is short. Measured
//! against `f64::exp` it is within 2 ulp on the whole domain (tested below, with a 4-ulp
//! bound), so the update stays exact to rounding.
//!
//! Domain: finite x ≤ 0. Arguments below −708 are clamped there (the result, ~3e-308, is 0
//! for every purpose of the membrane update).

/// 128 / ln 2.
const N_OVER_LN2: f64 = 184.664_965_233_787_3;
// ln2/128 split so that k · LN2_HI is exact for |k| < 2^21 (LN2_HI has 32 significant bits).
const LN2_HI: f64 = 0.005_415_212_346_633_78;
const LN2_LO: f64 = 1.490_792_913_492_646_6e-12;
// 1.5 · 2^52: adding it rounds to the nearest integer and leaves that integer in the low bits.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// 2^(j/128), j = 0..128, correctly rounded (bit patterns).
static TABLE: [u64; 128] = [
    0x3ff0000000000000,
    0x3ff0163da9fb3335,
    0x3ff02c9a3e778061,
    0x3ff04315e86e7f85,
    0x3ff059b0d3158574,
    0x3ff0706b29ddf6de,
    0x3ff0874518759bc8,
    0x3ff09e3ecac6f383,
    0x3ff0b5586cf9890f,
    0x3ff0cc922b7247f7,
    0x3ff0e3ec32d3d1a2,
    0x3ff0fb66affed31b,
    0x3ff11301d0125b51,
    0x3ff12abdc06c31cc,
    0x3ff1429aaea92de0,
    0x3ff15a98c8a58e51,
    0x3ff172b83c7d517b,
    0x3ff18af9388c8dea,
    0x3ff1a35beb6fcb75,
    0x3ff1bbe084045cd4,
    0x3ff1d4873168b9aa,
    0x3ff1ed5022fcd91d,
    0x3ff2063b88628cd6,
    0x3ff21f49917ddc96,
    0x3ff2387a6e756238,
    0x3ff251ce4fb2a63f,
    0x3ff26b4565e27cdd,
    0x3ff284dfe1f56381,
    0x3ff29e9df51fdee1,
    0x3ff2b87fd0dad990,
    0x3ff2d285a6e4030b,
    0x3ff2ecafa93e2f56,
    0x3ff306fe0a31b715,
    0x3ff32170fc4cd831,
    0x3ff33c08b26416ff,
    0x3ff356c55f929ff1,
    0x3ff371a7373aa9cb,
    0x3ff38cae6d05d866,
    0x3ff3a7db34e59ff7,
    0x3ff3c32dc313a8e5,
    0x3ff3dea64c123422,
    0x3ff3fa4504ac801c,
    0x3ff4160a21f72e2a,
    0x3ff431f5d950a897,
    0x3ff44e086061892d,
    0x3ff46a41ed1d0057,
    0x3ff486a2b5c13cd0,
    0x3ff4a32af0d7d3de,
    0x3ff4bfdad5362a27,
    0x3ff4dcb299fddd0d,
    0x3ff4f9b2769d2ca7,
    0x3ff516daa2cf6642,
    0x3ff5342b569d4f82,
    0x3ff551a4ca5d920f,
    0x3ff56f4736b527da,
    0x3ff58d12d497c7fd,
    0x3ff5ab07dd485429,
    0x3ff5c9268a5946b7,
    0x3ff5e76f15ad2148,
    0x3ff605e1b976dc09,
    0x3ff6247eb03a5585,
    0x3ff6434634ccc320,
    0x3ff6623882552225,
    0x3ff68155d44ca973,
    0x3ff6a09e667f3bcd,
    0x3ff6c012750bdabf,
    0x3ff6dfb23c651a2f,
    0x3ff6ff7df9519484,
    0x3ff71f75e8ec5f74,
    0x3ff73f9a48a58174,
    0x3ff75feb564267c9,
    0x3ff780694fde5d3f,
    0x3ff7a11473eb0187,
    0x3ff7c1ed0130c132,
    0x3ff7e2f336cf4e62,
    0x3ff80427543e1a12,
    0x3ff82589994cce13,
    0x3ff8471a4623c7ad,
    0x3ff868d99b4492ed,
    0x3ff88ac7d98a6699,
    0x3ff8ace5422aa0db,
    0x3ff8cf3216b5448c,
    0x3ff8f1ae99157736,
    0x3ff9145b0b91ffc6,
    0x3ff93737b0cdc5e5,
    0x3ff95a44cbc8520f,
    0x3ff97d829fde4e50,
    0x3ff9a0f170ca07ba,
    0x3ff9c49182a3f090,
    0x3ff9e86319e32323,
    0x3ffa0c667b5de565,
    0x3ffa309bec4a2d33,
    0x3ffa5503b23e255d,
    0x3ffa799e1330b358,
    0x3ffa9e6b5579fdbf,
    0x3ffac36bbfd3f37a,
    0x3ffae89f995ad3ad,
    0x3ffb0e07298db666,
    0x3ffb33a2b84f15fb,
    0x3ffb59728de5593a,
    0x3ffb7f76f2fb5e47,
    0x3ffba5b030a1064a,
    0x3ffbcc1e904bc1d2,
    0x3ffbf2c25bd71e09,
    0x3ffc199bdd85529c,
    0x3ffc40ab5fffd07a,
    0x3ffc67f12e57d14b,
    0x3ffc8f6d9406e7b5,
    0x3ffcb720dcef9069,
    0x3ffcdf0b555dc3fa,
    0x3ffd072d4a07897c,
    0x3ffd2f87080d89f2,
    0x3ffd5818dcfba487,
    0x3ffd80e316c98398,
    0x3ffda9e603db3285,
    0x3ffdd321f301b460,
    0x3ffdfc97337b9b5f,
    0x3ffe264614f5a129,
    0x3ffe502ee78b3ff6,
    0x3ffe7a51fbc74c83,
    0x3ffea4afa2a490da,
    0x3ffecf482d8e67f1,
    0x3ffefa1bee615a27,
    0x3fff252b376bba97,
    0x3fff50765b6e4540,
    0x3fff7bfdad9cbe14,
    0x3fffa7c1819e90d8,
    0x3fffd3c22b8f71f1,
];

/// e^x for finite x ≤ 0 (see the module docs).
#[inline(always)]
pub(crate) fn exp_neg(x: f64) -> f64 {
    let (k, r) = reduce(x);
    finish(k, r, table(k))
}

/// First stage of [`exp_neg`]: x = k ln2/128 + r.
#[inline(always)]
pub(crate) fn reduce(x: f64) -> (i64, f64) {
    let x = x.max(-708.0);
    let t = x * N_OVER_LN2 + ROUND_MAGIC;
    let kf = t - ROUND_MAGIC;
    let k = (t.to_bits() as i64).wrapping_sub(ROUND_MAGIC.to_bits() as i64);
    (k, (x - kf * LN2_HI) - kf * LN2_LO)
}

/// Second stage: 2^((k mod 128)/128). Apart from the others so that a loop over several
/// arguments can do the (scalar) table loads in one place and vectorise the arithmetic.
#[inline(always)]
pub(crate) fn table(k: i64) -> f64 {
    f64::from_bits(TABLE[(k & 127) as usize])
}

/// Last stage: e^x from k, r and the table value `tj`.
#[inline(always)]
pub(crate) fn finish(k: i64, r: f64, tj: f64) -> f64 {
    // e^r − 1 = r + r² (1/2 + r/6 + r² (1/24 + r/120)).
    let r2 = r * r;
    let q = (0.5 + r * (1.0 / 6.0)) + r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
    let p = r + r2 * q;
    let scale = f64::from_bits((((k >> 7) + 1023) as u64) << 52);
    (tj + tj * p) * scale
}

#[cfg(test)]
mod tests {
    use super::exp_neg;

    #[test]
    fn matches_std_exp_to_a_few_ulp() {
        let mut worst = 0.0f64;
        let mut x = 0.0f64;
        // Dense near 0 (the usual −G·dt/C is −1e-2 .. −1e-5), then out to −700.
        for i in 0..200_000 {
            x = -(i as f64) * 1e-6;
            let rel = (exp_neg(x) - x.exp()).abs() / x.exp();
            worst = worst.max(rel);
        }
        for i in 0..200_000 {
            x = -(i as f64) * 3.5e-3;
            let rel = (exp_neg(x) - x.exp()).abs() / x.exp();
            worst = worst.max(rel);
        }
        // Pseudo-random points over the whole domain.
        let mut z = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200_000 {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            let y = -((z >> 11) as f64 / (1u64 << 53) as f64) * 708.0;
            let rel = (exp_neg(y) - y.exp()).abs() / y.exp();
            worst = worst.max(rel);
        }
        assert!(x < -699.0);
        eprintln!(
            "worst relative error {worst:e} ({} eps)",
            worst / f64::EPSILON
        );
        assert!(worst < 4.0 * f64::EPSILON, "worst relative error {worst:e}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert!(exp_neg(-1e6) < 1e-300);
    }
}
