#include "identification/student_t.h"

#include <cmath>

namespace ps {

namespace {

// The continued fraction of the regularized incomplete beta function I_x(a, b), evaluated by
// the modified Lentz method; converges fast for x < (a + 1)/(a + b + 2).
double betaContinuedFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  d = 1.0 / (std::abs(d) < kTiny ? kTiny : d);
  double f = d;
  for (int m = 1; m <= 500; ++m) {
    const double md = m;
    for (int half = 0; half < 2; ++half) {
      const double numerator =
          half == 0 ? md * (b - md) * x / ((a + 2 * md - 1) * (a + 2 * md))
                    : -(a + md) * (a + b + md) * x / ((a + 2 * md) * (a + 2 * md + 1));
      d = 1.0 + numerator * d;
      d = 1.0 / (std::abs(d) < kTiny ? kTiny : d);
      c = 1.0 + numerator / c;
      if (std::abs(c) < kTiny) c = kTiny;
      f *= c * d;
      if (half == 1 && std::abs(c * d - 1.0) < 1e-15) return f;
    }
  }
  return f;
}

double regularizedBeta(double x, double a, double b) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double logFront =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(logFront) * betaContinuedFraction(x, a, b) / a;
  return 1.0 - std::exp(logFront) * betaContinuedFraction(1.0 - x, b, a) / b;
}

}  // namespace

double studentTCdf(double t, int dof) {
  const double nu = dof;
  const double tail = 0.5 * regularizedBeta(nu / (nu + t * t), 0.5 * nu, 0.5);
  return t >= 0 ? 1.0 - tail : tail;
}

double studentTQuantile(double probability, int dof) {
  if (probability == 0.5) return 0.0;
  // Bisection on the CDF: monotone, and 200 halvings of a wide bracket reach full precision.
  double lo = -1e8, hi = 1e8;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * (1.0 + std::abs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (studentTCdf(mid, dof) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace ps
