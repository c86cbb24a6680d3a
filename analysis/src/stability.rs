//! Eigenvalues of the linearization (paper Eq. 39) and the stability decision: the one home of
//! the stability tolerance, "unstable" and "least stable".
//!
//! Each eigenvalue `λ = σ + iω` of the state matrix (1/s) is a mode with frequency `|ω|/2π` (Hz)
//! and damping ratio `ζ = −σ/|λ|`. Conjugate pairs are kept once (ω ≥ 0, [`pairs_once`]).
//!
//! A set of eigenvalues is *unstable* when some `σ > STABILITY_TOL · ρ`, `ρ = max |λ|` the
//! spectral radius: the QR algorithm is backward stable, so a real part that is exactly zero
//! comes out as ±O(ε·ρ) and must not be read as growth (docs/conventions.md, "Numerical
//! conventions"). Each eigenvalue of a set has one [`Growth`] class under the same tolerance
//! ([`classify`]): growing, decaying, marginal (|σ| within the tolerance: an undamped mode) or
//! unresolved; the set's [`Verdict`] follows from its classes, so a figure or table that shows
//! the classes never disagrees with the verdict.

use serde::Serialize;
use squeal_runtime::eigen::C64;

use crate::ser::ser_f64;

/// Relative stability tolerance: a real part counts as growth only above `STABILITY_TOL · ρ`.
pub const STABILITY_TOL: f64 = 1e-9;

/// One eigenvalue λ = re + i·im of the state matrix (Eq. 39).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Eigen {
    /// Real part (1/s); > 0 means growth.
    #[serde(serialize_with = "ser_f64")]
    pub re: f64,
    /// Imaginary part (rad/s).
    #[serde(serialize_with = "ser_f64")]
    pub im: f64,
    /// Frequency |im| / 2π (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Damping ratio ζ = −re / |λ| (−); negative for growing modes, NaN (null) for λ = 0.
    #[serde(serialize_with = "ser_f64")]
    pub damping_ratio: f64,
}

impl Eigen {
    /// From real part (1/s) and imaginary part (rad/s).
    pub fn new(re: f64, im: f64) -> Eigen {
        let mag = re.hypot(im);
        Eigen {
            re,
            im,
            freq_hz: im.abs() / (2.0 * std::f64::consts::PI),
            damping_ratio: if mag > 0.0 { -re / mag } else { f64::NAN },
        }
    }

    /// Whether this is (the upper member of) an oscillatory pair: im > 0.
    pub fn is_oscillatory(&self) -> bool {
        self.im > 0.0
    }

    /// Whether this eigenvalue can be classified in a set of spectral radius `rho`:
    /// |λ| > tol · ρ ([`unresolved`]).
    pub fn is_resolved_in(&self, rho: f64) -> bool {
        self.re.hypot(self.im) > STABILITY_TOL * rho
    }

    /// Whether this eigenvalue is growth in a set of spectral radius `rho`: re > tol · ρ.
    pub fn is_unstable_in(&self, rho: f64) -> bool {
        self.re > STABILITY_TOL * rho
    }

    /// The class of this eigenvalue in a set of spectral radius `rho` ([`Growth`]).
    pub fn growth_in(&self, rho: f64) -> Growth {
        let tol = STABILITY_TOL * rho;
        if !self.is_resolved_in(rho) {
            Growth::Unresolved
        } else if self.re > tol {
            Growth::Growing
        } else if self.re < -tol {
            Growth::Decaying
        } else {
            Growth::Marginal
        }
    }
}

/// The class of one eigenvalue within its set, under the stability tolerance `tol = STABILITY_TOL
/// · ρ`: the one per-mode decision every table and figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Growth {
    /// Re λ > tol: the mode grows; the set is unstable.
    Growing,
    /// Re λ < −tol: the mode decays.
    Decaying,
    /// |Re λ| ≤ tol: no growth or decay the eigenvalue solver can resolve (an undamped mode;
    /// round-off of ±ε·ρ); not growth, so the set may still be stable.
    Marginal,
    /// |λ| ≤ tol: too small beside the spectral radius to classify ([`unresolved`]).
    Unresolved,
}

impl Growth {
    /// `growing`, `decaying`, `marginal` or `unresolved`.
    pub fn word(self) -> &'static str {
        match self {
            Growth::Growing => "growing",
            Growth::Decaying => "decaying",
            Growth::Marginal => "marginal",
            Growth::Unresolved => "unresolved",
        }
    }
}

/// The class of every eigenvalue of `eigs`, in order, within the set ([`Eigen::growth_in`] its
/// spectral radius).
pub fn classify(eigs: &[Eigen]) -> Vec<Growth> {
    let rho = spectral_radius(eigs);
    eigs.iter().map(|e| e.growth_in(rho)).collect()
}

/// Spectral radius max |λ| (1/s); 0 for an empty set.
pub fn spectral_radius(eigs: &[Eigen]) -> f64 {
    eigs.iter().map(|e| e.re.hypot(e.im)).fold(0.0, f64::max)
}

