#include "session/realtime_priority.h"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>

namespace ps {

PriorityChange requestRealTimePriority() {
  sched_param param{};
  param.sched_priority = kLoopRealTimePriority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error == 0)
    return {true, "control loop runs at real-time priority (SCHED_FIFO " +
                      std::to_string(kLoopRealTimePriority) + ")"};
  return {false,
          std::string("control loop at the default scheduler (real-time priority refused: ") +
              std::strerror(error) + "); period jitter depends on the machine's load"};
}

void dropRealTimePriority() {
  sched_param param{};
  param.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
}

}  // namespace ps
