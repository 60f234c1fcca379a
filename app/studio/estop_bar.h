#pragma once
// The strip above every tab and dock: a big red EMERGENCY STOP (also Esc, bound by MainWindow
// application-wide), Reset e-stop, and whether the stop is latched. The stop acts on press.
#include <QWidget>

class QLabel;
class QPushButton;

namespace ps {

class EStopBar : public QWidget {
  Q_OBJECT
 public:
  explicit EStopBar(QWidget* parent = nullptr);

  void setLatched(bool latched);
  [[nodiscard]] QPushButton* stopButton() const { return m_stop; }
  [[nodiscard]] QPushButton* resetButton() const { return m_reset; }

 signals:
  void stopPressed();
  void resetClicked();

 private:
  QPushButton* m_stop = nullptr;
  QPushButton* m_reset = nullptr;
  QLabel* m_state = nullptr;
};

}  // namespace ps
