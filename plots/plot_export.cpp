#include "plots/plot_export.h"

#include <qcustomplot.h>

#include <QFileInfo>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QTemporaryFile>
#include <cstdio>

namespace ps {

namespace {

// PNG and PDF: QCustomPlot writes a temporary file beside the target, renamed over it only
// once complete, so a failure never leaves a partial file behind.
QString writeThroughTemporary(QCustomPlot& plot, const QString& path, const QString& suffix,
                              int widthPx, int heightPx) {
  const QFileInfo target(path);
  QTemporaryFile temporary(target.absolutePath() + QStringLiteral("/.") + target.fileName() +
                           QStringLiteral(".XXXXXX.") + suffix);
  if (!temporary.open())
    return QStringLiteral("cannot write %1: %2").arg(path, temporary.errorString());
  const QString temporaryPath = temporary.fileName();
  temporary.close();
  const bool written = suffix == QLatin1String("png")
                           ? plot.savePng(temporaryPath, widthPx, heightPx)
                           : plot.savePdf(temporaryPath, widthPx, heightPx);
  if (!written || QFileInfo(temporaryPath).size() == 0)
    return QStringLiteral("cannot write %1: rendering the %2 failed").arg(path, suffix.toUpper());
  temporary.setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                           QFileDevice::ReadGroup | QFileDevice::ReadOther);
  // rename(2) replaces the target in one step; the temporary removes itself if it fails.
  if (std::rename(QFile::encodeName(temporaryPath).constData(),
                  QFile::encodeName(target.absoluteFilePath()).constData()) != 0)
    return QStringLiteral("cannot write %1: cannot replace the file").arg(path);
  temporary.setAutoRemove(false);
  return {};
}

QString writeSvg(QCustomPlot& plot, const QString& path, int widthPx, int heightPx) {
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly))
    return QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
  QSvgGenerator generator;
  generator.setOutputDevice(&file);
  generator.setSize(QSize(widthPx, heightPx));
  generator.setViewBox(QRect(0, 0, widthPx, heightPx));
  generator.setTitle(QFileInfo(path).completeBaseName());
  generator.setDescription(QStringLiteral("Positioner Studio plot"));
  QCPPainter painter;
  if (!painter.begin(&generator)) {
    file.cancelWriting();
    return QStringLiteral("cannot write %1: the SVG generator did not start").arg(path);
  }
  plot.toPainter(&painter, widthPx, heightPx);
  painter.end();
  if (!file.commit()) return QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
  return {};
}

}  // namespace

QString exportPlot(QCustomPlot& plot, const QString& path, int widthPx, int heightPx) {
  if (path.isEmpty()) return QStringLiteral("no file name given for the plot");
  if (widthPx < 0 || heightPx < 0 || widthPx > 20000 || heightPx > 20000)
    return QStringLiteral("cannot write %1: size %2 × %3 px is out of range (0 to 20000)")
        .arg(path)
        .arg(widthPx)
        .arg(heightPx);
  const int w = widthPx > 0 ? widthPx : std::max(plot.width(), 1);
  const int h = heightPx > 0 ? heightPx : std::max(plot.height(), 1);
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == QLatin1String("png") || suffix == QLatin1String("pdf"))
    return writeThroughTemporary(plot, path, suffix, w, h);
  if (suffix == QLatin1String("svg")) return writeSvg(plot, path, w, h);
  return QStringLiteral("cannot write %1: unknown plot format \"%2\" (use .png, .pdf or .svg)")
      .arg(path, suffix.isEmpty() ? QStringLiteral("no suffix") : QLatin1Char('.') + suffix);
}

}  // namespace ps
