#pragma once
// Run logs as CSV (docs/architecture.md, "Logs"): RFC 4180 (CRLF line breaks, fields with a comma,
// quote or line break quoted, quotes doubled), '.' as the decimal point whatever the locale, a
// header of
// `# key: value` lines holding every setting of the run and, last, its metrics, then one column
// row with units and one row per sampling period.
//
// Files are written through QSaveFile (a temporary file in the target folder, renamed on
// success): a write that fails for any reason leaves no file behind, not even a partial one, and
// an existing file is replaced whole or not at all.
#include <QByteArray>
#include <QDateTime>
#include <QString>
#include <optional>
#include <utility>
#include <vector>

#include "devices/serial_settings.h"
#include "experiment/runner.h"
#include "version/version.h"

namespace ps {

// The column row, exactly (docs/architecture.md, "Logs": t, θ_true, θ_meas, ω_meas, θ_d, φ, σ, u,
// s).
inline constexpr char kCsvColumns[] =
    "t_s,theta_true_deg,theta_meas_deg,omega_meas_deg_s,theta_d_deg,phi_a,sigma_a_per_s,u_a,s";

struct CsvWriteResult {
  bool ok = false;
  QString error;  // one line, empty when ok
};

// Header entries in file order: key, value (unquoted).
using CsvHeader = std::vector<std::pair<QString, QString>>;

// What ended a run on a rig that faults (devices/rig_fault.h), with the run time of the period
// it was detected in.
struct RunFault {
  QString device;            // "drive", "encoder", "loop", "host", "rig"
  QString kind;              // a stable keyword: "no_reply", "bad_frame", "frozen", "watchdog", …
  QString message;           // the operator's text, naming the port
  double tS = 0.0;           // run time (t_s of the log) of the period the fault was detected in
  double hostStallMs = 0.0;  // RigFault::hostStallMs: the host's own CPU stall just before
};

struct CsvLogInfo {
  QDateTime startUtc = QDateTime::currentDateTimeUtc();
  QString command;  // how the run was started (e.g. the CLI arguments); omitted when empty
  // A hardware rig's own entries (Rig::logHeader(): `rig: serial`, ports, identities, fault
  // policy). Empty: the simulated rig, whose plant parameters are written. Not empty: they
  // replace the simulated plant's (which do not apply to a real shaft), and a run's header
  // also records its fault (`fault: none`, or device, kind, message and t_s).
  CsvHeader rig;
  std::optional<RunFault> fault;
};

// The serial rig's drive-side timeout (docs/serial-rig.md) as one header entry:
// "drive_timeout_ms: 100", or "drive_timeout: off" when run with --no-drive-timeout.
[[nodiscard]] std::pair<QString, QString> driveTimeoutHeaderEntry(const SerialSettings& serial);

// The shortest text that reads back as exactly the same double ('.' decimal, no grouping).
[[nodiscard]] QString csvNumber(double value);
// A field quoted per RFC 4180 when it holds a comma, a quote or a line break.
[[nodiscard]] QString csvField(const QString& value);

// Every setting of the scenario, then the metrics of the run (and, on a hardware rig, its fault).
[[nodiscard]] CsvHeader runCsvHeader(const Scenario& scenario, const Metrics& metrics,
                                     const CsvLogInfo& info = {});

// Every setting of the scenario without the metrics: the header of the streamed live log
// (written when it opens: a hardware rig's entries, but no fault).
// The plant's and the encoder's parameters (experiment/param_schema.h), as run logs and
// identification exports carry them.
[[nodiscard]] CsvHeader plantCsvHeader(const PlantParams& plant, const EncoderParams& encoder);
[[nodiscard]] CsvHeader settingsCsvHeader(const Scenario& scenario, const CsvLogInfo& info = {});
// Appends the `# key: value` lines, then the column row.
void appendCsvHeader(QByteArray& out, const CsvHeader& header);
// Appends one row of the log.
void appendCsvRow(QByteArray& out, const Sample& sample);

// Why `path` cannot be written, or an empty string. Opens (and discards) the temporary file the
// real write would use, so nothing is left behind either way.
[[nodiscard]] QString checkWritable(const QString& path);

// Writes the header and result.log to `path`, atomically.
[[nodiscard]] CsvWriteResult writeRunCsv(const QString& path, const Scenario& scenario,
                                         const RunResult& result, const CsvLogInfo& info = {});

}  // namespace ps
