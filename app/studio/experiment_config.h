#pragma once
// An experiment configuration file: the whole SessionSettings (controller kind, gains, cascade
// gains, reset parameters and tuning, PID options, plant preset name and every plant parameter,
// encoder noise, payload, compensation, initial conditions, setpoint, seed, soft limits, run
// duration, pacing) as JSON with "format": "positioner-studio-experiment" and "version": 1.
// The live log path is not saved (it belongs to the machine, not to the experiment): a loaded
// config has an empty liveLogPath, i.e. the session's default; keep your own when applying.
//
// Loading is strict: every key must be present with the right JSON type, no unknown keys
// (a typo is an error, not a silently kept default), numbers finite, the seed a non-negative
// integer, the controller and pacing known names, the plant preset in the built-in catalog, the
// scenario valid (Scenario::validate: Assumption 1 for the selected controller, plant, encoder,
// angles, duration), the PID and cascade gains valid even when another controller is selected,
// soft limits min < max inside ±90°, the setpoint inside them, the run duration up to
// kMaxRunDurationS, and last SessionSettings::validate(). The first problem is returned as one
// line naming the key ("controller.gains.kd: …") and nothing is returned with it.
#include <QByteArray>
#include <QString>
#include <optional>

#include "session/session.h"

namespace ps {

inline constexpr int kExperimentConfigVersion = 1;
inline constexpr char kExperimentConfigFormat[] = "positioner-studio-experiment";

struct ExperimentConfigResult {
  SessionSettings settings;
  QString error;  // one line; when set, settings holds defaults only
  [[nodiscard]] bool ok() const { return error.isEmpty(); }
};

[[nodiscard]] QByteArray experimentConfigToJson(const SessionSettings& settings);
[[nodiscard]] ExperimentConfigResult experimentConfigFromJson(const QByteArray& json);

// Atomic write (QSaveFile): a failure leaves no file and keeps an existing one. Error or "".
[[nodiscard]] QString saveExperimentConfig(const QString& path, const SessionSettings& settings);
[[nodiscard]] ExperimentConfigResult loadExperimentConfig(const QString& path);

[[nodiscard]] QString pacingName(Pacing pacing);  // "real-time", "x10", "as-fast-as-possible"
[[nodiscard]] std::optional<Pacing> pacingFromName(const QString& name);

}  // namespace ps
