#include "studio/escape_stop_filter.h"

#include <QKeyEvent>

namespace ps {

bool EscapeStopFilter::eventFilter(QObject* watched, QEvent* event) {
  // A press the focus widget ignores propagates to its parents and passes here again; the
  // e-stop is idempotent while latched, so a second signal does no harm.
  if (event->type() == QEvent::KeyPress) {
    const auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == Qt::Key_Escape && !key->isAutoRepeat() && watched->isWidgetType())
      emit escapePressed();
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace ps
