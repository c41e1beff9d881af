//! Scalar expressions of the derivation output: parsing, exact constants,
//! operation counts and Rust emission.
//!
//! The derivation prints expressions in a small grammar: integers, symbols,
//! `+ - * /`, unary minus, parentheses and `powi(expr, k)`. That grammar is a
//! subset of Rust expressions, so `syn` parses it and this module only has to
//! reject what falls outside the subset.

use std::fmt;

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// An exact rational constant `num / den` (`den > 0`, reduced).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rational {
    /// Numerator.
    pub num: i128,
    /// Denominator, always positive.
    pub den: i128,
}

impl Rational {
    /// The integer `n`.
    pub const fn integer(n: i128) -> Self {
        Rational { num: n, den: 1 }
    }

    /// `num / den` reduced; `None` for a zero denominator or overflow.
    pub fn new(num: i128, den: i128) -> Option<Self> {
        if den == 0 {
            return None;
        }
        let g = gcd(num.unsigned_abs(), den.unsigned_abs());
        let g = i128::try_from(g).ok()?;
        let sign = if den < 0 { -1 } else { 1 };
        Some(Rational {
            num: sign * (num / g),
            den: sign * (den / g),
        })
    }

    /// Whether this is exactly zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// The nearest `f64`. Exact integers and quotients of integers below
    /// 2^53 are correctly rounded (one IEEE division of exact operands).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    fn checked_mul(self, other: Self) -> Option<Self> {
        Rational::new(
            self.num.checked_mul(other.num)?,
            self.den.checked_mul(other.den)?,
        )
    }

    fn checked_div(self, other: Self) -> Option<Self> {
        Rational::new(
            self.num.checked_mul(other.den)?,
            self.den.checked_mul(other.num)?,
        )
    }
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1)
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// A binary arithmetic operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

/// A scalar expression over named symbols.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// An exact constant.
    Number(Rational),
    /// An input component (`c0x`) or an earlier temporary (`x3`).
    Symbol(String),
    /// `-e`
    Neg(Box<Expr>),
    /// `l op r`
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `base^k` with a non-zero integer exponent.
    Powi(Box<Expr>, i32),
}

