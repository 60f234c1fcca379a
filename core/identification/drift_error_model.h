#pragma once
// The drift error model of the friction fit (FitErrorModel::kDrift, friction_fit.h): each
// point's error is its own plus its window's share of a friction level that drifts during the
// sweep. Its parameters are estimated by restricted maximum likelihood from the windows and their
// parts; docs/identification.md derives it.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "identification/fit_least_squares.h"

namespace ps::fit {

// The parts the error model is estimated from: each observation's blocks, or its window when it
// has none, with the observation each belongs to. Empty when an interval is unknown or a block
// does not fit its window.
struct ErrorParts {
  std::vector<FrictionObservation> parts;
  std::vector<std::size_t> pointOf;
};

ErrorParts errorParts(std::span<const FrictionObservation> obs);

// The model's estimate at parameters q: the windows' covariance V up to the scale σ² (left to the
// residuals), the drift's share η of an average window's error variance, its correlation time τ
// and the mean diagonal k̄ of the drift kernel, which converts η·σ² to the drift's variance.
struct DriftWeights {
  Eigen::MatrixXd covariance;
  double share = 0.0;
  double tauS = 0.0;
  double kernelMean = 1.0;
};

[[nodiscard]] DriftWeights estimateDriftWeights(std::span<const FrictionObservation> obs,
                                                const ErrorParts& parts, const Vector& q);

}  // namespace ps::fit
