#include "devices/formats/live_log.h"

namespace ps {

LiveLog::~LiveLog() { close(); }

QString LiveLog::open(const QString& path, const CsvHeader& header) {
  close();
  if (path.isEmpty()) return QStringLiteral("live log: empty file name");
  m_file.setFileName(path);
  if (!m_file.open(QIODevice::WriteOnly | QIODevice::Truncate))
    return QStringLiteral("cannot write the live log ") + path + QStringLiteral(": ") +
           m_file.errorString();
  m_buffer.resize(0);
  m_buffer.reserve(64 * 1024);
  appendCsvHeader(m_buffer, header);
  m_rowsBuffered = m_rowsWritten = 0;
  m_lastRowTS = 0.0;
  return flush();
}

void LiveLog::append(const Sample& sample) {
  if (!m_file.isOpen()) return;
  appendCsvRow(m_buffer, sample);
  ++m_rowsBuffered;
  m_lastRowTS = sample.tS;
}

void LiveLog::appendEvent(const QString& text) {
  if (!m_file.isOpen()) return;
  QString line = text;
  line.replace(QLatin1Char('\n'), QLatin1Char(' ')).replace(QLatin1Char('\r'), QLatin1Char(' '));
  m_buffer += "# event: t_s=" + csvNumber(m_lastRowTS).toUtf8() + ' ' + line.toUtf8() + '\n';
}

QString LiveLog::flushIfDue(Clock::time_point now) {
  if (!m_file.isOpen() || now - m_lastWrite < kFlushInterval) return {};
  return flush();
}

QString LiveLog::flush() {
  if (!m_file.isOpen()) return {};
  m_lastWrite = Clock::now();
  if (m_buffer.isEmpty()) return {};
  if (m_file.write(m_buffer) != m_buffer.size() || !m_file.flush()) {
    const QString why = QStringLiteral("live log ") + m_file.fileName() +
                        QStringLiteral(" stopped: ") + m_file.errorString();
    m_file.close();
    m_buffer.clear();
    return why;
  }
  m_buffer.resize(0);  // keeps its capacity (clear() would free it)
  m_rowsWritten += m_rowsBuffered;
  m_rowsBuffered = 0;
  return {};
}

void LiveLog::close() {
  if (!m_file.isOpen()) return;
  (void)flush();
  m_file.close();
}

}  // namespace ps
