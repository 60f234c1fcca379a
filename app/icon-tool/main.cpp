// positioner-icon-tool: a build step, not installed. Writes the application icon
// (resources/icons/positioner-studio.svg) as OUTDIR/<N>x<N>/positioner-studio.png for each size
// the hicolor theme gets (studio/app_icon.h), so the PNGs never drift from the SVG.
#include <QDir>
#include <QGuiApplication>
#include <cstdio>

#include "studio/app_icon.h"
#include "version/version.h"

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner-icon-tool");
  if (argc != 2) {
    std::fputs("usage: positioner-icon-tool OUTDIR\n", stderr);
    return 2;
  }
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QGuiApplication app(argc, argv);
  const QDir out(QString::fromLocal8Bit(argv[1]));
  for (const int size : ps::kAppIconSizes) {
    const QString folder = QStringLiteral("%1x%1").arg(size);
    const QString path = out.filePath(folder + QStringLiteral("/positioner-studio.png"));
    const QImage image = ps::renderAppIcon(size);
    if (!out.mkpath(folder) || image.isNull() || !image.save(path)) {
      std::fprintf(stderr, "positioner-icon-tool: cannot write %s\n", qPrintable(path));
      return 1;
    }
  }
  return 0;
}
