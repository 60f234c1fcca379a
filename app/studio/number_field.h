#pragma once
// A line edit for one number with its unit. It parses with the C locale ('.' decimal), refuses
// text, NaN, infinities and values outside its range, and says why: the field turns red and
// problem() holds one line for the panel's message label. A panel may also mark it with a
// cross-field reason (Assumption 1) through setExternalProblem().
#include <QLineEdit>
#include <QString>
#include <optional>

namespace ps {

class NumberField : public QLineEdit {
  Q_OBJECT
 public:
  explicit NumberField(const QString& name, const QString& unit, QWidget* parent = nullptr);

  void setRange(double minimum, double maximum, bool minimumExclusive = false);
  void setValue(double value);  // shows the shortest text that reads back as the same value

  // The parsed value, or nullopt while the text is refused.
  [[nodiscard]] std::optional<double> value() const;
  // Why the current text is refused (its own reason first, then the external one); "" if fine.
  [[nodiscard]] QString problem() const;
  void setExternalProblem(const QString& why);

  [[nodiscard]] const QString& name() const { return m_name; }
  [[nodiscard]] const QString& unit() const { return m_unit; }

 signals:
  void edited();  // the text changed by the user or by setValue()

 private:
  [[nodiscard]] QString ownProblem() const;
  void updateLook();

  QString m_name;
  QString m_unit;
  double m_minimum;
  double m_maximum;
  bool m_minimumExclusive = false;
  QString m_externalProblem;
};

}  // namespace ps
