//! Build-time symbolic algebra: multivariate polynomials with exact rational coefficients over
//! symbolic parameter expressions ([`poly`]), and the closed-form annulus integrals of the contact
//! stress (paper Eqs. 7, 9, 10 → 11–13 for any degree, [`annulus`]), the expansion of a
//! stress expression into such a polynomial ([`stress`]), and the stress in powers of
//! y = r sinθ for the compression-only contact ([`cut`]), and the integrals over a pad sector,
//! along a line and at a point ([`shapes`]).

pub mod annulus;
pub mod cut;
pub mod poly;
pub mod shapes;
pub mod stress;
