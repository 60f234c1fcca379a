#pragma once
// positioner-cli identify: the friction identification of the paper's Section IV-A.
//   positioner-cli identify [--rig sim] [--plant P] [--payload NM] [--seed N]
//       [--velocities LIST] [--settle S] [--window S] [--window-travel DEG] [--json]
//       [--csv-dir DIR]
//   positioner-cli identify --rig serial --drive-port P --encoder-port P … (cli_identify_serial.h)
// A constant-velocity sweep (core/identification) with the gravity compensation off, the fit of
// [k_g, F_c, F_s, F_v, v_s, δ_σ] with 95 % intervals, and the spectrum of ω_d − ω per point.
// Exit codes: 0 identified, 1 the fit refused the data or a file could not be written,
// 2 bad input (one stderr line, nothing run, nothing written).
#include <QString>
#include <QStringList>
#include <QTextStream>
#include <cstdint>
#include <optional>
#include <string>

#include "devices/formats/identification_export.h"
#include "devices/formats/presets.h"

namespace ps::cli {

// A validated identify command line: what the exports record, and where they go.
struct IdentifyRequest {
  IdentificationSetup setup;  // serial set: --rig serial; unset: the simulated rig
  bool json = false;
  QString csvDir;  // empty: no CSV
};

// arguments[0] is the program name and arguments[1] is "identify".
[[nodiscard]] int runIdentify(const QStringList& arguments, const PresetCatalog& catalog,
                              QTextStream& out, QTextStream& err);

}  // namespace ps::cli
