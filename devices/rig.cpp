#include "devices/rig.h"

namespace ps {

std::string rigStateName(RigState state) {
  switch (state) {
    case RigState::kDisconnected:
      return "disconnected";
    case RigState::kDisabled:
      return "disabled";
    case RigState::kEnabled:
      return "enabled";
    case RigState::kFaulted:
      return "faulted";
  }
  return "unknown";
}

}  // namespace ps
