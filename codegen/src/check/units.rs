//! Unit strings and the dimension algebra (model-dsl/README.md, "Units and dimensions").
//!
//! A model's unit system is the paper's lb-in-s: every quantity is a number in pounds (force),
//! inches and seconds. A unit string names a [`Dim`], the exponents of the three base dimensions
//! force, length and time. Angles are dimensionless (`rad` is 1, as in the SI): a moment is lb·in
//! whether or not the unit says `/rad`, and an arc `R * phi` is a length. Only units that are
//! numerically 1 in lb-in-s are accepted (`psi` = lb/in², `Hz` = 1/s); a unit with a scale factor
//! (`ft`, `mm`, `kN`, `deg`, …) is an error naming the factor and the unit to write instead, since
//! accepting it would apply no conversion to the number.

use std::fmt;

/// A reduced fraction `n/d` (`d > 0`), an exponent of a base dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ratio {
    n: i64,
    d: i64,
}

fn gcd128(a: i128, b: i128) -> i128 {
    if b == 0 {
        a.abs()
    } else {
        gcd128(b, a % b)
    }
}

impl Ratio {
    pub const ZERO: Ratio = Ratio { n: 0, d: 1 };

    /// `n/d` reduced; `None` for `d == 0` or an exponent too large to be a unit's.
    pub fn new(n: i64, d: i64) -> Option<Ratio> {
        Ratio::wide(n as i128, d as i128)
    }

    /// [`Ratio::new`] of a wide numerator and denominator (products of two exponents).
    fn wide(n: i128, d: i128) -> Option<Ratio> {
        if d == 0 {
            return None;
        }
        let g = gcd128(n, d).max(1);
        let s = if d < 0 { -1 } else { 1 };
        let (n, d) = (s * n / g, s * d / g);
        const MAX: i128 = 1 << 40;
        if n.abs() > MAX || d > MAX {
            return None;
        }
        Some(Ratio {
            n: n as i64,
            d: d as i64,
        })
    }

    pub fn int(n: i64) -> Ratio {
        Ratio { n, d: 1 }
    }

    /// The fraction equal to `v` with the smallest denominator up to 1000, if there is one
    /// (`1.75` → 7/4): the exponent of `sgnpow(u, 1.75)`.
    pub fn from_f64(v: f64) -> Option<Ratio> {
        if !v.is_finite() || v.abs() > 1e6 {
            return None;
        }
        (1..=1000i64).find_map(|d| {
            let n = (v * d as f64).round();
            (n / d as f64 == v)
                .then(|| Ratio::new(n as i64, d))
                .flatten()
        })
    }

    fn add(self, o: Ratio) -> Option<Ratio> {
        let w = |x: i64| x as i128;
        Ratio::wide(w(self.n) * w(o.d) + w(o.n) * w(self.d), w(self.d) * w(o.d))
    }

    fn mul(self, o: Ratio) -> Option<Ratio> {
        let w = |x: i64| x as i128;
        Ratio::wide(w(self.n) * w(o.n), w(self.d) * w(o.d))
    }

    fn is_zero(self) -> bool {
        self.n == 0
    }

    fn abs(self) -> Ratio {
        Ratio {
            n: self.n.abs(),
            d: self.d,
        }
    }

    fn is_one(self) -> bool {
        self.n == self.d
    }
}

impl fmt::Display for Ratio {
    /// `2`, `1.75` (a denominator of 2, 4, 5, 8, 10, …), otherwise `(1/3)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.d == 1 {
            return write!(f, "{}", self.n);
        }
        let mut d = self.d;
        while d % 2 == 0 {
            d /= 2;
        }
        while d % 5 == 0 {
            d /= 5;
        }
        if d == 1 {
            write!(f, "{}", self.n as f64 / self.d as f64)
        } else {
            write!(f, "({}/{})", self.n, self.d)
        }
    }
}

/// The dimension of a quantity: exponents of force (lb), length (in) and time (s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dim {
    e: [Ratio; 3],
}

/// The base units, in the order of [`Dim`]'s exponents.
const BASE: [&str; 3] = ["lb", "in", "s"];

