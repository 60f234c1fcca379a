#include "identification/drift_error_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <tuple>

namespace ps::fit {

namespace {

// One measured mean current as the error model sees it: a window or a part of one.
struct ErrorItem {
  double startS = 0.0;
  double endS = 0.0;
  bool forward = true;
  double levelA = 0.0;    // L = F_c + (F_s − F_c)·exp(−(|ω|/v_s)^δ): what the drift scales
  std::size_t point = 0;  // the observation whose window holds it
  [[nodiscard]] double lengthS() const { return endS - startS; }
};

constexpr double kTauMinS = 1.0, kTauMaxS = 3000.0;  // the search range of τ
constexpr double kShareMax = 0.999;                  // of η
constexpr double kWithinRange = 1e3;                 // the within weight ρ in 1/this … this

double frictionLevel(const Vector& q, double omegaDegS) {
  return q[kCoulomb] +
         q[kStribeckRise] *
             std::exp(-std::pow(std::abs(omegaDegS) / q[kStribeckVelocity], q[kExponent]));
}

// H(x) = ∫₀ˣ∫₀ʸ exp(−|z|/τ) dz dy = τ|x| − τ²(1 − exp(−|x|/τ)): the double integral of the
// exponential covariance over two intervals is a sum of four of them.
double exponentialH(double x, double tau) {
  const double a = std::abs(x);
  return tau * a + tau * tau * std::expm1(-a / tau);
}

// Covariance of the means over two intervals of a unit-variance process with correlation
// exp(−|Δt|/τ): (H(e₁ − s₂) − H(s₁ − s₂) − H(e₁ − e₂) + H(s₁ − e₂)) / (T₁·T₂), for any two
// intervals (disjoint, adjacent or overlapping).
double intervalMeanCovariance(const ErrorItem& a, const ErrorItem& b, double tau) {
  const double integral = exponentialH(a.endS - b.startS, tau) -
                          exponentialH(a.startS - b.startS, tau) -
                          exponentialH(a.endS - b.endS, tau) + exponentialH(a.startS - b.endS, tau);
  return integral / (a.lengthS() * b.lengthS());
}

// The drift part for a unit relative drift: K_ij = L_i·L_j·cov(d̄_i, d̄_j), zero across directions
// (one drift process per direction).
Eigen::MatrixXd driftKernel(std::span<const ErrorItem> items, double tau) {
  const auto n = static_cast<Eigen::Index>(items.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) {
      const ErrorItem& a = items[static_cast<std::size_t>(i)];
      const ErrorItem& b = items[static_cast<std::size_t>(j)];
      if (a.forward != b.forward) continue;
      K(i, j) = K(j, i) = a.levelA * b.levelA * intervalMeanCovariance(a, b, tau);
    }
  return K;
}

// The point part: one error per point, shared by the parts of its window, independent between
// points (noise and whatever (21) does not describe there).
Eigen::MatrixXd pointKernel(std::span<const ErrorItem> items) {
  const auto n = static_cast<Eigen::Index>(items.size());
  Eigen::MatrixXd B(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      B(i, j) = items[static_cast<std::size_t>(i)].point == items[static_cast<std::size_t>(j)].point
                    ? 1.0
                    : 0.0;
  return B;
}

// The within-window part: the noise of each part's mean about its window's mean. A mean current
// over [s, e] holds the inertia term m·(ω(e) − ω(s))/(e − s); with independent velocity
// fluctuations at distinct instants its covariance is G = ([e=e'] − [e=s'] − [s=e'] +
// [s=s'])/(T·T') (2/T² on the diagonal, −1/(T·T') between adjacent parts). The kernel is M·G·Mᵀ, M
// taking out each window's time-weighted mean, (M·y)_b = y_b − Σ_{b' in b's window} (T_b'/W)·y_b':
// it does not reach the window means, which carry their noise in the point part.
Eigen::MatrixXd withinKernel(std::span<const ErrorItem> items) {
  const auto n = static_cast<Eigen::Index>(items.size());
  auto item = [&](Eigen::Index i) -> const ErrorItem& {
    return items[static_cast<std::size_t>(i)];
  };
  auto same = [](double x, double y) { return std::abs(x - y) < 1e-6 ? 1.0 : 0.0; };
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n), M = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double windowS = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
      if (item(j).point == item(i).point) windowS += item(j).lengthS();
    for (Eigen::Index j = 0; j < n; ++j) {
      if (item(j).point != item(i).point) continue;
      M(i, j) -= item(j).lengthS() / windowS;
      const double ends = same(item(i).endS, item(j).endS) - same(item(i).endS, item(j).startS) -
                          same(item(i).startS, item(j).endS) + same(item(i).startS, item(j).startS);
      G(i, j) = ends / (item(i).lengthS() * item(j).lengthS());
    }
  }
  return M * G * M.transpose();
}

// The error model's parameters, the overall scale σ² left to the residuals: the drift's
// correlation time τ, its share η of an average window's error variance, the within-window
// noise's weight ρ.
struct DriftChoice {
  double tauS = 30.0;
  double share = 0.0;      // η; the point part has 1 − η
  double logWithin = 0.0;  // log ρ
  double deviance = INFINITY;
};

// At the windows V/σ² = η·K(τ)/k̄ + (1 − η)·I, k̄ the mean diagonal of K over the windows.
struct WindowErrorModel {
  std::vector<ErrorItem> windows;
  [[nodiscard]] double kernelMean(double tau) const {
    return driftKernel(windows, tau).diagonal().mean();
  }
  [[nodiscard]] Eigen::MatrixXd covariance(const DriftChoice& c) const {
    const auto n = static_cast<Eigen::Index>(windows.size());
    Eigen::MatrixXd V = (1.0 - c.share) * Eigen::MatrixXd::Identity(n, n);
    if (c.share > 0.0) V += c.share / kernelMean(c.tauS) * driftKernel(windows, c.tauS);
    return V;
  }
};

// The parts, grouped by direction (V is block diagonal: no kernel links the two), with their
// residuals and Jacobian, for the REML of (τ, η, ρ). At the parts
//   V/σ² = η·K(τ)/k̄ + (1 − η)·B + ρ·M·G·Mᵀ/w̄,  w̄ the mean diagonal of M·G·Mᵀ,
// which averages over each window to the window model above.
class PartsLikelihood {
 public:
  PartsLikelihood(const WindowErrorModel& windows, std::span<const ErrorItem> parts,
                  const Eigen::VectorXd& r, const Jacobian& J)
      : m_windows(windows) {
    // Column scaling adds a constant to log|JᵀV⁻¹J| and keeps the QR well conditioned.
    const Vector norms = J.colwise().norm().transpose().cwiseMax(1e-300);
    Eigen::Index row = 0;
    m_r.resize(r.size());
    m_J.resize(J.rows(), J.cols());
    for (bool forward : {true, false}) {
      Group g;
      for (std::size_t i = 0; i < parts.size(); ++i)
        if (parts[i].forward == forward) {
          g.items.push_back(parts[i]);
          m_r[row] = r[static_cast<Eigen::Index>(i)];
          m_J.row(row) = J.row(static_cast<Eigen::Index>(i)).cwiseQuotient(norms.transpose());
          ++row;
        }
      if (g.items.empty()) continue;
      g.B = pointKernel(g.items);
      g.W = withinKernel(g.items);
      m_groups.push_back(std::move(g));
    }
    double withinSum = 0.0;
    for (const Group& g : m_groups) withinSum += g.W.trace();
    m_hasWithin = withinSum > 1e-300;
    if (m_hasWithin)
      for (Group& g : m_groups) g.W *= static_cast<double>(parts.size()) / withinSum;
  }

