#include "studio/status_panel.h"

#include <QHBoxLayout>
#include <QLabel>

namespace ps {

StatusPanel::StatusPanel(QWidget* parent) : QWidget(parent) {
  auto* h = new QHBoxLayout(this);
  h->setContentsMargins(4, 0, 4, 0);
  h->setSpacing(18);
  for (QLabel** label :
       {&m_rig, &m_rate, &m_jitter, &m_overruns, &m_dropped, &m_theta, &m_setpoint}) {
    *label = new QLabel;
    h->addWidget(*label);
  }
  m_rig->setObjectName(QStringLiteral("statusRig"));
  for (QLabel* l : {m_theta, m_setpoint}) {
    l->setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("θ_d = -00.000000°  ")));
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  }
  showStatus(LoopStatus{});
}

void StatusPanel::showStatus(const LoopStatus& s) {
  QString rig = QStringLiteral("rig: ") + QString::fromStdString(rigStateName(s.rigState));
  if (!s.faultText.isEmpty()) rig += QStringLiteral(" (") + s.faultText + ')';
  if (s.emergencyStopLatched) rig += tr(" · E-STOP LATCHED");
  m_rig->setText(rig);
  m_rig->setStyleSheet(s.emergencyStopLatched || s.rigState == RigState::kFaulted
                           ? QStringLiteral("color: #b71c1c; font-weight: bold;")
                           : QString());
  m_rate->setText(tr("loop %1 Hz").arg(s.loopRateHz, 0, 'f', 1));
  m_jitter->setText(
      tr("jitter p99 %1 ms (max %2)").arg(s.jitterP99Ms, 0, 'f', 3).arg(s.jitterMaxMs, 0, 'f', 2));
  m_overruns->setText(tr("overruns %1").arg(s.overruns));
  m_dropped->setText(tr("dropped %1").arg(s.droppedSamples));
  m_theta->setText(QStringLiteral("θ = %1°").arg(s.thetaMeasDeg, 0, 'f', 6));
  m_setpoint->setText(QStringLiteral("θ_d = %1°").arg(s.setpointDeg, 0, 'f', 6));
}

QString StatusPanel::text() const {
  QStringList parts;
  for (const QLabel* l : {m_rig, m_rate, m_jitter, m_overruns, m_dropped, m_theta, m_setpoint})
    parts << l->text();
  return parts.join(QStringLiteral(" | "));
}

}  // namespace ps
