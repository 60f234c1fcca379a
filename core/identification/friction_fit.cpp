#include "identification/friction_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "identification/student_t.h"

namespace ps {

namespace {

// The fit works on q = [k_g, F_c, F_s − F_c, F_v, v_s, δ]: plain box bounds then keep F_s ≥ F_c.
enum Index { kGravity, kCoulomb, kStribeckRise, kViscous, kStribeckVelocity, kExponent };
using Vector = FrictionVector;
using Matrix = Eigen::Matrix<double, kFrictionParameterCount, kFrictionParameterCount>;
using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, kFrictionParameterCount>;

struct Bounds {
  Vector lo, hi;
  [[nodiscard]] Vector clamp(const Vector& q) const { return q.cwiseMax(lo).cwiseMin(hi); }
};

double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

FrictionModel fromInternal(const Vector& q) {
  return {q[kGravity], q[kCoulomb],          q[kCoulomb] + q[kStribeckRise],
          q[kViscous], q[kStribeckVelocity], q[kExponent]};
}

// Residuals (model − measured) and, when J is given, their Jacobian with respect to q.
double evaluate(const Vector& q, std::span<const FrictionObservation> obs, Eigen::VectorXd& r,
                Jacobian* J) {
  const auto n = static_cast<Eigen::Index>(obs.size());
  r.resize(n);
  if (J) J->resize(n, kFrictionParameterCount);
  for (Eigen::Index i = 0; i < n; ++i) {
    const FrictionObservation& o = obs[static_cast<std::size_t>(i)];
    const double s = sign(o.omegaDegS);
    const double x = std::abs(o.omegaDegS) / q[kStribeckVelocity];
    const double y = std::pow(x, q[kExponent]);
    const double e = std::exp(-y);
    r[i] = q[kGravity] * o.cosTheta + s * (q[kCoulomb] + q[kStribeckRise] * e) +
           q[kViscous] * o.omegaDegS - o.currentA;
    if (!J) continue;
    const double rise = s * q[kStribeckRise] * e;
    J->row(i) << o.cosTheta, s, s * e, o.omegaDegS, rise * q[kExponent] * y / q[kStribeckVelocity],
        x > 0 ? -rise * y * std::log(x) : 0.0;
  }
  return r.squaredNorm();
}

std::string dataProblem(std::span<const FrictionObservation> obs, const FrictionFitOptions& opt) {
  std::ostringstream why;
  if (static_cast<int>(obs.size()) < opt.minObservations) {
    why << "too few points: " << obs.size() << " (at least " << opt.minObservations
        << " are needed for 6 parameters and their confidence intervals)";
    return why.str();
  }
  int forward = 0, backward = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const FrictionObservation& o = obs[i];
    if (!std::isfinite(o.cosTheta) || !std::isfinite(o.omegaDegS) || !std::isfinite(o.currentA)) {
      why << "point " << i + 1 << " is not a finite number (NaN or infinity)";
      return why.str();
    }
    if (o.saturated || std::abs(o.currentA) >= opt.currentLimitA) {
      why << "point " << i + 1 << " (omega " << o.omegaDegS
          << " deg/s) saturated the current at the " << opt.currentLimitA
          << " A limit: its mean current is not the friction";
      return why.str();
    }
    if (o.omegaDegS == 0.0) {
      why << "point " << i + 1 << " has zero velocity: a shaft at rest shows no friction level";
      return why.str();
    }
    (o.omegaDegS > 0 ? forward : backward) += 1;
  }
  if (forward < opt.minPerDirection || backward < opt.minPerDirection) {
    why << "one direction only (" << forward << " forward, " << backward
        << " backward points; at least " << opt.minPerDirection
        << " of each): gravity k_g cannot be told from friction";
    return why.str();
  }
  return {};
}

// Variable projection for the start: for each (v_s, δ) on a grid the model is linear in
// [k_g, F_c, F_s − F_c, F_v]; the best feasible grid point starts the iteration.
Vector initialGuess(std::span<const FrictionObservation> obs, const Bounds& bounds) {
  double minSpeed = INFINITY, maxSpeed = 0.0;
  for (const auto& o : obs) {
    minSpeed = std::min(minSpeed, std::abs(o.omegaDegS));
    maxSpeed = std::max(maxSpeed, std::abs(o.omegaDegS));
  }
  const auto n = static_cast<Eigen::Index>(obs.size());
  Eigen::MatrixXd A(n, 4);
  Eigen::VectorXd b(n);
  Vector best = bounds.clamp(Vector::Ones());
  double bestCost = INFINITY;
  constexpr int kVelocitySteps = 24;
  for (int k = 0; k < kVelocitySteps; ++k) {
    const double vs =
        minSpeed * std::pow(maxSpeed / minSpeed, static_cast<double>(k) / (kVelocitySteps - 1));
    for (double delta : {0.7, 1.0, 1.5, 2.0, 3.0, 4.5, 7.0}) {
      for (Eigen::Index i = 0; i < n; ++i) {
        const FrictionObservation& o = obs[static_cast<std::size_t>(i)];
        const double s = sign(o.omegaDegS);
        A.row(i) << o.cosTheta, s, s * std::exp(-std::pow(std::abs(o.omegaDegS) / vs, delta)),
            o.omegaDegS;
        b[i] = o.currentA;
      }
      const Eigen::Vector4d x = A.colPivHouseholderQr().solve(b);
      Vector q;
      q << x[0], x[1], x[2], x[3], vs, delta;
      q = bounds.clamp(q);
      Eigen::VectorXd r;
      if (const double cost = evaluate(q, obs, r, nullptr); cost < bestCost) {
        bestCost = cost;
        best = q;
      }
    }
  }
  return best;
}

struct LmOutcome {
  Vector q;
  Jacobian J;
  Eigen::VectorXd r;
  double cost = 0.0;
  int iterations = 0;
};

// Levenberg–Marquardt with Marquardt's diagonal scaling; steps are projected onto the bounds.
LmOutcome levenbergMarquardt(std::span<const FrictionObservation> obs, Vector q,
                             const Bounds& bounds, int maxIterations) {
  LmOutcome out;
  out.q = q;
  out.cost = evaluate(q, obs, out.r, &out.J);
  double lambda = 1e-3;
  for (out.iterations = 0; out.iterations < maxIterations; ++out.iterations) {
    const Matrix A = out.J.transpose() * out.J;
    const Vector g = out.J.transpose() * out.r;
    const Vector scale = A.diagonal().cwiseMax(1e-12 * (A.diagonal().maxCoeff() + 1e-300));
    bool improved = false;
    while (lambda < 1e16) {
      Matrix damped = A;
      damped.diagonal() += lambda * scale;
      const Vector step = -damped.ldlt().solve(g);
      const Vector trial = bounds.clamp(out.q + step);
      Eigen::VectorXd r;
      Jacobian J;
      const double cost = evaluate(trial, obs, r, &J);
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

// The smallest direction of the column-scaled JᵀJ, or an empty string when well conditioned.
std::string singularity(const Jacobian& J) {
  const Vector norms = J.colwise().norm().transpose();
  std::ostringstream why;
  for (int c = 0; c < kFrictionParameterCount; ++c)
    if (!(norms[c] > 0)) {
      why << "the data carry no information on " << kFrictionParameterNames[c];
      return why.str();
    }
  const Matrix A =
      (J * norms.cwiseInverse().asDiagonal()).transpose() * (J * norms.cwiseInverse().asDiagonal());
  Eigen::SelfAdjointEigenSolver<Matrix> eig(A);
  const double smallest = eig.eigenvalues()[0], largest = eig.eigenvalues().maxCoeff();
  if (smallest > 1e-10 * largest) return {};
  why << "singular normal equations (J^T J condition " << largest / std::max(smallest, 1e-300)
      << "): the data cannot separate";
  bool stribeck = false;
  const Vector direction = eig.eigenvectors().col(0).cwiseAbs();
  const char* sep = " ";
  for (int c = 0; c < kFrictionParameterCount; ++c)
    if (direction[c] > 0.3) {
      // The internal rise F_s − F_c is reported as F_s.
      why << sep << kFrictionParameterNames[c];
      sep = ", ";
      stribeck = stribeck || c == kStribeckRise || c == kStribeckVelocity || c == kExponent;
    }
  if (stribeck) why << " (the Stribeck region is not resolved: sample points below and around v_s)";
  return why.str();
}

std::string coverageProblem(std::span<const FrictionObservation> obs, const Vector& q,
                            const Bounds& bounds, const FrictionFitOptions& opt) {
  std::ostringstream why;
  const double vs = q[kStribeckVelocity];
  int below = 0, above = 0;
  for (const auto& o : obs) (std::abs(o.omegaDegS) < vs ? below : above) += 1;
  if (below < opt.minBelowStribeck) {
    why << "only " << below << " points below the fitted v_s = " << vs << " deg/s (at least "
        << opt.minBelowStribeck
        << "): the Stribeck region is not sampled, so F_s, v_s and delta are not determined";
    return why.str();
  }
  if (above < opt.minBelowStribeck) {
    why << "only " << above << " points above the fitted v_s = " << vs
        << " deg/s: F_c and F_v are not determined";
    return why.str();
  }
  for (int c : {kStribeckVelocity, kExponent})
    if (q[c] <= bounds.lo[c] * (1 + 1e-9) || q[c] >= bounds.hi[c] * (1 - 1e-9)) {
      why << kFrictionParameterNames[c] << " ran to its bound (" << q[c]
          << "): the data do not resolve the Stribeck transition";
      return why.str();
    }
  return {};
}

// The Stribeck shape exists only if the rise F_s − F_c stands out of its own uncertainty; v_s
// and δ must then have intervals that stay positive.
std::string significanceProblem(const Vector& q, const Matrix& covQ, const FrictionFitResult& r) {
  std::ostringstream why;
  const double rise = q[kStribeckRise];
  const double riseHalfWidth =
      r.tQuantile * std::sqrt(std::max(0.0, covQ(kStribeckRise, kStribeckRise)));
  if (rise <= riseHalfWidth) {
    why << "no Stribeck rise in the data: F_s - F_c = " << rise << " A (+/- " << riseHalfWidth
        << "), so v_s and delta are not determined";
    return why.str();
  }
  for (int c : {kStribeckVelocity, kExponent}) {
    const FittedParameter& p = r.parameters[static_cast<std::size_t>(c)];
    if (p.ciLow <= 0) {
      why << kFrictionParameterNames[c] << " is not determined: its 95 % interval [" << p.ciLow
          << ", " << p.ciHigh << "] reaches 0; sample more points below and around v_s";
      return why.str();
    }
  }
  return {};
}

}  // namespace

FrictionVector FrictionModel::toVector() const {
  FrictionVector v;
  v << gravityA, coulombA, staticA, viscousAPerDegS, stribeckVelocityDegS, stribeckExponent;
  return v;
}

FrictionModel FrictionModel::fromVector(const FrictionVector& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

double FrictionModel::frictionA(double omegaDegS) const {
  const double e =
      std::exp(-std::pow(std::abs(omegaDegS) / stribeckVelocityDegS, stribeckExponent));
  return sign(omegaDegS) * (coulombA + (staticA - coulombA) * e) + viscousAPerDegS * omegaDegS;
}

double FrictionModel::currentA(double cosTheta, double omegaDegS) const {
  return gravityA * cosTheta + frictionA(omegaDegS);
}

FrictionModel paperFrictionModel() { return {0.4186, 0.2709, 0.3222, 0.0702, 0.1112, 3.1972}; }

FrictionFitResult fitFriction(std::span<const FrictionObservation> observations,
                              const FrictionFitOptions& options) {
  FrictionFitResult result;
  result.observations = static_cast<int>(observations.size());
  if (std::string why = dataProblem(observations, options); !why.empty()) {
    result.error = why;
    return result;
  }
  double maxSpeed = 0.0, minSpeed = INFINITY;
  for (const auto& o : observations) {
    maxSpeed = std::max(maxSpeed, std::abs(o.omegaDegS));
    minSpeed = std::min(minSpeed, std::abs(o.omegaDegS));
  }
  const double limit = options.currentLimitA;
  Bounds bounds;
  bounds.lo << -limit, 0.0, 0.0, 0.0, 0.05 * minSpeed, 0.25;
  bounds.hi << limit, limit, limit, 10.0 * limit / maxSpeed, 20.0 * maxSpeed, 25.0;

  LmOutcome lm = levenbergMarquardt(observations, initialGuess(observations, bounds), bounds,
                                    options.maxIterations);
  result.iterations = lm.iterations;
  result.model = fromInternal(lm.q);
  result.degreesOfFreedom = result.observations - kFrictionParameterCount;
  result.residualRmsA = std::sqrt(lm.cost / result.observations);
  if (std::string why = coverageProblem(observations, lm.q, bounds, options); !why.empty()) {
    result.error = why;
    return result;
  }
  if (const double rise = lm.q[kStribeckRise]; rise < 1e-3 * (lm.q[kCoulomb] + rise)) {
    std::ostringstream why;
    why << "no Stribeck rise in the data: F_s - F_c = " << rise
        << " A, so v_s and delta are not determined";
    result.error = why.str();
    return result;
  }
  if (std::string why = singularity(lm.J); !why.empty()) {
    result.error = why;
    return result;
  }

  // Covariance in q, then through F_s = F_c + (F_s − F_c) to the reported parameters.
  const double s2 = lm.cost / result.degreesOfFreedom;
  const Matrix covQ = s2 * (lm.J.transpose() * lm.J).inverse();
  Matrix T = Matrix::Identity();
  T(kStribeckRise, kCoulomb) = 1.0;
  result.covariance = T * covQ * T.transpose();
  result.tQuantile = studentTQuantile(0.5 + 0.5 * options.confidence, result.degreesOfFreedom);
  const Vector p = result.model.toVector();
  for (int c = 0; c < kFrictionParameterCount; ++c) {
    FittedParameter& fp = result.parameters[static_cast<std::size_t>(c)];
    fp.value = p[c];
    fp.standardError = std::sqrt(std::max(0.0, result.covariance(c, c)));
    fp.ciLow = p[c] - result.tQuantile * fp.standardError;
    fp.ciHigh = p[c] + result.tQuantile * fp.standardError;
  }
  if (!result.covariance.allFinite()) {
    result.error = "the covariance of the fit is not finite";
    return result;
  }
  if (std::string why = significanceProblem(lm.q, covQ, result); !why.empty()) {
    result.error = why;
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace ps