/// Whether some eigenvalue is growth ([`Eigen::is_unstable_in`] the set's spectral radius).
pub fn is_unstable(eigs: &[Eigen]) -> bool {
    let rho = spectral_radius(eigs);
    eigs.iter().any(|e| e.is_unstable_in(rho))
}

/// The eigenvalues of a set too small beside its spectral radius to be classified:
/// `|λ| ≤ STABILITY_TOL · ρ`. Their real parts lie below the tolerance (and below the accuracy
/// ε·ρ of QR), so a set containing one has no stability verdict: growth and decay cannot be told
/// apart. This happens when the parameters' scales are extreme (a mass of 1e-300 gives
/// ρ = 8e300 1/s beside λ = +265 1/s) or when a mode is frozen (λ = 0). No shipped model has such
/// eigenvalues at sensible parameters (smallest |λ|/ρ ≈ 0.07).
pub fn unresolved(eigs: &[Eigen]) -> Vec<Eigen> {
    let rho = spectral_radius(eigs);
    eigs.iter()
        .filter(|e| !e.is_resolved_in(rho))
        .copied()
        .collect()
}

/// The stability verdict of a set of eigenvalues: the one decision every analysis reports.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    Stable,
    /// Some eigenvalue grows ([`is_unstable`]); certain even beside unresolved ones.
    Unstable,
    /// No eigenvalue is growth, but some cannot be classified ([`unresolved`]): the reason.
    Undetermined(String),
}

impl Verdict {
    /// `Some(true)` stable, `Some(false)` unstable, `None` undetermined (JSON `stable`).
    pub fn stable(&self) -> Option<bool> {
        match self {
            Verdict::Stable => Some(true),
            Verdict::Unstable => Some(false),
            Verdict::Undetermined(_) => None,
        }
    }

    /// The reason of an undetermined verdict (JSON `stability_undetermined`).
    pub fn reason(&self) -> Option<&str> {
        match self {
            Verdict::Undetermined(why) => Some(why),
            _ => None,
        }
    }

    /// `stable`, `unstable` or `undetermined` (CSV `stability`).
    pub fn word(&self) -> &'static str {
        match self {
            Verdict::Stable => "stable",
            Verdict::Unstable => "unstable",
            Verdict::Undetermined(_) => "undetermined",
        }
    }
}

/// The verdict of `eigs`: never "stable" beside eigenvalues it cannot classify. A growing
/// eigenvalue ([`Growth::Growing`]) makes the set unstable whatever else it holds; without one,
/// an unresolved eigenvalue leaves the verdict undetermined, with the reason. Marginal and
/// decaying eigenvalues leave it stable.
pub fn verdict(eigs: &[Eigen]) -> Verdict {
    let classes = classify(eigs);
    if classes.contains(&Growth::Growing) {
        return Verdict::Unstable;
    }
    let small = unresolved(eigs);
    match small.first() {
        None => Verdict::Stable,
        Some(e) => Verdict::Undetermined(format!(
            "{} eigenvalue(s) such as λ = {:.4e} {:+.4e}i 1/s are below the resolution \
             {:.1e}·ρ of the spectral radius ρ = {:.4e} 1/s: growth and decay cannot be told \
             apart (extreme parameter scales?)",
            small.len(),
            e.re,
            e.im,
            STABILITY_TOL,
            spectral_radius(eigs)
        )),
    }
}

/// Index of the least stable eigenvalue (largest real part; among equal real parts the one
/// with im ≥ 0). `None` for an empty or all-NaN set.
pub fn least_stable(eigs: &[Eigen]) -> Option<usize> {
    eigs.iter()
        .enumerate()
        .filter(|(_, e)| e.re.is_finite())
        .max_by(|a, b| {
            a.1.re
                .total_cmp(&b.1.re)
                .then((a.1.im >= 0.0).cmp(&(b.1.im >= 0.0)))
        })
        .map(|(i, _)| i)
}

