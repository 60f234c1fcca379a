#pragma once
// Units and constants (docs/architecture.md, "Units"). Angles in deg, velocities in deg/s, currents
// in A.

namespace ps {

inline constexpr int kEncoderBits = 20;
inline constexpr double kCountDeg = 360.0 / double(1 << kEncoderBits);    // Δθ ≈ 0.000343°
inline constexpr double kSampleTimeS = 0.01;                              // T_s (Table III)
inline constexpr double kVelocityQuantumDegS = kCountDeg / kSampleTimeS;  // Δω ≈ 0.0343 °/s
inline constexpr double kPi = 3.14159265358979323846;

// Drive and gearbox (Table I, Section IV).
inline constexpr double kCurrentLimitA = 2.0;
inline constexpr double kMotorTorqueConstantNmPerA = 0.0369;
inline constexpr double kGearRatio = 18.0 * 10.1 * 160.0;  // 29088
inline constexpr double kMotorSpeedLimitRpm = 5000.0;
inline constexpr double kVelocityLimitDegS = kMotorSpeedLimitRpm * 6.0 / kGearRatio;  // ≈ 1.031 °/s

// Gravity: nominal load 70 kg at 0.6 m, and the identified compensation of Table III / (22).
inline constexpr double kNominalPayloadNm = 411.85;
inline constexpr double kGravityCompensationA = 0.4186;

[[nodiscard]] constexpr double countsFromDeg(double deg) { return deg / kCountDeg; }
[[nodiscard]] constexpr double degFromCounts(double counts) { return counts * kCountDeg; }

}  // namespace ps