impl Dim {
    pub const ONE: Dim = Dim {
        e: [Ratio::ZERO; 3],
    };
    pub const FORCE: Dim = Dim::base(0);
    pub const LENGTH: Dim = Dim::base(1);
    pub const TIME: Dim = Dim::base(2);

    const fn base(k: usize) -> Dim {
        let mut e = [Ratio::ZERO; 3];
        e[k] = Ratio { n: 1, d: 1 };
        Dim { e }
    }

    /// `self · o`; `None` if an exponent overflows.
    pub fn checked_mul(self, o: Dim) -> Option<Dim> {
        let mut e = self.e;
        for (a, b) in e.iter_mut().zip(o.e) {
            *a = a.add(b)?;
        }
        Some(Dim { e })
    }

    /// `self / o`.
    pub fn checked_div(self, o: Dim) -> Option<Dim> {
        self.checked_mul(o.pow(Ratio::int(-1))?)
    }

    /// `self ^ p`.
    pub fn pow(self, p: Ratio) -> Option<Dim> {
        let mut e = self.e;
        for a in e.iter_mut() {
            *a = a.mul(p)?;
        }
        Some(Dim { e })
    }

    pub fn is_one(self) -> bool {
        self.e.iter().all(|r| r.is_zero())
    }
}

impl fmt::Display for Dim {
    /// The canonical lb-in-s spelling: `lb*s^2/in`, `1/(in^2*s)`, `dimensionless`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_one() {
            return f.write_str("dimensionless");
        }
        let part = |neg: bool| -> Vec<String> {
            BASE.iter()
                .zip(self.e)
                .filter(|(_, r)| !r.is_zero() && (r.n < 0) == neg)
                .map(|(b, r)| {
                    let r = r.abs();
                    if r.is_one() {
                        b.to_string()
                    } else {
                        format!("{b}^{r}")
                    }
                })
                .collect()
        };
        let (num, den) = (part(false), part(true));
        let num = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        match den.len() {
            0 => f.write_str(&num),
            1 => write!(f, "{num}/{}", den[0]),
            _ => write!(f, "{num}/({})", den.join("*")),
        }
    }
}

/// The units a unit string may name, each exactly 1 in lb-in-s.
pub const UNITS: &[(&str, &str)] = &[
    ("lb", "pound-force"),
    ("in", "inch"),
    ("s", "second"),
    ("rad", "radian, dimensionless"),
    ("psi", "lb/in^2"),
    ("Hz", "1/s"),
];

fn unit_dim(name: &str) -> Option<Dim> {
    Some(match name {
        "lb" => Dim::FORCE,
        "in" => Dim::LENGTH,
        "s" => Dim::TIME,
        "rad" => Dim::ONE,
        "psi" => Dim::FORCE.checked_div(Dim::LENGTH.pow(Ratio::int(2))?)?,
        "Hz" => Dim::ONE.checked_div(Dim::TIME)?,
        _ => return None,
    })
}

/// Units with a scale factor in lb-in-s: `(name, its size, what to write instead)`.
const SCALED: &[(&str, &str, &str)] = &[
    ("ft", "12 in", "in"),
    ("yd", "36 in", "in"),
    ("mi", "63360 in", "in"),
    ("mm", "1/25.4 in", "in"),
    ("cm", "1/2.54 in", "in"),
    ("m", "39.37 in", "in"),
    ("km", "39370 in", "in"),
    ("N", "0.2248 lb", "lb"),
    ("kN", "224.8 lb", "lb"),
    ("kip", "1000 lb", "lb"),
    ("kips", "1000 lb", "lb"),
    ("ksi", "1000 psi", "psi"),
    ("Pa", "1.450e-4 psi", "psi"),
    ("kPa", "0.1450 psi", "psi"),
    ("MPa", "145.0 psi", "psi"),
    ("GPa", "1.450e5 psi", "psi"),
    ("bar", "14.50 psi", "psi"),
    ("ms", "0.001 s", "s"),
    ("min", "60 s", "s"),
    ("h", "3600 s", "s"),
    ("deg", "pi/180 rad", "rad"),
    ("rev", "2 pi rad", "rad"),
    ("rpm", "2 pi/60 rad/s", "rad/s"),
    ("kg", "a mass, 5.710e-3 lb*s^2/in", "lb*s^2/in"),
    ("g", "a mass, 5.710e-6 lb*s^2/in", "lb*s^2/in"),
    ("slug", "a mass, 1/12 lb*s^2/in", "lb*s^2/in"),
    ("lbm", "a mass, 1/386.09 lb*s^2/in", "lb*s^2/in"),
];