  [[nodiscard]] bool hasWithin() const { return m_hasWithin; }

  // −2 × the restricted log-likelihood (up to a constant), σ² profiled out, of the model
  // linearized at the current parameters:
  //   (N − p)·log(rᵀPr) + log|V| + log|JᵀV⁻¹J|,  P = V⁻¹ − V⁻¹J(JᵀV⁻¹J)⁻¹JᵀV⁻¹.
  // rᵀPr is the GLS residual sum of squares of the linearized model, the same wherever along J
  // it is linearized. Infinite when V is not positive definite.
  [[nodiscard]] double deviance(const DriftChoice& c) {
    if (c.share > 0.0 && c.tauS != m_kernelTauS) {
      m_kernelTauS = c.tauS;
      const double mean = m_windows.kernelMean(c.tauS);
      for (Group& g : m_groups) g.K = driftKernel(g.items, c.tauS) / mean;
    }
    Eigen::VectorXd rt(m_r.size());
    Eigen::MatrixXd Jt(m_J.rows(), m_J.cols());
    double logDetV = 0.0;
    Eigen::Index row = 0;
    for (const Group& g : m_groups) {
      Eigen::MatrixXd V = (1.0 - c.share) * g.B;
      if (m_hasWithin) V += std::exp(c.logWithin) * g.W;
      if (c.share > 0.0) V += c.share * g.K;
      const Eigen::LLT<Eigen::MatrixXd> llt(V);
      if (llt.info() != Eigen::Success) return INFINITY;
      const auto n = static_cast<Eigen::Index>(g.items.size());
      rt.segment(row, n) = llt.matrixL().solve(m_r.segment(row, n));
      Jt.middleRows(row, n) = llt.matrixL().solve(m_J.middleRows(row, n));
      logDetV += 2.0 * llt.matrixLLT().diagonal().array().log().sum();
      row += n;
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Jt);
    const Eigen::VectorXd projected = rt - Jt * qr.solve(rt);
    const double logDetJ = 2.0 * qr.matrixQR().diagonal().cwiseAbs().array().log().sum();
    const double dof = static_cast<double>(m_r.size() - m_J.cols());
    const double value = dof * std::log(projected.squaredNorm()) + logDetV + logDetJ;
    return std::isfinite(value) ? value : INFINITY;
  }