/// The eigenvalues with im ≥ 0 (one per conjugate pair), least stable first.
pub fn pairs_once(vals: &[C64]) -> Vec<Eigen> {
    let mut v: Vec<Eigen> = vals
        .iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| Eigen::new(z.re, z.im))
        .collect();
    v.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_derived_quantities() {
        let e = Eigen::new(-3.0, 4.0);
        assert!((e.freq_hz - 4.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-15);
        assert!((e.damping_ratio - 0.6).abs() < 1e-15);
        assert!(Eigen::new(0.0, 0.0).damping_ratio.is_nan());
        let j = serde_json::to_value(Eigen::new(0.0, 0.0)).unwrap();
        assert!(j["damping_ratio"].is_null());
        assert_eq!(j["re"], 0.0);
    }

    #[test]
    fn eigenvalues_below_the_resolution_are_unresolved() {
        // Regression: m_s = 1e-300 gave ρ = 8e300 and a "stable" verdict beside λ = +264.8 1/s
        let eigs = [
            Eigen::new(264.8, 0.0),
            Eigen::new(-57.0, 529.0),
            Eigen::new(-8e300, 0.0),
        ];
        assert!(!is_unstable(&eigs), "the tolerance hides the growth");
        // beside ρ = 8e300 neither 264.8 nor -57 ± 529i can be classified
        assert_eq!(unresolved(&eigs), [eigs[0], eigs[1]]);
        assert!(unresolved(&[Eigen::new(-57.0, 529.0), Eigen::new(-1.5e5, 0.0)]).is_empty());
        assert_eq!(
            unresolved(&[Eigen::new(0.0, 0.0), Eigen::new(-1.0, 1.0)]).len(),
            1
        );
    }

    #[test]
    fn the_verdict_is_never_stable_beside_unresolved_eigenvalues() {
        let hidden = [Eigen::new(264.8, 0.0), Eigen::new(-8e300, 0.0)];
        let v = verdict(&hidden);
        assert_eq!((v.stable(), v.word()), (None, "undetermined"));
        assert!(v
            .reason()
            .unwrap()
            .contains("1 eigenvalue(s) such as λ = 2.6480e2"));
        // a growing resolved eigenvalue decides, whatever else the set holds
        let grows = [Eigen::new(5.0, 100.0), Eigen::new(0.0, 0.0)];
        assert_eq!(verdict(&grows), Verdict::Unstable);
        assert_eq!(verdict(&[Eigen::new(-1.0, 10.0)]).stable(), Some(true));
    }

    /// Every eigenvalue has one class, consistent with the verdict of its set: an undamped mode
    /// whose real part is round-off (±3e-16 beside ρ ≈ 1e3) is marginal, not growing or decaying.
    #[test]
    fn each_eigenvalue_is_classified_under_the_tolerance() {
        let rho = 1e3;
        let set = [
            Eigen::new(3e-16, rho),
            Eigen::new(-3e-16, 500.0),
            Eigen::new(2e-6 * rho, 10.0),
            Eigen::new(-2e-6 * rho, 10.0),
            Eigen::new(0.0, 0.0),
        ];
        assert_eq!(
            classify(&set),
            [
                Growth::Marginal,
                Growth::Marginal,
                Growth::Growing,
                Growth::Decaying,
                Growth::Unresolved
            ]
        );
        // the boundary: exactly tol·ρ is marginal (growth is strictly above, as is_unstable_in)
        let tol = STABILITY_TOL * rho;
        assert_eq!(Eigen::new(tol, rho).growth_in(rho), Growth::Marginal);
        assert_eq!(Eigen::new(-tol, rho).growth_in(rho), Growth::Marginal);
        // an undamped set is stable, not undetermined and not unstable
        let undamped = [Eigen::new(3e-16, rho), Eigen::new(-2e-16, 400.0)];
        assert_eq!(verdict(&undamped), Verdict::Stable);
        assert_eq!(
            serde_json::to_value(Growth::Marginal).unwrap(),
            serde_json::json!("marginal")
        );
        // the classes agree with the verdict on every set of the other tests
        for eigs in [
            &set[..],
            &undamped[..],
            &[Eigen::new(264.8, 0.0), Eigen::new(-8e300, 0.0)][..],
            &[Eigen::new(-1.0, 10.0)][..],
        ] {
            let c = classify(eigs);
            let v = verdict(eigs);
            assert_eq!(c.contains(&Growth::Growing), v == Verdict::Unstable);
            assert_eq!(
                v.stable() == Some(true),
                !c.iter()
                    .any(|g| matches!(g, Growth::Growing | Growth::Unresolved))
            );
        }
    }

    #[test]
    fn stability_uses_the_relative_tolerance() {
        let big = Eigen::new(-10.0, 1e6);
        assert!(!is_unstable(&[big, Eigen::new(1e-7, 100.0)]));
        assert!(is_unstable(&[big, Eigen::new(1e-2, 100.0)]));
        // A zero real part that QR returns as 1e-12·ρ is not growth; 2e-6·ρ is.
        let rho = 1e4;
        assert!(!Eigen::new(1e-12 * rho, rho).is_unstable_in(rho));
        assert!(Eigen::new(2e-6 * rho, 10.0).is_unstable_in(rho));
        assert_eq!(
            least_stable(&[
                Eigen::new(-1.0, 5.0),
                Eigen::new(2.0, -7.0),
                Eigen::new(2.0, 7.0)
            ]),
            Some(2)
        );
        assert_eq!(least_stable(&[]), None);
        let v = pairs_once(&[
            C64::new(-1.0, 3.0),
            C64::new(-1.0, -3.0),
            C64::new(5.0, 0.0),
            C64::new(-7.0, 0.0),
        ]);
        assert_eq!(
            v.iter().map(|e| (e.re, e.im)).collect::<Vec<_>>(),
            [(5.0, 0.0), (-1.0, 3.0), (-7.0, 0.0)]
        );
    }
}
