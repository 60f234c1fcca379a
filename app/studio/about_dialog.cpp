#include "studio/about_dialog.h"

#include <qcustomplot.h>

#include <Eigen/Core>
#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>

#include "studio/app_icon.h"
#include "version/version.h"

namespace ps {

namespace {

constexpr int kIconPx = 96;

QString eigenVersion() {
  return QStringLiteral("%1.%2.%3")
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION);
}

}  // namespace

QString libraryVersions() {
  return QStringLiteral("Qt %1 (built with %2)<br>QCustomPlot %3<br>Eigen %4<br>%5")
      .arg(QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR),
           QStringLiteral(QCUSTOMPLOT_VERSION_STR), eigenVersion(),
           QString::fromStdString(compilerName()).toHtmlEscaped());
}

QString aboutText() {
  return QStringLiteral(
             "<h2>%1</h2><p>Version %2</p>"
             "<p>Drive and study a single-axis positioner with the switching PID and the "
             "paper's baselines, on a simulated rig or on the real one over serial.</p>"
             "<p><b>The paper</b><br>%3.</p>"
             "<p><b>Licence</b><br>GNU General Public License, version 3 or later "
             "(GPL-3.0-or-later). This program comes with ABSOLUTELY NO WARRANTY.</p>"
             "<p><b>Built with</b><br>%4</p>")
      .arg(QString::fromLatin1(kAppName), QString::fromStdString(versionText()),
           QString::fromLatin1(kPaperReference).toHtmlEscaped(), libraryVersions());
}

AboutDialog::AboutDialog(QWidget* parent) : QDialog(parent) {
  setObjectName(QStringLiteral("aboutDialog"));
  setWindowTitle(tr("About %1").arg(QString::fromLatin1(kAppName)));
  auto* icon = new QLabel;
  icon->setPixmap(QPixmap::fromImage(renderAppIcon(kIconPx)));
  icon->setAlignment(Qt::AlignTop);
  auto* text = new QLabel(aboutText());
  text->setObjectName(QStringLiteral("aboutText"));
  text->setTextFormat(Qt::RichText);
  text->setWordWrap(true);
  text->setTextInteractionFlags(Qt::TextSelectableByMouse);
  text->setMinimumWidth(460);
  auto* row = new QHBoxLayout;
  row->addWidget(icon);
  row->addWidget(text, 1);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(row);
  layout->addWidget(buttons);
}

}  // namespace ps
