#include "identification/friction_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "identification/drift_error_model.h"
#include "identification/student_t.h"

namespace ps {

namespace {

using namespace fit;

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

  auto lm = fitParameters(observations, initialGuess(observations, bounds), bounds,
                          options.maxIterations, Whitening{});
  result.iterations = lm.iterations;
  // The drift error model: REML for (τ, η, ρ) from the parts at the current fit, then the GLS
  // fit of the windows with the covariance it implies; again, as the levels L_i and the residuals
  // move with the fit, until the fit stands still (at most 3 rounds).
  const ErrorParts parts =
      options.errorModel == FitErrorModel::kDrift ? errorParts(observations) : ErrorParts{};
  Whitening whitening;
  if (parts.parts.size() > kFrictionParameterCount + 1) {
    constexpr int kRounds = 3;
    for (int round = 0; round < kRounds; ++round) {
      const DriftWeights weights = estimateDriftWeights(observations, parts, lm.q);
      const Eigen::LLT<Eigen::MatrixXd> llt(weights.covariance);
      if (llt.info() != Eigen::Success) break;  // keep the last weights (or none)
      whitening = Whitening{llt.matrixL()};
      const Vector before = lm.q;
      lm = fitParameters(observations, lm.q, bounds, options.maxIterations, whitening);
      result.iterations += lm.iterations;
      // σ² (below) is an average window's error variance: split it into its parts.
      const double s2 = lm.cost / (result.observations - kFrictionParameterCount);
      result.drift = {true, std::sqrt(weights.share * s2 / weights.kernelMean), weights.tauS,
                      std::sqrt((1.0 - weights.share) * s2)};
      if (((lm.q - before).cwiseAbs().array() / (before.cwiseAbs().array() + 1e-9)).maxCoeff() <
          1e-6)
        break;
    }
  }
  result.model = fromInternal(lm.q);
  result.degreesOfFreedom = result.observations - kFrictionParameterCount;
  {
    Eigen::VectorXd residuals;
    result.residualRmsA =
        std::sqrt(evaluate(lm.q, observations, residuals, nullptr) / result.observations);
  }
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

  // Covariance in q, s²·(JᵀV⁻¹J)⁻¹ (lm.J is whitened; V = I under independent errors), then
  // through F_s = F_c + (F_s − F_c) to the reported parameters.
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
