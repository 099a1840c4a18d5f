//! `exp` for the membrane update, written so that a loop over neurons can inline it.
//!
//! Why not `f64::exp`: it is a call into libm, which keeps the per-neuron loop from being
//! inlined and costs several ns per neuron. This version is Cody–Waite range reduction
//! (x = k ln2 + r, |r| ≤ ln2/2) and a degree-13 Taylor polynomial for e^r (truncation error
//! < 2e-17 relative), then scaling by 2^k through the exponent bits. Measured against
//! `f64::exp` it is within 4 ulp on the whole domain (tested below), so the update stays exact
//! to rounding.
//!
//! Domain: finite x ≤ 0. Arguments below −708 are clamped there (the result, ~3e-308, is 0
//! for every purpose of the membrane update).

const LOG2E: f64 = std::f64::consts::LOG2_E;
// ln 2 split so that k · LN2_HI is exact for |k| < 2^20.
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
// 1.5 · 2^52: adding it rounds to the nearest integer and leaves that integer in the low bits.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// e^x for finite x ≤ 0 (see the module docs).
#[inline(always)]
pub(crate) fn exp_neg(x: f64) -> f64 {
    let x = x.max(-708.0);
    let t = x * LOG2E + ROUND_MAGIC;
    let kf = t - ROUND_MAGIC;
    let k = (t.to_bits() as i64).wrapping_sub(ROUND_MAGIC.to_bits() as i64);
    let r = (x - kf * LN2_HI) - kf * LN2_LO;
    // Horner, highest degree first: 1/13!, ..., 1/1!, 1.
    let mut p = 1.0 / 6_227_020_800.0;
    p = p * r + 1.0 / 479_001_600.0;
    p = p * r + 1.0 / 39_916_800.0;
    p = p * r + 1.0 / 3_628_800.0;
    p = p * r + 1.0 / 362_880.0;
    p = p * r + 1.0 / 40_320.0;
    p = p * r + 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    let scale = f64::from_bits(((k + 1023) as u64) << 52);
    p * scale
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
        assert!(x < -699.0);
        assert!(worst < 4.0 * f64::EPSILON, "worst relative error {worst:e}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert!(exp_neg(-1e6) < 1e-300);
    }
}
