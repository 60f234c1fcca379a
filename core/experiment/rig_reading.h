#pragma once
// One measurement per control period, as any rig (devices/rig.h) or the simulated axis of the
// batch runner gives it to the loop (core/experiment/live_loop.h).

namespace ps {

struct RigReading {
  double thetaMeasDeg = 0.0;   // output-shaft angle as measured (encoder)
  double omegaMeasDegS = 0.0;  // finite-difference velocity of the measured angle
  // Ground truth where the rig knows it (the simulation); NaN on hardware.
  double thetaTrueDeg = 0.0;
  double driveCurrentA = 0.0;  // the current the drive reports (sim: the last command, saturated)
};

}  // namespace ps
