#pragma once
// Finding and driving the studio's widgets by object name, for the gui suites.
#include <QLineEdit>
#include <QTest>
#include <QWidget>

namespace ps::test {

template <typename W>
W* child(QWidget* parent, const QString& name) {
  W* w = parent->findChild<W*>(name);
  if (!w) qFatal("no child %s", qPrintable(name));
  return w;
}

// Replaces a field's text by typing, as a user would.
inline void typeInto(QLineEdit* field, const QString& text) {
  field->selectAll();
  QTest::keyClick(field, Qt::Key_Backspace);
  QTest::keyClicks(field, text);
}

}  // namespace ps::test
