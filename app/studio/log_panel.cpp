#include "studio/log_panel.h"

#include <QDateTime>
#include <QLoggingCategory>
#include <QPlainTextEdit>
#include <QVBoxLayout>

namespace ps {

Q_LOGGING_CATEGORY(lcStudio, "positioner.studio")

LogPanel::LogPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  m_view = new QPlainTextEdit;
  m_view->setObjectName(QStringLiteral("log"));
  m_view->setReadOnly(true);
  m_view->setMaximumBlockCount(kMaxEntries);
  m_view->setLineWrapMode(QPlainTextEdit::NoWrap);
  layout->addWidget(m_view);
}

void LogPanel::append(const QString& level, const QString& text) {
  const QString time = QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss.zzz"));
  // The longest level, "warning", still gets a space before the text.
  m_last = time + QLatin1Char(' ') + level.leftJustified(7) + QLatin1Char(' ') + text;
  ++m_count;
  const QString color = level == QLatin1String("error")     ? QStringLiteral("#b71c1c")
                        : level == QLatin1String("warning") ? QStringLiteral("#e65100")
                                                            : QStringLiteral("#37474f");
  m_view->appendHtml(QStringLiteral("<span style=\"color:%1; white-space:pre\">%2</span>")
                         .arg(color, m_last.toHtmlEscaped()));
  if (level == QLatin1String("error"))
    qCWarning(lcStudio).noquote() << "error:" << text;
  else if (level == QLatin1String("warning"))
    qCWarning(lcStudio).noquote() << text;
  else
    qCInfo(lcStudio).noquote() << text;
}

QString LogPanel::allText() const { return m_view->toPlainText(); }

}  // namespace ps