/// Parse a unit string into its dimension. The error is a one-line message naming the string
/// and the problem (an unknown unit with a "did you mean", a scaled unit with its factor).
///
/// Grammar: `-` or `1` (dimensionless), or `FACTOR (('*' | '/') FACTOR)*`, left to right, with
/// `FACTOR = (NAME | 1 | '(' UNIT ')') ['^' EXPONENT]` and `EXPONENT` an integer, a decimal
/// (`1.75`), or `(n/d)`, each optionally negative.
pub fn parse(s: &str) -> Result<Dim, String> {
    let t = s.trim();
    if t == "-" {
        return Ok(Dim::ONE);
    }
    if t.is_empty() {
        return Err(format!(
            "empty unit \"{s}\"; write e.g. \"lb/in\", or \"-\" for a dimensionless quantity"
        ));
    }
    let toks = tokens(t).map_err(|m| format!("unit \"{s}\": {m}"))?;
    let mut p = Parser { toks: &toks, at: 0 };
    let d = p.product().map_err(|m| format!("unit \"{s}\": {m}"))?;
    if let Some(tok) = p.toks.get(p.at) {
        return Err(format!("unit \"{s}\": unexpected `{tok}`"));
    }
    Ok(d)
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Name(String),
    Num(String),
    Op(char),
}

impl fmt::Display for Tok {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tok::Name(n) | Tok::Num(n) => f.write_str(n),
            Tok::Op(c) => write!(f, "{c}"),
        }
    }
}

fn tokens(s: &str) -> Result<Vec<Tok>, String> {
    let cs: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < cs.len() {
        let c = cs[k];
        if c.is_whitespace() {
            k += 1;
        } else if c.is_alphabetic() || c == '_' {
            let a = k;
            while k < cs.len() && (cs[k].is_alphanumeric() || cs[k] == '_') {
                k += 1;
            }
            out.push(Tok::Name(cs[a..k].iter().collect()));
        } else if c.is_ascii_digit() || c == '.' {
            let a = k;
            while k < cs.len() && (cs[k].is_ascii_digit() || cs[k] == '.') {
                k += 1;
            }
            out.push(Tok::Num(cs[a..k].iter().collect()));
        } else if "*/^()-".contains(c) {
            out.push(Tok::Op(c));
            k += 1;
        } else {
            return Err(format!(
                "unexpected character `{c}` (units combine with `*`, `/`, `^` and parentheses)"
            ));
        }
    }
    Ok(out)
}

struct Parser<'a> {
    toks: &'a [Tok],
    at: usize,
}

