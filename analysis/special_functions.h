#pragma once
// Special functions the maximum-likelihood fits need: digamma ψ(x) = d ln Γ(x)/dx and trigamma
// ψ'(x), by the recurrence ψ(x) = ψ(x + 1) − 1/x up to x ≥ 8 and the asymptotic series there
// (Abramowitz & Stegun 6.3.18, 6.4.12).

namespace airgrain::analysis {

double digamma(double x);
double trigamma(double x);

} // namespace airgrain::analysis
