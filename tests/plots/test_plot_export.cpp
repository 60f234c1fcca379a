// exportPlot: PNG, PDF and SVG files that are really images of the plot, and refusals that
// leave no file behind.
#include <qcustomplot.h>

#include <QDir>
#include <QImage>
#include <QTemporaryDir>
#include <QXmlStreamReader>
#include <QtTest>
#include <cmath>

#include "plots/plot_export.h"
#include "plots/run_plot.h"
#include "test_support.h"

namespace {

std::vector<ps::Sample> decayingRun() {
  std::vector<ps::Sample> log;
  for (int i = 0; i < 3000; ++i) {
    ps::Sample s{};
    s.tS = i * 0.01;
    s.thetaMeasDeg = 0.01 * std::exp(-0.2 * s.tS) * std::cos(s.tS);
    s.phiA = 0.5 * std::exp(-0.2 * s.tS);
    log.push_back(s);
  }
  return log;
}

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

}  // namespace

class TestPlotExport : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_dir;
  QCustomPlot m_plot;
  [[nodiscard]] QString path(const QString& name) const { return m_dir.filePath(name); }
  [[nodiscard]] QStringList entries() const {
    return QDir(m_dir.path()).entryList(QDir::Files | QDir::Hidden | QDir::NoDotAndDotDot);
  }

 private slots:
  void initTestCase() {
    QVERIFY(m_dir.isValid());
    m_plot.resize(800, 450);
    ps::RunPlotStyle style;
    style.title = QStringLiteral("export test");
    ps::plotRun(m_plot, decayingRun(), style);
  }

  void pngIsNotBlank() {
    const QString file = path(QStringLiteral("plot.png"));
    QCOMPARE(ps::exportPlot(m_plot, file, 800, 450), QString());
    QImage image(file);
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), QSize(800, 450));
    const QRgb background = image.pixel(0, 0);
    int drawn = 0;
    int blue = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        if (image.pixel(x, y) != background) ++drawn;
        if (c.blue() > 150 && c.red() < 100) ++blue;  // the θ trace
      }
    QVERIFY2(drawn > image.width() * image.height() / 50, qPrintable(QString::number(drawn)));
    QVERIFY2(blue > 200, qPrintable(QString::number(blue)));
  }

  void pdfIsAPdf() {
    const QString file = path(QStringLiteral("plot.pdf"));
    QCOMPARE(ps::exportPlot(m_plot, file), QString());
    const QByteArray bytes = readAll(file);
    QVERIFY(bytes.size() > 1000);
    QVERIFY(bytes.startsWith("%PDF-"));
    QVERIFY(bytes.contains("%%EOF"));
  }

  void svgParsesWithAnSvgRoot() {
    const QString file = path(QStringLiteral("plot.svg"));
    QCOMPARE(ps::exportPlot(m_plot, file, 640, 360), QString());
    const QByteArray bytes = readAll(file);
    QVERIFY(bytes.size() > 1000);
    QXmlStreamReader xml(bytes);
    QString root;
    int elements = 0;
    while (!xml.atEnd()) {
      if (xml.readNext() == QXmlStreamReader::StartElement) {
        if (root.isEmpty()) root = xml.name().toString();
        ++elements;
      }
    }
    QVERIFY2(!xml.hasError(), qPrintable(xml.errorString()));
    QCOMPARE(root, QStringLiteral("svg"));
    QVERIFY(elements > 20);
    QVERIFY(bytes.contains("640"));
  }

  void existingFileIsReplaced() {
    const QString file = path(QStringLiteral("again.png"));
    {
      QFile f(file);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("old");
    }
    QCOMPARE(ps::exportPlot(m_plot, file, 300, 200), QString());
    QCOMPARE(QImage(file).size(), QSize(300, 200));
    QVERIFY(!entries().join(',').contains(QStringLiteral(".again.png.")));  // no temporary
  }

  void refusals_data() {
    QTest::addColumn<QString>("name");
    QTest::addColumn<QString>("fragment");
    QTest::newRow("unknown suffix") << QStringLiteral("plot.bmp") << QStringLiteral(".bmp");
    QTest::newRow("no suffix") << QStringLiteral("plot") << QStringLiteral("no suffix");
    QTest::newRow("missing directory png")
        << QStringLiteral("no/such/dir/plot.png") << QStringLiteral("cannot write");
    QTest::newRow("missing directory pdf")
        << QStringLiteral("no/such/dir/plot.pdf") << QStringLiteral("cannot write");
    QTest::newRow("missing directory svg")
        << QStringLiteral("no/such/dir/plot.svg") << QStringLiteral("cannot write");
  }
  void refusals() {
    QFETCH(QString, name);
    QFETCH(QString, fragment);
    const QStringList before = entries();
    const QString error = ps::exportPlot(m_plot, path(name));
    QVERIFY(error.contains(fragment));
    QVERIFY(error.contains(name));
    QVERIFY(!QFileInfo::exists(path(name)));
    QCOMPARE(entries(), before);
  }

  void unwritableDirectoryLeavesNothing() {
    // procfs refuses new files even to root.
    for (const char* suffix : {"png", "pdf", "svg"}) {
      const QString file = QStringLiteral("/proc/plot.") + QLatin1String(suffix);
      QVERIFY(!ps::exportPlot(m_plot, file).isEmpty());
      QVERIFY(!QFileInfo::exists(file));
    }
  }

  void badSizeIsRefused() {
    const QString file = path(QStringLiteral("huge.png"));
    QVERIFY(ps::exportPlot(m_plot, file, -5, 100).contains(QStringLiteral("out of range")));
    QVERIFY(!QFileInfo::exists(file));
  }
};

QTEST_MAIN(TestPlotExport)
#include "test_plot_export.moc"