const TOO_LARGE: &str = "exponent too large";

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at)
    }

    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(&Tok::Op(c)) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    fn product(&mut self) -> Result<Dim, String> {
        let mut d = self.factor()?;
        loop {
            if self.eat('*') {
                d = d.checked_mul(self.factor()?).ok_or(TOO_LARGE)?;
            } else if self.eat('/') {
                d = d.checked_div(self.factor()?).ok_or(TOO_LARGE)?;
            } else {
                return Ok(d);
            }
        }
    }

    fn factor(&mut self) -> Result<Dim, String> {
        let base = match self.peek().cloned() {
            Some(Tok::Op('(')) => {
                self.at += 1;
                let d = self.product()?;
                if !self.eat(')') {
                    return Err("missing `)`".into());
                }
                d
            }
            Some(Tok::Num(n)) if n == "1" => {
                self.at += 1;
                Dim::ONE
            }
            Some(Tok::Num(n)) => {
                return Err(format!(
                    "a number `{n}` in a unit (a unit is 1 in lb-in-s; only `1` stands for itself)"
                ))
            }
            Some(Tok::Name(n)) => {
                self.at += 1;
                name_dim(&n)?
            }
            Some(t) => return Err(format!("expected a unit name before `{t}`")),
            None => return Err("expected a unit name at the end".into()),
        };
        if !self.eat('^') {
            return Ok(base);
        }
        let p = self.exponent()?;
        base.pow(p).ok_or_else(|| TOO_LARGE.into())
    }

    fn exponent(&mut self) -> Result<Ratio, String> {
        let paren = self.eat('(');
        let neg = self.eat('-');
        let mut r = self.number()?;
        if paren {
            if self.eat('/') {
                let d = self.number()?;
                r = r
                    .mul(Ratio::new(d.d, d.n).ok_or("zero denominator in an exponent")?)
                    .ok_or(TOO_LARGE)?;
            }
            if !self.eat(')') {
                return Err("missing `)` after the exponent".into());
            }
        }
        Ok(if neg { Ratio { n: -r.n, d: r.d } } else { r })
    }

    /// An unsigned integer or decimal, exactly.
    fn number(&mut self) -> Result<Ratio, String> {
        let Some(Tok::Num(n)) = self.peek().cloned() else {
            return Err(match self.peek() {
                Some(t) => format!("expected an exponent after `^`, found `{t}`"),
                None => "expected an exponent after `^`".into(),
            });
        };
        self.at += 1;
        let bad = || format!("malformed exponent `{n}`");
        let (int, frac) = n.split_once('.').unwrap_or((&n, ""));
        if int.is_empty() && frac.is_empty() || frac.contains('.') || frac.len() > 6 {
            return Err(bad());
        }
        let den = 10i64.pow(frac.len() as u32);
        let num = format!("{int}{frac}").parse::<i64>().map_err(|_| bad())?;
        Ratio::new(num, den).ok_or_else(bad)
    }
}

