#pragma once
// The friction parameters as they are named in files: resources/presets.json and experiment
// configurations (`key`, inside a "friction" object) and CSV headers (`csvKey`). One table so
// the readers and writers of every format list the same fields in the same order.
#include <array>

#include "model/friction.h"

namespace ps {

struct FrictionField {
  const char* key;
  const char* csvKey;
  double FrictionParams::*member;
};

inline constexpr std::array<FrictionField, 8> kFrictionFields{{
    {"coulomb_a", "friction_coulomb_a", &FrictionParams::coulombA},
    {"static_a", "friction_static_a", &FrictionParams::staticA},
    {"viscous_a_per_deg_s", "friction_viscous_a_per_deg_s", &FrictionParams::viscousAPerDegS},
    {"stribeck_velocity_deg_s", "friction_stribeck_velocity_deg_s",
     &FrictionParams::stribeckVelocityDegS},
    {"stribeck_exponent", "friction_stribeck_exponent", &FrictionParams::stribeckExponent},
    {"dwell_static_forward_a", "friction_dwell_static_forward_a",
     &FrictionParams::dwellStaticForwardA},
    {"dwell_static_backward_a", "friction_dwell_static_backward_a",
     &FrictionParams::dwellStaticBackwardA},
    {"dwell_time_constant_s", "friction_dwell_time_constant_s",
     &FrictionParams::dwellTimeConstantS},
}};

}  // namespace ps
