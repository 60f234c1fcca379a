#include "identification/fit_least_squares.h"

namespace ps::fit {

double evaluate(const Vector& q, std::span<const FrictionObservation> obs, Eigen::VectorXd& r,
                Jacobian* J, const Whitening* w) {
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
  if (w) w->apply(r, J);
  return r.squaredNorm();
}

}  // namespace ps::fit