/// Why an expression string was rejected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError(pub String);

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl Expr {
    /// Parses one expression of the derivation grammar, folding constant
    /// sub-expressions (`3/5`, `-2`) into exact rationals.
    pub fn parse(text: &str) -> Result<Expr, ParseError> {
        let parsed: syn::Expr =
            syn::parse_str(text).map_err(|e| ParseError(format!("cannot parse `{text}`: {e}")))?;
        from_syn(&parsed)
    }

    /// Every symbol the expression reads, in order of first appearance.
    pub fn symbols(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.visit_symbols(&mut |name| {
            if !out.contains(&name) {
                out.push(name);
            }
        });
        out
    }

    fn visit_symbols<'a>(&'a self, f: &mut impl FnMut(&'a str)) {
        match self {
            Expr::Number(_) => {}
            Expr::Symbol(name) => f(name),
            Expr::Neg(e) | Expr::Powi(e, _) => e.visit_symbols(f),
            Expr::Binary(_, l, r) => {
                l.visit_symbols(f);
                r.visit_symbols(f);
            }
        }
    }

    /// The value in `f64`, each symbol's value from `value`; `None` for a
    /// symbol it does not know. An interpreter of the derivation output,
    /// independent of the emitted code, so a test can check a derivation
    /// before any of it is compiled.
    pub fn eval(&self, value: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        Some(match self {
            Expr::Number(r) => r.to_f64(),
            Expr::Symbol(name) => value(name)?,
            Expr::Neg(e) => -e.eval(value)?,
            Expr::Powi(e, k) => e.eval(value)?.powi(*k),
            Expr::Binary(op, l, r) => {
                let (l, r) = (l.eval(value)?, r.eval(value)?);
                match op {
                    BinOp::Add => l + r,
                    BinOp::Sub => l - r,
                    BinOp::Mul => l * r,
                    BinOp::Div => l / r,
                }
            }
        })
    }

    /// Whether the expression is the constant zero.
    pub fn is_zero(&self) -> bool {
        matches!(self, Expr::Number(r) if r.is_zero())
    }

    /// Adds this expression's floating-point operations (as emitted) to `ops`.
    pub fn count_ops(&self, ops: &mut OpCount) {
        match self {
            Expr::Number(_) | Expr::Symbol(_) => {}
            Expr::Neg(e) => {
                ops.neg += 1;
                e.count_ops(ops);
            }
            Expr::Binary(op, l, r) => {
                match op {
                    BinOp::Add | BinOp::Sub => ops.add += 1,
                    BinOp::Mul => ops.mul += 1,
                    BinOp::Div => ops.div += 1,
                }
                l.count_ops(ops);
                r.count_ops(ops);
            }
            Expr::Powi(e, k) => {
                ops.mul += k.unsigned_abs().saturating_sub(1) as usize;
                if *k < 0 {
                    ops.div += 1;
                }
                e.count_ops(ops);
            }
        }
    }

    /// Rust tokens computing this expression for a float type `F` that
    /// implements the kernel's `Real` trait. Symbols become identifiers of
    /// the same name; constants become `F::from_f64(..)`, which the compiler
    /// folds, so the generated code is exact to the float type's rounding.
    pub fn to_tokens(&self) -> TokenStream {
        self.tokens_at(Precedence::Lowest)
    }

    fn tokens_at(&self, context: Precedence) -> TokenStream {
        let own = self.precedence();
        let inner = match self {
            Expr::Number(r) => number_tokens(*r),
            Expr::Symbol(name) => {
                let ident = format_ident!("{}", name);
                quote!(#ident)
            }
            Expr::Neg(e) => {
                let e = e.tokens_at(Precedence::Unary);
                quote!(-#e)
            }
            Expr::Binary(op, l, r) => {
                let lt = l.tokens_at(own);
                // The right operand of `-` and `/` binds tighter than the operator.
                let rt = match op {
                    BinOp::Sub | BinOp::Div => r.tokens_at(own.tighter()),
                    BinOp::Add | BinOp::Mul => r.tokens_at(own),
                };
                match op {
                    BinOp::Add => quote!(#lt + #rt),
                    BinOp::Sub => quote!(#lt - #rt),
                    BinOp::Mul => quote!(#lt * #rt),
                    BinOp::Div => quote!(#lt / #rt),
                }
            }
            Expr::Powi(base, k) => {
                let b = base.tokens_at(Precedence::Atom);
                let mut product = b.clone();
                for _ in 1..k.unsigned_abs() {
                    product = quote!(#product * #b);
                }
                if *k < 0 {
                    let product = if k.unsigned_abs() > 1 {
                        quote!((#product))
                    } else {
                        product
                    };
                    quote!(F::ONE / #product)
                } else {
                    product
                }
            }
        };
        if own < context {
            quote!((#inner))
        } else {
            inner
        }
    }

    fn precedence(&self) -> Precedence {
        match self {
            Expr::Number(_) | Expr::Symbol(_) => Precedence::Atom,
            Expr::Neg(_) => Precedence::Unary,
            Expr::Binary(BinOp::Add | BinOp::Sub, ..) => Precedence::Sum,
            Expr::Binary(BinOp::Mul | BinOp::Div, ..) => Precedence::Product,
            Expr::Powi(_, k) if *k < 0 => Precedence::Product,
            Expr::Powi(_, k) if *k == 1 => Precedence::Atom,
            Expr::Powi(..) => Precedence::Product,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Precedence {
    Lowest,
    Sum,
    Product,
    Unary,
    Atom,
}

impl Precedence {
    fn tighter(self) -> Precedence {
        match self {
            Precedence::Lowest => Precedence::Sum,
            Precedence::Sum => Precedence::Product,
            Precedence::Product => Precedence::Unary,
            Precedence::Unary | Precedence::Atom => Precedence::Atom,
        }
    }
}

fn number_tokens(r: Rational) -> TokenStream {
    match (r.num, r.den) {
        (0, _) => quote!(F::ZERO),
        (1, 1) => quote!(F::ONE),
        _ => {
            // Validation guarantees a finite value; the sign is a separate token.
            let lit = proc_macro2::Literal::f64_suffixed(r.to_f64().abs());
            if r.num < 0 {
                quote!(F::from_f64(-#lit))
            } else {
                quote!(F::from_f64(#lit))
            }
        }
    }
}

/// Floating-point operations of a generated function.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
}

impl OpCount {
    /// All operations.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ops: {} add/sub, {} mul, {} div, {} neg",
            self.total(),
            self.add,
            self.mul,
            self.div,
            self.neg
        )
    }
}

fn from_syn(e: &syn::Expr) -> Result<Expr, ParseError> {
    use syn::Expr as S;
    match e {
        S::Paren(p) => from_syn(&p.expr),
        S::Group(g) => from_syn(&g.expr),
        S::Lit(lit) => match &lit.lit {
            syn::Lit::Int(i) if i.suffix().is_empty() => i
                .base10_parse::<i128>()
                .map(|n| Expr::Number(Rational::integer(n)))
                .map_err(|e| ParseError(format!("integer `{i}`: {e}"))),
            other => Err(ParseError(format!(
                "only integer constants are exact; found `{}`",
                quote!(#other)
            ))),
        },
        S::Path(p) if p.qself.is_none() => match p.path.get_ident() {
            Some(ident) => Ok(Expr::Symbol(ident.to_string())),
            None => Err(ParseError(format!(
                "`{}` is not a plain symbol",
                quote!(#p)
            ))),
        },
        S::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => {
            let inner = from_syn(&u.expr)?;
            Ok(match inner {
                Expr::Number(r) => Expr::Number(Rational {
                    num: -r.num,
                    den: r.den,
                }),
                other => Expr::Neg(Box::new(other)),
            })
        }
        S::Binary(b) => {
            let op = match b.op {
                syn::BinOp::Add(_) => BinOp::Add,
                syn::BinOp::Sub(_) => BinOp::Sub,
                syn::BinOp::Mul(_) => BinOp::Mul,
                syn::BinOp::Div(_) => BinOp::Div,
                other => {
                    return Err(ParseError(format!(
                        "operator `{}` is not part of the grammar",
                        quote!(#other)
                    )))
                }
            };
            let l = from_syn(&b.left)?;
            let r = from_syn(&b.right)?;
            fold(op, l, r)
        }
        S::Call(call) => {
            let name = match &*call.func {
                S::Path(p) => p.path.get_ident().map(|i| i.to_string()),
                _ => None,
            };
            if name.as_deref() != Some("powi") || call.args.len() != 2 {
                return Err(ParseError(format!(
                    "unknown function call `{}`: only powi(expr, k) is allowed",
                    quote!(#call)
                )));
            }
            let mut args = call.args.iter();
            let base = args.next().map(from_syn).transpose()?;
            let exp = args.next().map(from_syn).transpose()?;
            match (base, exp) {
                (Some(base), Some(Expr::Number(k))) if k.den == 1 && k.num != 0 => {
                    let k = i32::try_from(k.num)
                        .map_err(|_| ParseError(format!("exponent {k} is too large")))?;
                    Ok(Expr::Powi(Box::new(base), k))
                }
                _ => Err(ParseError(format!(
                    "powi needs a non-zero integer exponent: `{}`",
                    quote!(#call)
                ))),
            }
        }
        other => Err(ParseError(format!(
            "`{}` is not part of the expression grammar",
            quote!(#other)
        ))),
    }
}

/// Folds operations on two constants into one exact constant.
fn fold(op: BinOp, l: Expr, r: Expr) -> Result<Expr, ParseError> {
    // Dividing by a constant is multiplying by its exact reciprocal: one
    // rounding either way, and a multiplication is several times cheaper.
    if let (BinOp::Div, Expr::Number(b)) = (op, &r) {
        if !matches!(l, Expr::Number(_)) && !b.is_zero() {
            let reciprocal = Rational::new(b.den, b.num)
                .ok_or_else(|| ParseError(format!("cannot invert {b}")))?;
            return Ok(Expr::Binary(
                BinOp::Mul,
                Box::new(l),
                Box::new(Expr::Number(reciprocal)),
            ));
        }
    }
    if let (Expr::Number(a), Expr::Number(b)) = (&l, &r) {
        let folded = match op {
            BinOp::Mul => a.checked_mul(*b),
            BinOp::Div => a.checked_div(*b),
            // Sums of constants are never printed by the derivation; keep them as written.
            BinOp::Add | BinOp::Sub => return Ok(Expr::Binary(op, Box::new(l), Box::new(r))),
        };
        return folded.map(Expr::Number).ok_or_else(|| {
            ParseError(format!(
                "constant {a} {op:?} {b} overflows or divides by zero"
            ))
        });
    }
    Ok(Expr::Binary(op, Box::new(l), Box::new(r)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn emitted(text: &str) -> String {
        Expr::parse(text).unwrap().to_tokens().to_string()
    }

    #[test]
    fn rationals_fold_exactly() {
        assert_eq!(
            Expr::parse("3/6").unwrap(),
            Expr::Number(Rational { num: 1, den: 2 })
        );
        assert_eq!(
            Expr::parse("-4/6").unwrap(),
            Expr::Number(Rational { num: -2, den: 3 })
        );
        assert!(Expr::parse("1/0").is_err());
    }

    #[test]
    fn precedence_is_kept_on_emission() {
        assert_eq!(emitted("a - (b - c)"), "a - (b - c)");
        assert_eq!(emitted("(a - b) - c"), "a - b - c");
        assert_eq!(emitted("a/(b*c)"), "a / (b * c)");
        assert_eq!(emitted("a*b/c"), "a * b / c");
        assert_eq!(emitted("-(a + b)*c"), "- (a + b) * c");
        assert_eq!(
            emitted("3*a/5"),
            "F :: from_f64 (3f64) * a * F :: from_f64 (0.2f64)"
        );
        assert_eq!(emitted("a/(-4)"), "a * F :: from_f64 (- 0.25f64)");
    }

    #[test]
    fn powers_unroll_into_products() {
        assert_eq!(emitted("powi(T, 3)"), "T * T * T");
        assert_eq!(emitted("1/powi(T, 2)"), "F :: ONE / (T * T)");
        assert_eq!(emitted("powi(a + b, 2)"), "(a + b) * (a + b)");
        assert_eq!(emitted("powi(T, -2)"), "F :: ONE / (T * T)");
    }

    #[test]
    fn operations_are_counted_as_emitted() {
        let mut ops = OpCount::default();
        Expr::parse("-a*powi(T, 3)/7 + b")
            .unwrap()
            .count_ops(&mut ops);
        assert_eq!(
            ops,
            OpCount {
                add: 1,
                mul: 4,
                div: 0,
                neg: 1
            }
        );
    }

    #[test]
    fn outside_the_grammar_is_rejected() {
        for bad in [
            "sqrt(a)",
            "a.b",
            "a % b",
            "1.5*a",
            "powi(a, b)",
            "a::b",
            "powi(a, 0)",
        ] {
            assert!(Expr::parse(bad).is_err(), "{bad} should be rejected");
        }
    }

    #[test]
    fn symbols_are_listed_once_in_order() {
        assert_eq!(
            Expr::parse("b*a + powi(b, 2) - c").unwrap().symbols(),
            vec!["b", "a", "c"]
        );
    }
}
