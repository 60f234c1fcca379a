#pragma once
// Student's t distribution, for the confidence intervals of a least-squares fit.

namespace ps {

// P(T ≤ t) for ν degrees of freedom (ν ≥ 1).
[[nodiscard]] double studentTCdf(double t, int dof);
// The t with P(T ≤ t) = probability, 0 < probability < 1 (e.g. 0.975 for a two-sided 95 %
// interval); ν ≥ 1.
[[nodiscard]] double studentTQuantile(double probability, int dof);

}  // namespace ps
