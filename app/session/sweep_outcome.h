#pragma once
// A finished velocity sweep of friction identification (core/identification/velocity_sweep.h),
// as the session hands it to the GUI. The live loop runs the sweep (core/experiment/live_loop.h):
// while it is active each period's current comes from the sweep as is, without compensation.
#include <QString>
#include <vector>

#include "identification/velocity_sweep.h"

namespace ps {

// The points recorded (all of them when completed, the finished ones when it ended early) and
// why it ended: "completed", "cancelled", "stop", "emergency stop", "motor disabled",
// "session stopped", "soft limit: …", "fault: …".
struct SweepOutcome {
  SweepPlan plan;
  std::vector<SweepPoint> points;
  QString endReason;
};

}  // namespace ps
