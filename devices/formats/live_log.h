#pragma once
// The live log of a session streamed to disk in the CSV format of docs/architecture.md, "Logs" (the
// header and rows of csv_log.h): rows are buffered in memory and written (one write() of whole
// rows) every kFlushInterval, checked at the end of every period, so the newest row on disk is
// never older than kFlushInterval plus one period (≈ 0.51 s) and the loop writes at most twice
// a second. QFile::flush() hands the bytes to the kernel: they are in the page cache, which a
// killed process (kill -9, a crash) does not take with it, so no fsync is needed for that; only
// a power cut or a kernel crash can lose what the OS had not yet written back. A kill during
// the write() itself can leave a torn last line without its line end, which csv_read skips
// (CsvReadResult::tornLastLine).
#include <QByteArray>
#include <QFile>
#include <QString>
#include <chrono>

#include "devices/formats/csv_log.h"

namespace ps {

class LiveLog {
 public:
  using Clock = std::chrono::steady_clock;
  // Half the promised second: the bound holds with a late period and a slow write.
  static constexpr std::chrono::milliseconds kFlushInterval{500};

  LiveLog() = default;
  ~LiveLog();  // flushes and closes
  LiveLog(const LiveLog&) = delete;
  LiveLog& operator=(const LiveLog&) = delete;

  // Creates (or truncates) `path` and writes the header and column row at once; an error
  // message, empty on success. An open log is closed first.
  [[nodiscard]] QString open(const QString& path, const CsvHeader& header);
  void append(const Sample& sample);
  // An event line among the rows, `# event: t_s=<t> <text>` (t of the last row appended): what a
  // log written as it goes cannot put in its header, such as a fault or an emergency stop.
  // Buffered and written with the rows; csv_read collects such lines (CsvReadResult::events).
  void appendEvent(const QString& text);
  // Writes and flushes what is buffered once kFlushInterval has passed since the last write.
  // An error message (the log is then closed), empty otherwise.
  [[nodiscard]] QString flushIfDue(Clock::time_point now);
  [[nodiscard]] QString flush();
  void close();

  [[nodiscard]] bool isOpen() const { return m_file.isOpen(); }
  [[nodiscard]] QString path() const { return m_file.fileName(); }
  [[nodiscard]] long long rowsWritten() const { return m_rowsWritten; }

 private:
  QFile m_file;
  QByteArray m_buffer;
  long long m_rowsBuffered = 0;
  long long m_rowsWritten = 0;
  double m_lastRowTS = 0.0;
  Clock::time_point m_lastWrite{};
};

}  // namespace ps
