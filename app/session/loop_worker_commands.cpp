// The commands of the GUI, applied by the loop at the start of a period (LoopWorker, part 2):
// the rig's and the session's here, the motion's handed on to the live loop.
#include <type_traits>

#include "session/loop_worker.h"

namespace ps {

void LoopWorker::applyCommands() {
  m_channel->takeCommands(m_commands);
  for (const LoopCommand& command : m_commands) {
    std::visit(
        [this](const auto& c) {
          if constexpr (std::is_constructible_v<LiveCommand, decltype(c)>)
            toLoop(LiveCommand{c});
          else
            apply(c);
        },
        command);
  }
  m_commands.clear();
}

void LoopWorker::toLoop(const LiveCommand& command) {
  handle(m_loop.apply(command, commandContext()));
}

// The rig's state now, not as of the last look: a command after Enable in one batch moves.
CommandContext LoopWorker::commandContext() const {
  return {m_rig->state() == RigState::kEnabled && !m_latched, m_run.active()};
}

void LoopWorker::halt(const QString& reason, bool emergency) {
  m_haltReason = reason;
  toLoop(live::Halt{emergency});
}

void LoopWorker::apply(const worker::Enable&) {
  if (m_latched) {
    say("error", QStringLiteral("emergency stop is latched: reset it before enabling"));
    return;
  }
  if (m_rig->state() == RigState::kEnabled) return;
  if (const std::string why = m_rig->enable(); !why.empty()) {
    say("error", QStringLiteral("cannot enable the motor: ") + QString::fromStdString(why));
    return;
  }
  toLoop(live::MotorOn{});
  say("info", QStringLiteral("motor enabled, holding position"));
}

void LoopWorker::apply(const worker::Disable&) {
  finishRun(QStringLiteral("motor disabled"));
  halt(QStringLiteral("motor disabled"));
  m_rig->disable();
}

void LoopWorker::apply(const worker::ResetEmergencyStop& command) {
  // A reset issued before the latest e-stop does not undo it.
  if (!m_latched || command.emergencyStopSeq != m_handledEmergencyStops) return;
  m_latched = false;
  m_channel->emergencyStopLatched.store(false, std::memory_order_release);
  say("info", QStringLiteral("emergency stop reset; the motor stays off until enabled"));
}

void LoopWorker::apply(const worker::ClearFault&) {
  if (const std::string why = m_rig->clearFault(); !why.empty())
    say("error", QStringLiteral("cannot clear the fault: ") + QString::fromStdString(why));
  else
    m_liveLog.appendEvent(QStringLiteral("fault cleared"));
}

// Limits and pacing now; run duration, compensation and controller at the next move.
void LoopWorker::apply(const worker::SetSettings& command) {
  const SessionSettings& settings = command.settings;
  m_settings.pacing = settings.pacing;
  m_settings.runDurationS = settings.runDurationS;
  // The controller of the settings is the one for the next move (the GUI's setController with
  // kBumpless is the way to change it now).
  live::Configure configure{settings.limits, settings.scenario.compensationA, std::nullopt};
  if (!sameLogHeader(settings.scenario.controller, m_loop.controllerSpec()))
    configure.nextController = settings.scenario.controller;
  toLoop(configure);
}

}  // namespace ps
