#pragma once
// The files of a friction identification (core/identification), shared by positioner-cli
// identify and the studio's wizard so both write the same bytes.
// JSON: {"parameters": {"k_g": {"value": v, "ci95": [lo, hi]}, "F_c": …, "F_s": …, "F_v": …,
//   "v_s": …, "delta": …}, "residual_rms_a": r, then "rig", "plant", "payload_nm", "seed" (null
//   on the serial rig, which adds "serial": its ports and baud rates), "observations",
//   "degrees_of_freedom", "simulated_s", "points": [...], "spectrum_trend": {...}}.
// CSV (a folder): point-NN.csv per point (t_s, theta_meas_deg, omega_meas_deg_s, u_a) and
// summary.csv (one row per point with its mean, the fitted current and the spectral peak), each
// with every setting in its `# key: value` header. Every file is written to a temporary file and
// renamed over the target (QSaveFile): a failed write leaves no partial file.
#include <QByteArray>
#include <QString>
#include <QStringList>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "devices/serial_settings.h"
#include "identification/identification.h"
#include "model/encoder.h"
#include "model/plant.h"
#include "units.h"

namespace ps {

// How the identified data was obtained: what the headers and the JSON record.
struct IdentificationSetup {
  // Set: the serial rig with these ports (plant, preset, payload and seed are then not
  // recorded: the plant is what was measured). Unset: the simulated rig below.
  std::optional<SerialSettings> serial;
  std::string plantPreset = "paper-rig";
  double payloadNm = kNominalPayloadNm;
  std::uint64_t seed = 1;
  PlantParams plant;
  EncoderParams encoder;
  SweepPlan plan;
  QString command;  // the command line or the GUI action that started it
};

// Every file a CSV folder holds for `pointCount` points, in writing order (the summary last).
[[nodiscard]] QStringList identificationCsvPaths(const QString& dir, std::size_t pointCount);

// Creates the folder if needed and writes the files (names numbered for the plan's size); an
// empty string, or why the folder or a file could not be written.
[[nodiscard]] QString writeIdentificationCsv(const QString& dir, const IdentificationSetup& setup,
                                             std::span<const SweepPoint> points,
                                             const SweepAnalysis& analysis);

// The JSON document, one line with a trailing newline. A non-empty csvDir is recorded in it.
[[nodiscard]] QByteArray identificationJson(const IdentificationSetup& setup,
                                            std::span<const SweepPoint> points,
                                            const SweepAnalysis& analysis,
                                            const QString& csvDir = {});
// Writes identificationJson to `path`; an empty string, or why it could not be written.
[[nodiscard]] QString writeIdentificationJson(const QString& path, const IdentificationSetup& setup,
                                              std::span<const SweepPoint> points,
                                              const SweepAnalysis& analysis);

}  // namespace ps
