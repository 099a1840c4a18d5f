//! Evaluating parameter values: module-parameter references, `tune(...)`, plasticity rules,
//! and the unit checks that decide whether a value fits where it is used.

use super::Lowerer;
use crate::graph::{TuneId, Ty};
use spinal_syntax::ast::{StpKind, Value, ValueKind};
use spinal_syntax::diag::{Code, Diagnostic};
use spinal_syntax::source::Span;
use spinal_syntax::units::Dim;

/// An evaluated value. Quantities are in SI.
#[derive(Debug, Clone)]
pub(crate) enum Val {
    Q {
        v: f64,
        dim: Dim,
        /// Written as a bare number (no unit).
        bare: bool,
        /// Where the value was written (the literal, or the module argument it came from).
        span: Span,
        tune: Option<TuneId>,
    },
    Bool(bool, Span),
    Stp {
        kind: StpKind,
        factor: Box<Val>,
        tau: Box<Val>,
        span: Span,
    },
    /// A module argument that was missing or wrong (already reported): uses of it stay
    /// silent instead of cascading.
    Poison(Span),
}

impl Val {
    pub(crate) fn span(&self) -> Span {
        match self {
            Val::Q { span, .. }
            | Val::Bool(_, span)
            | Val::Stp { span, .. }
            | Val::Poison(span) => *span,
        }
    }

    fn describe(&self) -> String {
        match self {
            Val::Q { bare: true, .. } => "a bare number".to_string(),
            Val::Q { dim, .. } => dim.describe(),
            Val::Bool(..) => "true or false".to_string(),
            Val::Stp { .. } => "a plasticity rule".to_string(),
            Val::Poison(_) => "an invalid value".to_string(),
        }
    }
}

/// A value that fits its parameter: SI number, where it was written, and its tunable.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Typed {
    pub(crate) v: f64,
    pub(crate) span: Span,
    pub(crate) tune: Option<TuneId>,
}

/// Rounds to 15 significant digits so that `10 nF` and `0.01 uF` are the same number (the
/// unit factors leave one-ulp differences otherwise) and the content hash sees the meaning.
pub(crate) fn canon(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { 0.0 } else { x };
    }
    format!("{x:.14e}").parse().unwrap_or(x)
}

/// Arguments of a module instance, visible to the module's body.
pub(crate) type Args = Vec<(String, Val)>;

