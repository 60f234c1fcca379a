#pragma once
// What positioner-cli identify prints and writes.
// JSON: {"parameters": {"k_g": {"value": v, "ci95": [lo, hi]}, "F_c": …, "F_s": …, "F_v": …,
//   "v_s": …, "delta": …}, "residual_rms_a": r, then "rig", "plant", "payload_nm", "seed",
//   "observations", "degrees_of_freedom", "simulated_s", "points": [...], "spectrum_trend": {...}}.
// CSV (--csv-dir): point-NN.csv per point (t_s, theta_meas_deg, omega_meas_deg_s, u_a) and
// summary.csv (one row per point with its mean, the fitted current and the spectral peak), each
// with every setting in its `# key: value` header, written through QSaveFile.
#include <QByteArray>
#include <QString>
#include <QStringList>
#include <span>

#include "cli_identify.h"
#include "identification/identification.h"

namespace ps::cli {

// Every file --csv-dir will hold, in writing order (the summary last).
[[nodiscard]] QStringList identifyCsvPaths(const IdentifyRequest& request);
// Writes them; an empty string, or why a file could not be written.
[[nodiscard]] QString writeIdentifyCsv(const IdentifyRequest& request,
                                       std::span<const SweepPoint> points,
                                       const SweepAnalysis& analysis);

[[nodiscard]] QByteArray identifyJson(const IdentifyRequest& request,
                                      std::span<const SweepPoint> points,
                                      const SweepAnalysis& analysis);
[[nodiscard]] QString identifyText(const IdentifyRequest& request,
                                   std::span<const SweepPoint> points,
                                   const SweepAnalysis& analysis);

}  // namespace ps::cli
