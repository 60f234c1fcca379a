#pragma once
// Messages of the session and the application with time and level, newest last, bounded.
#include <QWidget>

class QPlainTextEdit;

namespace ps {

class LogPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kMaxEntries = 5000;
  explicit LogPanel(QWidget* parent = nullptr);

  void append(const QString& level, const QString& text);  // "info", "warning", "error"
  [[nodiscard]] int entryCount() const { return m_count; }
  [[nodiscard]] QString lastEntry() const { return m_last; }
  [[nodiscard]] QString allText() const;

 private:
  QPlainTextEdit* m_view = nullptr;
  int m_count = 0;
  QString m_last;
};

}  // namespace ps