 private:
  struct Group {
    std::vector<ErrorItem> items;
    Eigen::MatrixXd B, W, K;
  };
  const WindowErrorModel& m_windows;
  std::vector<Group> m_groups;
  Eigen::VectorXd m_r;
  Eigen::MatrixXd m_J;
  bool m_hasWithin = false;
  double m_kernelTauS = -1.0;
};

// REML over (τ, η, ρ): a grid (τ 1 s … 3000 s, 13 log-spaced; η 0 … 0.999; ρ 10⁻³ … 10³), then
// a compass search in (log τ, η, log ρ) from the best grid point.
DriftChoice estimateDrift(PartsLikelihood& likelihood) {
  const double logWithinMax = likelihood.hasWithin() ? std::log(kWithinRange) : 0.0;
  DriftChoice best;
  auto tryPoint = [&](double logTau, double share, double logWithin) {
    DriftChoice c{std::exp(std::clamp(logTau, std::log(kTauMinS), std::log(kTauMaxS))),
                  std::clamp(share, 0.0, kShareMax),
                  std::clamp(logWithin, -logWithinMax, logWithinMax), INFINITY};
    c.deviance = likelihood.deviance(c);
    if (c.deviance < best.deviance) best = c;
  };
  constexpr int kTauSteps = 13;
  const double tauStep = std::log(kTauMaxS / kTauMinS) / (kTauSteps - 1.0);
  const int withinSteps = likelihood.hasWithin() ? 7 : 1;
  auto withinAt = [&](int w) {
    return withinSteps > 1 ? -logWithinMax + 2.0 * logWithinMax * w / (withinSteps - 1.0) : 0.0;
  };
  for (int w = 0; w < withinSteps; ++w) tryPoint(std::log(30.0), 0.0, withinAt(w));
  for (int k = 0; k < kTauSteps; ++k)
    for (int w = 0; w < withinSteps; ++w)
      for (double share : {0.2, 0.5, 0.8, 0.95, 0.99, kShareMax})
        tryPoint(std::log(kTauMinS) + tauStep * k, share, withinAt(w));
  double stepLog = tauStep / 2, stepShare = 0.05, stepWithin = logWithinMax / 6.0;
  for (int round = 0; round < 80 && (stepLog > 1e-3 || stepShare > 1e-4); ++round) {
    const DriftChoice start = best;
    const double logTau = std::log(start.tauS);
    for (const auto& [dl, ds, dw] :
         {std::tuple{stepLog, 0.0, 0.0}, std::tuple{-stepLog, 0.0, 0.0},
          std::tuple{0.0, stepShare, 0.0}, std::tuple{0.0, -stepShare, 0.0},
          std::tuple{0.0, 0.0, stepWithin}, std::tuple{0.0, 0.0, -stepWithin}})
      tryPoint(logTau + dl, start.share + ds, start.logWithin + dw);
    if (best.deviance >= start.deviance) {
      stepLog /= 2;
      stepShare /= 2;
      stepWithin /= 2;
    }
  }
  return best;
}

bool intervalKnown(double startS, double endS) {
  return std::isfinite(startS) && std::isfinite(endS) && endS > startS;
}

// The error items of observations under parameters q (pointOf empty: each is its own point).
std::vector<ErrorItem> errorItems(std::span<const FrictionObservation> obs, const Vector& q,
                                  std::span<const std::size_t> pointOf = {}) {
  std::vector<ErrorItem> items;
  items.reserve(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const FrictionObservation& o = obs[i];
    items.push_back({o.windowStartS, o.windowEndS, o.omegaDegS > 0, frictionLevel(q, o.omegaDegS),
                     pointOf.empty() ? i : pointOf[i]});
  }
  return items;
}
}  // namespace

