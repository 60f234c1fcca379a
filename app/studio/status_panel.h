#pragma once
// The loop's health in the status bar: rig state, e-stop, loop rate, period jitter p99,
// overruns, dropped samples, θ and θ_d, from Session::status() polled on the drain timer.
#include <QWidget>

#include "session/session.h"

class QLabel;

namespace ps {

class StatusPanel : public QWidget {
  Q_OBJECT
 public:
  explicit StatusPanel(QWidget* parent = nullptr);
  void showStatus(const LoopStatus& status);
  [[nodiscard]] QString text() const;  // all fields, as shown

 private:
  QLabel* m_rig = nullptr;
  QLabel* m_rate = nullptr;
  QLabel* m_jitter = nullptr;
  QLabel* m_overruns = nullptr;
  QLabel* m_dropped = nullptr;
  QLabel* m_theta = nullptr;
  QLabel* m_setpoint = nullptr;
};

}  // namespace ps