impl<'a> Lowerer<'a> {
    /// Evaluates a value written at `value` with module arguments `args` in scope.
    pub(crate) fn eval(&mut self, value: &Value, args: &Args) -> Option<Val> {
        match &value.kind {
            ValueKind::Quantity(q) => Some(Val::Q {
                v: canon(q.si.value_si),
                dim: q.si.dim,
                bare: false,
                span: value.span,
                tune: None,
            }),
            ValueKind::Number(n) => Some(Val::Q {
                v: canon(n.value),
                dim: Dim::DIMENSIONLESS,
                bare: true,
                span: value.span,
                tune: None,
            }),
            ValueKind::Bool(b) => Some(Val::Bool(*b, value.span)),
            ValueKind::Ref(id) => {
                if let Some((_, v)) = args.iter().find(|(n, _)| *n == id.name) {
                    return match v {
                        Val::Poison(_) => None,
                        v => Some(v.clone()),
                    };
                }
                let names: Vec<&str> = args.iter().map(|(n, _)| n.as_str()).collect();
                let mut d = Diagnostic::new(
                    Code::UNKNOWN_NAME,
                    id.span,
                    format!("unknown name `{}`", id.name),
                )
                .with_label("not a parameter in scope");
                if let Some(s) = super::names::suggest(&id.name, names.iter().copied()) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                } else if names.is_empty() {
                    d = d.with_help("only a module's parameters can be named in a value");
                }
                self.diag(d);
                None
            }
            ValueKind::Tune(t) => {
                let init = self.eval(&t.init, args)?;
                let lo = self.eval(&t.lo, args)?;
                let hi = self.eval(&t.hi, args)?;
                let (
                    Val::Q {
                        v: vi, dim, bare, ..
                    },
                    Val::Q { v: vl, dim: dl, .. },
                    Val::Q { v: vh, dim: dh, .. },
                ) = (&init, &lo, &hi)
                else {
                    self.diag(
                        Diagnostic::new(
                            Code::WRONG_VALUE_KIND,
                            value.span,
                            "`tune` takes numbers or quantities",
                        )
                        .with_help(
                            "write `tune(init, lo .. hi)`, e.g. `tune(0.5 uS, 0.1 uS .. 2 uS)`",
                        ),
                    );
                    return None;
                };
                for (other, span) in [(dl, t.lo.span), (dh, t.hi.span)] {
                    if other != dim {
                        self.diag(
                            Diagnostic::new(
                                Code::WRONG_DIMENSION,
                                span,
                                format!(
                                    "tune bound is {}, but its initial value is {}",
                                    other.describe(),
                                    dim.describe()
                                ),
                            )
                            .with_secondary(t.init.span, "initial value"),
                        );
                        return None;
                    }
                }
                if !(vl < vh && *vl <= *vi && *vi <= *vh) {
                    let msg = if vl >= vh {
                        "tune range is empty: its lower bound is not below its upper bound"
                    } else {
                        "tune initial value lies outside its range"
                    };
                    self.diag(
                        Diagnostic::new(Code::BAD_TUNE_RANGE, value.span, msg).with_help(
                            "write `tune(init, lo .. hi)` with lo < hi and lo <= init <= hi",
                        ),
                    );
                    return None;
                }
                let id = self.tunable(value.span, *vi, *vl, *vh, *dim);
                Some(Val::Q {
                    v: *vi,
                    dim: *dim,
                    bare: *bare,
                    span: value.span,
                    tune: Some(id),
                })
            }
            ValueKind::Stp(s) => {
                let factor = self.eval(&s.factor, args)?;
                let tau = self.eval(&s.tau, args)?;
                Some(Val::Stp {
                    kind: s.kind,
                    factor: Box::new(factor),
                    tau: Box::new(tau),
                    span: value.span,
                })
            }
        }
    }

    /// Checks that `val` fits a parameter of type `ty` named `what`; reports and returns
    /// `None` when it does not.
    pub(crate) fn expect(&mut self, val: &Val, ty: Ty, what: &str, at: Span) -> Option<Typed> {
        match (val, ty) {
            (
                Val::Q {
                    v,
                    dim,
                    bare,
                    span,
                    tune,
                },
                Ty::Q(want),
            ) => {
                if *dim == want && (!*bare || want.is_dimensionless()) {
                    return Some(Typed {
                        v: *v,
                        span: *span,
                        tune: *tune,
                    });
                }
                let d = if *bare {
                    let unit = want.si_symbol();
                    Diagnostic::new(
                        Code::MISSING_UNIT,
                        at,
                        format!("`{what}` needs {}, found a bare number", want.describe()),
                    )
                    .with_label("no unit")
                    .with_help(format!(
                        "write the unit, e.g. `{} {}`",
                        fmt_plain(*v),
                        example_unit(want, &unit)
                    ))
                } else if want.is_dimensionless() {
                    Diagnostic::new(
                        Code::UNEXPECTED_UNIT,
                        at,
                        format!("`{what}` is a bare number, found {}", dim.describe()),
                    )
                    .with_label("remove the unit")
                } else {
                    Diagnostic::new(
                        Code::WRONG_DIMENSION,
                        at,
                        format!(
                            "`{what}` needs {}, found {}",
                            want.describe(),
                            dim.describe()
                        ),
                    )
                    .with_label(format!("this is {}", dim.describe()))
                };
                let d = if *span != at {
                    d.with_secondary(*span, "value given here")
                } else {
                    d
                };
                self.diag(d);
                None
            }
            (Val::Bool(b, span), Ty::Flag) => Some(Typed {
                v: if *b { 1.0 } else { 0.0 },
                span: *span,
                tune: None,
            }),
            (other, ty) => {
                self.diag(
                    Diagnostic::new(
                        Code::WRONG_VALUE_KIND,
                        at,
                        format!(
                            "`{what}` needs {}, found {}",
                            ty.describe(),
                            other.describe()
                        ),
                    )
                    .with_label("wrong kind of value"),
                );
                None
            }
        }
    }

    /// A plasticity rule: factor, recovery time constant and whether it is additive (1) or
    /// multiplicative (0), with the factor's range checked against the rule's direction.
    pub(crate) fn expect_stp(&mut self, val: &Val, at: Span) -> Option<(Typed, Typed, Typed)> {
        let Val::Stp {
            kind, factor, tau, ..
        } = val
        else {
            self.diag(
                Diagnostic::new(
                    Code::WRONG_VALUE_KIND,
                    at,
                    format!("`stp` needs a plasticity rule, found {}", val.describe()),
                )
                .with_help(
                    "write `stp = depress(0.95, 1000 ms)`, `stp = facilitate(1.1, 200 ms)` or `stp = facilitate_add(1.1, 200 ms)`",
                ),
            );
            return None;
        };
        let f = self.expect(
            factor,
            Ty::Q(Dim::DIMENSIONLESS),
            "stp factor",
            factor.span(),
        );
        let t = self.expect(tau, Ty::Q(Dim::TIME), "stp time constant", tau.span());
        let (f, t) = (f?, t?);
        let ok = match kind {
            StpKind::Depress => f.v > 0.0 && f.v <= 1.0,
            StpKind::Facilitate | StpKind::FacilitateAdd => f.v >= 1.0,
        };
        if !ok {
            let (msg, help) = match kind {
                StpKind::Depress => (
                    format!("depression factor {} is outside (0, 1]", fmt_plain(f.v)),
                    "a factor of 1 is no depression; above 1 write `facilitate(...)`",
                ),
                StpKind::Facilitate | StpKind::FacilitateAdd => (
                    format!("facilitation factor {} is below 1", fmt_plain(f.v)),
                    "below 1 the synapse depresses: write `depress(...)`",
                ),
            };
            self.diag(Diagnostic::new(Code::OUT_OF_RANGE, f.span, msg).with_help(help));
            return None;
        }
        let add = Typed {
            v: if *kind == StpKind::FacilitateAdd {
                1.0
            } else {
                0.0
            },
            span: at,
            tune: None,
        };
        Some((f, t, add))
    }
}

/// A number as Rust prints it (shortest round-trip form).
pub(crate) fn fmt_plain(x: f64) -> String {
    format!("{x}")
}

/// A unit to suggest for a dimension (`mV` for a voltage).
fn example_unit(dim: Dim, si: &str) -> String {
    match dim {
        d if d == Dim::VOLTAGE => "mV".into(),
        d if d == Dim::CURRENT => "nA".into(),
        d if d == Dim::CONDUCTANCE => "uS".into(),
        d if d == Dim::CAPACITANCE => "nF".into(),
        d if d == Dim::TIME => "ms".into(),
        _ => si.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::canon;

    #[test]
    fn canon_removes_unit_factor_noise() {
        assert_eq!(canon(10.0 * 1e-9), canon(0.01 * 1e-6));
        assert_eq!(canon(-60.0 * 1e-3), -0.06);
        assert_eq!(canon(0.0), 0.0);
        assert_eq!(canon(-0.0).to_bits(), 0.0f64.to_bits());
    }
}