fn name_dim(n: &str) -> Result<Dim, String> {
    if let Some(d) = unit_dim(n) {
        return Ok(d);
    }
    if let Some((_, size, instead)) = SCALED.iter().find(|(u, ..)| *u == n) {
        return Err(format!(
            "`{n}` is not a unit of the model's unit system lb-in-s (1 {n} = {size}, and the number would not be converted); write the quantity in `{instead}`"
        ));
    }
    let names: Vec<String> = UNITS.iter().map(|(u, _)| u.to_string()).collect();
    let hint = crate::suggest::closest(n, names.iter())
        .map(|c| format!("did you mean `{c}`? "))
        .unwrap_or_default();
    Err(format!(
        "unknown unit `{n}`; {hint}the units are {} (lb-in-s), and `-` or `1` for a dimensionless quantity",
        UNITS
            .iter()
            .map(|(u, _)| format!("`{u}`"))
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(s: &str) -> Dim {
        parse(s).unwrap_or_else(|e| panic!("{e}"))
    }

    fn pow(d: Dim, n: i64) -> Dim {
        d.pow(Ratio::int(n)).unwrap()
    }

    #[test]
    fn every_unit_of_the_shipped_models_parses_to_its_dimension() {
        let (f, l, t) = (Dim::FORCE, Dim::LENGTH, Dim::TIME);
        let m = |a: Dim, b: Dim| a.checked_mul(b).unwrap();
        let q = |a: Dim, b: Dim| a.checked_div(b).unwrap();
        let psi = q(f, pow(l, 2));
        let cases = [
            ("lb*s^2/in", q(m(f, pow(t, 2)), l)),
            ("lb/in", q(f, l)),
            ("-", Dim::ONE),
            ("1", Dim::ONE),
            ("lb", f),
            ("psi", psi),
            ("lb/in^2", psi),
            ("in^2", pow(l, 2)),
            ("in/s", q(l, t)),
            ("lb*in*s^2", m(m(f, l), pow(t, 2))),
            ("1/s", q(Dim::ONE, t)),
            ("Hz", q(Dim::ONE, t)),
            ("lb*in/rad", m(f, l)),
            ("lb*in*s/rad", m(m(f, l), t)),
            ("rad/s", q(Dim::ONE, t)),
            ("psi*s/in", q(m(psi, t), l)),
            ("rad", Dim::ONE),
            ("in^5/lb", q(pow(l, 5), f)),
            ("in^5/(lb*s)", q(q(pow(l, 5), f), t)),
            ("1/(in^4*s)", q(q(Dim::ONE, pow(l, 4)), t)),
            ("rad/(in^2*s)", q(q(Dim::ONE, pow(l, 2)), t)),
            ("in^3", pow(l, 3)),
            ("in^(-1)", q(Dim::ONE, l)),
            ("in^-1", q(Dim::ONE, l)),
            ("in^(1/2)", l.pow(Ratio::new(1, 2).unwrap()).unwrap()),
            (" lb * in ", m(f, l)),
        ];
        for (s, want) in cases {
            assert_eq!(d(s), want, "{s}");
        }
        // psi*s^1.75/in^1.75 = lb * s^1.75 / in^3.75
        let r = d("psi*s^1.75/in^1.75");
        assert_eq!(r.to_string(), "lb*s^1.75/in^3.75");
        assert_eq!(d("lb*s^1.75/in^3.75"), r);
    }

    #[test]
    fn display_is_canonical_and_parses_back() {
        for s in [
            "lb*s^2/in",
            "1/(in^2*s)",
            "lb*in",
            "1/s",
            "in^(1/3)",
            "lb^(-2/3)*s",
        ] {
            let dim = d(s);
            assert_eq!(d(&dim.to_string()), dim, "{s} -> {dim}");
        }
        assert_eq!(d("psi").to_string(), "lb/in^2");
        assert_eq!(d("rad").to_string(), "dimensionless");
        assert_eq!(d("lb^(-2/3)*s").to_string(), "s/lb^(2/3)");
    }

    #[test]
    fn scaled_and_unknown_units_are_errors_that_say_what_to_write() {
        let e = parse("ft").unwrap_err();
        assert!(
            e.contains("1 ft = 12 in") && e.contains("write the quantity in `in`"),
            "{e}"
        );
        let e = parse("lb*deg").unwrap_err();
        assert!(e.contains("deg") && e.contains("`rad`"), "{e}");
        let e = parse("lbs/in").unwrap_err();
        assert!(e.contains("unknown unit `lbs`; did you mean `lb`?"), "{e}");
        let e = parse("pis").unwrap_err();
        assert!(e.contains("did you mean `psi`?"), "{e}");
        for bad in [
            "", "lb*", "lb/(in", "lb^", "2*lb", "lb in", "lb^1.2.3", "lb%in",
        ] {
            let e = parse(bad).unwrap_err();
            assert!(e.contains("unit \""), "{bad}: {e}");
        }
    }

    #[test]
    fn huge_exponents_are_errors_not_overflows() {
        assert!(parse("in^999999*in^999999").is_ok());
        let e = parse("((in^999999)^999999)^999999").unwrap_err();
        assert!(e.contains("exponent too large"), "{e}");
        assert!(parse("in^(1/0)").is_err());
        let big = Dim::LENGTH.pow(Ratio::new(1 << 39, 3).unwrap()).unwrap();
        assert_eq!(big.pow(Ratio::new(1 << 39, 7).unwrap()), None);
    }

    #[test]
    fn ratio_from_f64_finds_small_fractions_only() {
        assert_eq!(Ratio::from_f64(1.75), Ratio::new(7, 4));
        assert_eq!(Ratio::from_f64(-2.0), Ratio::new(-2, 1));
        assert_eq!(Ratio::from_f64(1.0 / 3.0), Ratio::new(1, 3));
        assert_eq!(Ratio::from_f64(std::f64::consts::PI), None);
        assert_eq!(Ratio::from_f64(f64::NAN), None);
    }
}
