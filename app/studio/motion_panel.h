#pragma once
// Motion commands: Enable/Disable, absolute and relative moves (deg or counts), hold-to-jog
// (buttons, or F7/F8 held down) at a chosen speed, step jogs of N counts (Shift+F7/F8), Stop
// (hold position) and the soft limits. The panel only turns operator input into requests; the
// session decides and refuses (the emergency stop lives in EStopBar, always visible).
#include <QWidget>

#include "session/session.h"

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace ps {

class NumberField;

class MotionPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MotionPanel(QWidget* parent = nullptr);

  // Shows the limits (absolute moves outside are refused here) and how long a move records.
  void setLimits(const SoftLimits& limits, double runDurationS);
  [[nodiscard]] SoftLimits limits() const { return m_limits; }
  void showStatus(const LoopStatus& status);

  [[nodiscard]] double jogSpeedDegS() const;
  [[nodiscard]] QPushButton* jogButton(int direction) const;  // −1 or +1

  // F7/F8 held down jog, Shift+F7/F8 step, for key events aimed at `scope` or its floating
  // docks (the panel filters the application's events; it stops filtering when destroyed).
  void installJogKeys(QWidget* scope);
  bool eventFilter(QObject* watched, QEvent* event) override;

 signals:
  void enableRequested();
  void disableRequested();
  void moveToRequested(double setpointDeg);
  void moveByRequested(double deltaDeg);
  void jogRequested(double velocityDegS);  // 0 ends the jog and holds
  void stepJogRequested(int counts);
  void holdRequested();
  void limitsRequested(const ps::SoftLimits& limits, double runDurationS);
  void problem(const QString& text);  // a request refused here (bad field), for the log

 private:
  [[nodiscard]] QWidget* buildStateRow();
  [[nodiscard]] QWidget* buildMoveGroup();
  [[nodiscard]] QWidget* buildJogGroup();
  [[nodiscard]] QWidget* buildLimitsGroup();
  [[nodiscard]] double toDeg(double value) const;  // from the move unit
  void requestMove(bool absolute);
  void requestLimits();
  void startJog(int direction);
  void endJog();

  SoftLimits m_limits;
  QLabel* m_state = nullptr;
  QComboBox* m_unit = nullptr;
  NumberField* m_absolute = nullptr;
  NumberField* m_relative = nullptr;
  QComboBox* m_jogSpeed = nullptr;
  QPushButton* m_jogMinus = nullptr;
  QPushButton* m_jogPlus = nullptr;
  QSpinBox* m_stepCounts = nullptr;
  NumberField* m_minLimit = nullptr;
  NumberField* m_maxLimit = nullptr;
  NumberField* m_record = nullptr;
  QLabel* m_message = nullptr;
  [[nodiscard]] bool inKeyScope(const QWidget* target) const;

  QWidget* m_keyScope = nullptr;
  int m_keyJog = 0;  // direction of a jog held on the keyboard, 0 when none
};

}  // namespace ps
