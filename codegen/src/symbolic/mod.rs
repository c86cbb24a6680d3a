//! Build-time symbolic algebra: multivariate polynomials with exact rational coefficients over
//! symbolic parameter expressions ([`poly`]), and the closed-form annulus integrals of the contact
//! stress (paper Eqs. 7, 9, 10 → 11–13 for any degree, [`annulus`]), and the expansion of a
//! stress expression into such a polynomial ([`stress`]).

pub mod annulus;
pub mod poly;
pub mod stress;
