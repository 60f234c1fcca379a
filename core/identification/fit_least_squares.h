#pragma once
// The least-squares machinery of the friction fit (friction_fit.h): its internal parameters,
// residuals and their Jacobian, generalized-least-squares weights, and a bounded
// Levenberg–Marquardt that also serves the profile intervals (profile_interval.h).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

#include "identification/friction_fit.h"

namespace ps::fit {

// The fit works on q = [k_g, F_c, F_s − F_c, F_v, v_s, δ]: plain box bounds then keep F_s ≥ F_c.
enum Index { kGravity, kCoulomb, kStribeckRise, kViscous, kStribeckVelocity, kExponent };
using Vector = FrictionVector;
using Matrix = Eigen::Matrix<double, kFrictionParameterCount, kFrictionParameterCount>;
using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, kFrictionParameterCount>;

struct Bounds {
  Vector lo, hi;
  [[nodiscard]] Vector clamp(const Vector& q) const { return q.cwiseMax(lo).cwiseMin(hi); }
};

inline double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

inline FrictionModel fromInternal(const Vector& q) {
  return {q[kGravity], q[kCoulomb],          q[kCoulomb] + q[kStribeckRise],
          q[kViscous], q[kStribeckVelocity], q[kExponent]};
}

// The error model's weights: V = C·Cᵀ (Cholesky), residuals and Jacobian premultiplied by C⁻¹
// (generalized least squares). Empty: V = I, ordinary least squares.
struct Whitening {
  Eigen::MatrixXd lower;
  [[nodiscard]] bool active() const { return lower.size() > 0; }
  void apply(Eigen::VectorXd& r, Jacobian* J) const {
    if (!active()) return;
    const auto L = lower.triangularView<Eigen::Lower>();
    L.solveInPlace(r);
    if (J) L.solveInPlace(*J);
  }
};

// Residuals (model − measured) and, when J is given, their Jacobian with respect to q; both
// whitened when w is given. Returns the (whitened) sum of squares.
double evaluate(const Vector& q, std::span<const FrictionObservation> obs, Eigen::VectorXd& r,
                Jacobian* J, const Whitening* w = nullptr);

template <int D>
struct LmOutcome {
  Eigen::Matrix<double, D, 1> q;
  Eigen::Matrix<double, Eigen::Dynamic, D> J;
  Eigen::VectorXd r;
  double cost = 0.0;
  int iterations = 0;
};

// Levenberg–Marquardt with Marquardt's diagonal scaling; steps are projected by clamp.
// evaluate(q, r, J) returns the sum of squares of the residuals r and fills their Jacobian J.
template <int D, class Evaluate, class Clamp>
LmOutcome<D> levenbergMarquardt(const Evaluate& evaluate, const Clamp& clamp,
                                Eigen::Matrix<double, D, 1> q, int maxIterations) {
  using VectorD = Eigen::Matrix<double, D, 1>;
  using MatrixD = Eigen::Matrix<double, D, D>;
  LmOutcome<D> out;
  out.q = q;
  out.cost = evaluate(q, out.r, out.J);
  double lambda = 1e-3;
  for (out.iterations = 0; out.iterations < maxIterations; ++out.iterations) {
    const MatrixD A = out.J.transpose() * out.J;
    const VectorD g = out.J.transpose() * out.r;
    const VectorD scale = A.diagonal().cwiseMax(1e-12 * (A.diagonal().maxCoeff() + 1e-300));
    bool improved = false;
    while (lambda < 1e16) {
      MatrixD damped = A;
      damped.diagonal() += lambda * scale;
      const VectorD step = -damped.ldlt().solve(g);
      const VectorD trial = clamp(VectorD(out.q + step));
      Eigen::VectorXd r;
      Eigen::Matrix<double, Eigen::Dynamic, D> J;
      const double cost = evaluate(trial, r, J);
      if (std::isfinite(cost) && cost <= out.cost) {
        const double moved =
            ((trial - out.q).cwiseAbs().array() / (out.q.cwiseAbs().array() + 1e-9)).maxCoeff();
        const double gain = out.cost - cost;
        out.q = trial;
        out.r = std::move(r);
        out.J = std::move(J);
        out.cost = cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = true;
        if (moved < 1e-12 || gain <= 1e-16 * (cost + 1e-300)) return out;
        break;
      }
      lambda *= 4.0;
    }
    if (!improved) return out;  // no descent left at any damping: a minimum
  }
  return out;
}

// The fit of all six parameters within the bounds; r and J of the outcome are whitened.
inline LmOutcome<kFrictionParameterCount> fitParameters(std::span<const FrictionObservation> obs,
                                                        const Vector& q, const Bounds& bounds,
                                                        int maxIterations, const Whitening& w) {
  return levenbergMarquardt<kFrictionParameterCount>(
      [&](const Vector& p, Eigen::VectorXd& r, Jacobian& J) { return evaluate(p, obs, r, &J, &w); },
      [&](const Vector& p) { return bounds.clamp(p); }, q, maxIterations);
}

}  // namespace ps::fit
