#pragma once
// The parameters as they are named in files and shown in the GUI: one table per parameter
// struct, so the preset catalog, the experiment configuration, the CSV logs (writer and reader),
// the identification export and the plant panel list the same fields from one place
// (docs/architecture.md, "Files and contracts"). A field's JSON key is its key inside its
// object; its CSV header key is the table's prefix followed by the same key. Adding a plant
// parameter touches its struct and one row here.
#include <array>
#include <limits>
#include <variant>

#include "control/cascade.h"
#include "control/controller.h"
#include "control/pid.h"
#include "control/reset_pid.h"
#include "experiment/scenario.h"
#include "model/encoder.h"
#include "model/friction.h"
#include "model/plant.h"

namespace ps {

// The range a GUI entry accepts (validate() of the struct has the last word).
struct FieldRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool minExclusive = false;
};

template <class S>
struct ParamField {
  using Member = std::variant<double S::*, int S::*, bool S::*>;
  const char* key;
  const char* label;  // as the GUI names it
  const char* unit;   // empty: none
  Member member;
  FieldRange range{};
};

// The CSV prefix and JSON object name of each table, where it has one.
inline constexpr const char* kFrictionPrefix = "friction_";
inline constexpr const char* kVibrationPrefix = "vibration_";
inline constexpr const char* kFrictionVariationPrefix = "friction_variation_";
inline constexpr const char* kEncoderPrefix = "encoder_";
inline constexpr const char* kCascadeVelocityPrefix = "cascade_velocity_";
inline constexpr const char* kResetPrefix = "reset_";
inline constexpr const char* kPidOptionsPrefix = "pid_";

inline constexpr std::array<ParamField<FrictionParams>, 8> kFrictionFields{{
    {"coulomb_a", "F_c Coulomb", "A", &FrictionParams::coulombA, {0.0, 100.0}},
    {"static_a", "F_s static", "A", &FrictionParams::staticA, {0.0, 100.0}},
    {"viscous_a_per_deg_s",
     "F_v viscous",
     "A/(deg/s)",
     &FrictionParams::viscousAPerDegS,
     {0.0, 100.0}},
    {"stribeck_velocity_deg_s",
     "v_s Stribeck",
     "deg/s",
     &FrictionParams::stribeckVelocityDegS,
     {0.0, 1e3, true}},
    {"stribeck_exponent",
     "δ_σ exponent",
     "",
     &FrictionParams::stribeckExponent,
     {0.0, 100.0, true}},
    {"dwell_static_forward_a",
     "F_∞ forward (long dwell)",
     "A",
     &FrictionParams::dwellStaticForwardA,
     {0.0, 100.0}},
    {"dwell_static_backward_a",
     "F_∞ backward (long dwell)",
     "A",
     &FrictionParams::dwellStaticBackwardA,
     {0.0, 100.0}},
    {"dwell_time_constant_s",
     "γ dwell time constant",
     "s",
     &FrictionParams::dwellTimeConstantS,
     {0.0, 1e4, true}},
}};

// The plant's own scalars; gravity and the friction level follow the payload (below).
inline constexpr std::array<ParamField<PlantParams>, 3> kPlantFields{{
    {"inertia_a_per_deg_s2",
     "inertia m",
     "A/(deg/s²)",
     &PlantParams::inertiaAPerDegS2,
     {0.0, 1e6, true}},
    {"velocity_limit_deg_s",
     "velocity limit",
     "deg/s",
     &PlantParams::velocityLimitDegS,
     {0.0, 1e3, true}},
    {"substeps_per_sample",
     "substeps per sample",
     "",
     &PlantParams::substepsPerSample,
     {1.0, 100000.0}},
}};

// What the payload calibration sets (not in the preset catalog's plants).
inline constexpr std::array<ParamField<PlantParams>, 2> kPlantLoadFields{{
    {"gravity_a", "gravity k_g", "A", &PlantParams::gravityA},
    {"friction_scale", "friction scale", "", &PlantParams::frictionScale, {0.0, 100.0, true}},
}};

inline constexpr std::array<ParamField<VibrationParams>, 3> kVibrationFields{{
    {"enabled", "gearbox ripple", "", &VibrationParams::enabled},
    {"amplitude_a", "ripple amplitude", "A", &VibrationParams::amplitudeA, {0.0, 100.0}},
    {"wavelength_deg",
     "ripple wavelength",
     "deg",
     &VibrationParams::wavelengthDeg,
     {0.0, 360.0, true}},
}};

inline constexpr std::array<ParamField<FrictionVariationParams>, 3> kFrictionVariationFields{{
    {"enabled", "friction drift", "", &FrictionVariationParams::enabled},
    {"relative_std", "drift std", "", &FrictionVariationParams::relativeStd, {0.0, 1.0}},
    {"correlation_time_s",
     "drift correlation time",
     "s",
     &FrictionVariationParams::correlationTimeS,
     {0.0, 1e6, true}},
}};

inline constexpr std::array<ParamField<EncoderParams>, 4> kEncoderFields{{
    {"noise_enabled", "encoder noise", "", &EncoderParams::noiseEnabled},
    {"standstill_std_deg", "standstill std", "deg", &EncoderParams::standstillStdDeg, {0.0, 1.0}},
    {"offset_deg", "mounting offset", "deg", &EncoderParams::offsetDeg},
    {"flicker_hold_s", "flicker hold", "s", &EncoderParams::flickerHoldS, {0.0, 1e4}},
}};

inline constexpr std::array<ParamField<PidGains>, 3> kGainFields{{
    {"kp", "k_p", "A/deg", &PidGains::kp},
    {"ki", "k_i", "A/(deg·s)", &PidGains::ki},
    {"kd", "k_d", "A/(deg/s)", &PidGains::kd},
}};

inline constexpr std::array<ParamField<ResetParams>, 2> kResetFields{{
    {"static_friction_estimate_a", "static friction estimate", "A",
     &ResetParams::staticFrictionEstimateA},
    {"dwell_time_s", "dwell time", "s", &ResetParams::dwellTimeS},
}};

inline constexpr std::array<ParamField<PidOptions>, 2> kPidOptionFields{{
    {"anti_windup", "anti-windup", "", &PidOptions::antiWindup},
    {"current_limit_a", "current limit", "A", &PidOptions::currentLimitA},
}};

// The scenario's own scalars (the JSON root of an experiment configuration); the initial state
// (below) sits in its "initial" object there. φ0 (optional) and the seed (64 bits) have
// formats of their own.
inline constexpr std::array<ParamField<Scenario>, 4> kScenarioFields{{
    {"payload_nm", "payload", "Nm", &Scenario::payloadNm, {0.0, 10000.0, true}},
    {"compensation_a",
     "gravity compensation",
     "A",
     &Scenario::compensationA,
     {0.0, kCurrentLimitA}},
    {"setpoint_deg", "setpoint θ_d", "deg", &Scenario::setpointDeg, {-90.0, 90.0}},
    {"duration_s", "duration", "s", &Scenario::durationS, {0.0, 1e6, true}},
}};

inline constexpr std::array<ParamField<Scenario>, 2> kInitialFields{{
    {"theta0_deg", "initial θ₀", "deg", &Scenario::theta0Deg, {-90.0, 90.0}},
    {"omega0_deg_s", "initial ω₀", "deg/s", &Scenario::omega0DegS},
}};

}  // namespace ps