ErrorParts errorParts(std::span<const FrictionObservation> obs) {
  ErrorParts out;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const FrictionObservation& o = obs[i];
    if (!intervalKnown(o.windowStartS, o.windowEndS)) return {};
    if (o.blocks.empty()) {
      out.parts.push_back(
          {o.cosTheta, o.omegaDegS, o.currentA, false, o.windowStartS, o.windowEndS, {}});
      out.pointOf.push_back(i);
      continue;
    }
    for (const FrictionBlock& b : o.blocks) {
      const bool fits = intervalKnown(b.startS, b.endS) && b.startS >= o.windowStartS - 1e-9 &&
                        b.endS <= o.windowEndS + 1e-9 && std::isfinite(b.cosTheta) &&
                        std::isfinite(b.omegaDegS) && std::isfinite(b.currentA) &&
                        (b.omegaDegS > 0) == (o.omegaDegS > 0) && b.omegaDegS != 0.0;
      if (!fits) return {};
      out.parts.push_back({b.cosTheta, b.omegaDegS, b.currentA, false, b.startS, b.endS, {}});
      out.pointOf.push_back(i);
    }
  }
  return out;
}

DriftWeights estimateDriftWeights(std::span<const FrictionObservation> obs, const ErrorParts& parts,
                                  const Vector& q) {
  const WindowErrorModel windows{errorItems(obs, q)};
  Eigen::VectorXd r;
  Jacobian J;
  evaluate(q, parts.parts, r, &J);
  PartsLikelihood likelihood(windows, errorItems(parts.parts, q, parts.pointOf), r, J);
  const DriftChoice choice = estimateDrift(likelihood);
  return {windows.covariance(choice), choice.share, choice.tauS, windows.kernelMean(choice.tauS)};
}

}  // namespace ps::fit
