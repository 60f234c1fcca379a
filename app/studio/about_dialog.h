#pragma once
// Help → About Positioner Studio…: the name and version (core/version/version.h), the paper the
// controllers come from, the licence and the library versions of this build (docs/architecture.md,
// "Installation, packaging and versions").
#include <QDialog>
#include <QString>

namespace ps {

// The paper's reference, as the About box and docs cite it.
inline constexpr char kPaperReference[] =
    "R. Lorigiola, T. Borzone, M. Bruschetta and A. Cenedese, \"Switching PID strategy for "
    "Positioning Systems with Non-Symmetric Friction and Noisy Velocity Measurements\"";

// The box's text (rich text): name, version, paper, licence, libraries.
[[nodiscard]] QString aboutText();
// "Qt 6.4.2 (built with 6.4.2), QCustomPlot 2.1.1, Eigen 3.4.0, GCC 12.2.0": one line each in
// aboutText().
[[nodiscard]] QString libraryVersions();

class AboutDialog : public QDialog {
  Q_OBJECT
 public:
  explicit AboutDialog(QWidget* parent = nullptr);
};

}  // namespace ps
