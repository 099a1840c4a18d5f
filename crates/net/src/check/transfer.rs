//! Transfer functions whose arguments describe nothing (E0309).
//!
//! **What it checks.** Every `sense` and `motor` binding: a `window` or `pulses` whose `hi`
//! lies below its `lo`, and a `pulses` whose `period` is not positive or whose `width` is
//! not in `(0, period]`.
//!
//! **Why it matters.** A reversed window is never on and a pulse train without a period
//! has no pulses: the binding is silently dead, or (with a width past the period) always
//! on. The kernel refuses such a network when it is built, but only a check can say where
//! it was written.
//!
//! **Example.**
//! ```text
//! sense time -> ext_hc : window(lo = 2 s, hi = 1 s, gain = 0.1 nA)
//! sense time -> drive : pulses(lo = 0 s, hi = 10 s, period = 100 ms, width = 200 ms, gain = 1 nA)
//! ```
//!
//! **Instead.** `window(lo = 1 s, hi = 2 s, …)`; `width = 20 ms` (at most the period).

use super::Emitter;
use crate::graph::{Network, Transfer};
use spinal_syntax::diag::{Code, Diagnostic};
use spinal_syntax::source::Span;

/// What is wrong with `t`'s arguments, if anything; `unit` is that of its input.
fn problem(t: &Transfer, unit: &str) -> Option<String> {
    let (lo, hi) = match *t {
        Transfer::Window { lo, hi, .. } | Transfer::Pulses { lo, hi, .. } => (lo, hi),
        Transfer::Linear { .. } | Transfer::Sigmoid { .. } => return None,
    };
    if hi < lo {
        return Some(format!(
            "`hi` ({hi} {unit}) is below `lo` ({lo} {unit}): it is never on"
        ));
    }
    if let Transfer::Pulses { period, width, .. } = *t {
        if period <= 0.0 {
            return Some(format!(
                "`period` ({period} {unit}) is not positive: there are no pulses"
            ));
        }
        if !(width > 0.0 && width <= period) {
            return Some(format!(
                "`width` ({width} {unit}) is not in (0, period = {period} {unit}]: the pulses are never or always on"
            ));
        }
    }
    None
}

pub(super) fn check(net: &Network, e: &mut Emitter<'_>) {
    let mut report = |t: &Transfer, unit: &str, span: Span, binding: String, ctx| {
        if let Some(why) = problem(t, unit) {
            let d = Diagnostic::new(
                Code::OUT_OF_RANGE,
                span,
                format!("`{}` of {binding}: {why}", t.name()),
            )
            .with_label("these arguments")
            .with_help("give `lo <= hi` and, for `pulses`, `0 < width <= period`");
            e.entity(d, "", &binding, ctx);
        }
    };
    for s in &net.sensors {
        // A sensor the body lacks is E0401's; its transfer has no unit to speak of.
        let Some(kind) = s.kind else { continue };
        let binding = format!("sensor `{}`", s.sensor);
        report(&s.transfer, kind.unit(), s.transfer_span, binding, s.ctx);
    }
    for m in &net.motors {
        if let (Some(t), Some(span)) = (&m.transfer, m.transfer_span) {
            report(t, "V", span, format!("motor `{}`", m.muscle), m.ctx);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_arguments_that_describe_nothing_are_problems() {
        let pulses = |lo, hi, period, width| Transfer::Pulses {
            lo,
            hi,
            period,
            width,
            gain: 1.0,
        };
        assert!(problem(&pulses(0.0, 10.0, 1.0, 0.2), "s").is_none());
        assert!(problem(&pulses(0.0, 10.0, 1.0, 1.0), "s").is_none());
        assert!(problem(&pulses(0.0, 0.0, 1.0, 0.2), "s").is_none());
        for bad in [
            pulses(2.0, 1.0, 1.0, 0.2),
            pulses(0.0, 10.0, 0.0, 0.2),
            pulses(0.0, 10.0, 1.0, 0.0),
            pulses(0.0, 10.0, 1.0, 1.5),
        ] {
            assert!(problem(&bad, "s").is_some(), "{bad:?}");
        }
        let window = |lo, hi| Transfer::Window { lo, hi, gain: 1.0 };
        assert!(problem(&window(1.0, 2.0), "rad").is_none());
        assert!(problem(&window(2.0, 1.0), "rad")
            .unwrap()
            .contains("`hi` (1 rad) is below `lo` (2 rad)"));
        let linear = Transfer::Linear {
            gain: -1.0,
            offset: 0.0,
        };
        assert!(problem(&linear, "N").is_none());
    }
}
