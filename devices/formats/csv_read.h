#pragma once
// Reads back the run CSV that csv_log.h writes (docs/architecture.md, "Logs"): `# key: value`
// header lines, the column row kCsvColumns, then one row per sampling period. RFC 4180: CRLF or LF
// line ends, quoted fields (quotes doubled) allowed in the header values and the rows.
//
// Strict: the first problem found is reported as one line naming the line number (missing column
// row, wrong column names, wrong field count, non-numeric or non-finite field, non-integer mode,
// time that does not increase, no data rows, a malformed header line or header value) and
// nothing else of the file is returned. Trailing columns after the nine of kCsvColumns are
// allowed (device fields on hardware) and ignored; every row must still have all of them. One
// exception: a malformed last line without a line end (a torn write, tornLastLine) is left out.
#include <QByteArray>
#include <QString>
#include <optional>
#include <vector>

#include "devices/formats/csv_log.h"
#include "experiment/runner.h"

namespace ps {

struct CsvReadResult {
  QString error;     // one line; when set, everything below is empty
  CsvHeader header;  // in file order, values unquoted
  std::vector<Sample> samples;
  // Recomputed from the samples with MetricsAccumulator exactly as the runner computes them:
  // error = θ_d − θ_meas; drive current = driveCurrentA(u, compensation_a, θ_meas); duration =
  // the header's duration_s (else, or when the rows end sooner, last t + T_s). Jumps: the
  // header's `jumps` when present (a reset PID's repeated jumps of one kind leave the s column
  // unchanged), else the number of changes of s, starting from s = 1.
  Metrics metrics;
  Scenario scenario;  // the header's settings over the defaults (see scenarioFromCsvHeader)
  // The last line had no line end and did not parse as a row (a live log cut by a kill in the
  // middle of a write): it was left out, every row before it kept.
  bool tornLastLine = false;
  // `# …` lines among the rows (a live log's events, live_log.h), without the "# ", in order.
  std::vector<QString> events;

  [[nodiscard]] bool ok() const { return error.isEmpty(); }
  [[nodiscard]] std::optional<QString> value(const QString& key) const;
};

// `name` prefixes the error messages ("run.csv line 12: …").
[[nodiscard]] CsvReadResult parseRunCsv(const QByteArray& bytes, const QString& name = {});
[[nodiscard]] CsvReadResult readRunCsv(const QString& path);

// The scenario a header describes: every key of runCsvHeader that is present is applied over a
// default Scenario; absent keys keep the defaults (a live log may carry fewer). A present key
// with a malformed value (unknown controller, non-numeric number, …) is an error; returns it,
// or "" with *out filled.
[[nodiscard]] QString scenarioFromCsvHeader(const CsvHeader& header, Scenario* out);

}  // namespace ps
