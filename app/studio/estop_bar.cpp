#include "studio/estop_bar.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>

namespace ps {

EStopBar::EStopBar(QWidget* parent) : QWidget(parent) {
  auto* h = new QHBoxLayout(this);
  h->setContentsMargins(8, 6, 8, 6);
  m_stop = new QPushButton(tr("EMERGENCY STOP  (Esc)"));
  m_stop->setObjectName(QStringLiteral("emergencyStop"));
  m_stop->setFocusPolicy(Qt::NoFocus);  // Space on a focused e-stop must not be the only way
  m_stop->setMinimumSize(320, 48);
  m_stop->setStyleSheet(QStringLiteral(
      "QPushButton { background: #c62828; color: white; font-weight: bold; font-size: 16pt;"
      " border: 2px solid #7f0000; border-radius: 6px; padding: 4px 18px; }"
      "QPushButton:pressed { background: #8e0000; }"));
  m_stop->setToolTip(tr("Current to zero, motor off, latched until Reset e-stop"));
  m_reset = new QPushButton(tr("Reset e-stop"));
  m_reset->setObjectName(QStringLiteral("resetEmergencyStop"));
  m_reset->setMinimumHeight(48);
  m_state = new QLabel;
  m_state->setObjectName(QStringLiteral("emergencyStopState"));
  h->addWidget(m_stop);
  h->addWidget(m_reset);
  h->addWidget(m_state, 1);
  connect(m_stop, &QPushButton::pressed, this, &EStopBar::stopPressed);
  connect(m_reset, &QPushButton::clicked, this, &EStopBar::resetClicked);
  setLatched(false);
}

void EStopBar::setLatched(bool latched) {
  m_reset->setEnabled(latched);
  m_state->setText(latched ? tr("E-STOP LATCHED: motor off. Reset, then Enable.")
                           : tr("e-stop clear"));
  m_state->setStyleSheet(latched
                             ? QStringLiteral("color: #b71c1c; font-weight: bold; font-size: 12pt;")
                             : QStringLiteral("color: palette(mid);"));
}

}  // namespace ps
