// What the rig's PC sees of an installed studio (docs/architecture.md, "Installation, packaging
// and versions"): the version line every binary prints, Help → About with the version, the paper
// and the library versions, the application icon, and the Devices dock's port list with the
// udev rule's stable names first (docs/serial-usage.md).
#include <QAction>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QTemporaryDir>
#include <QtTest>
#include <memory>

#include "studio/about_dialog.h"
#include "studio/app_icon.h"
#include "studio/main_window.h"
#include "studio/port_list.h"
#include "version/version.h"
#include "widget_support.h"

namespace {

using ps::test::child;

class TestAboutPorts : public QObject {
  Q_OBJECT

 private slots:
  void versionLineNamesProgramVersionAndCommit() {
    const std::string line = ps::versionLine("positioner-cli");
    const std::string expected = std::string("positioner-cli ") + ps::projectVersion();
    QVERIFY(line.rfind(expected, 0) == 0);
    QVERIFY(line.back() == '\n');
    const std::string commit = ps::gitCommit();
    if (commit.empty())
      QCOMPARE(line, expected + "\n");
    else
      QCOMPARE(line, expected + " (git " + commit + ")\n");
  }

  void aboutBoxShowsVersionPaperLicenceAndLibraries() {
    ps::StudioOptions options;
    options.useSettings = false;
    ps::MainWindow window(options);
    window.show();
    child<QAction>(&window, "aboutAction")->trigger();
    auto* dialog = window.findChild<ps::AboutDialog*>();
    QVERIFY(dialog);
    QVERIFY(dialog->isVisible());
    const QString text = child<QLabel>(dialog, "aboutText")->text();
    QVERIFY(text.contains(QString::fromStdString(ps::versionText()).toHtmlEscaped()));
    QVERIFY(text.contains(QStringLiteral("Lorigiola")));
    QVERIFY(text.contains(QStringLiteral("Switching PID strategy for Positioning Systems")));
    QVERIFY(text.contains(QStringLiteral("GPL-3.0-or-later")));
    QVERIFY(text.contains(QStringLiteral("Qt ") + QString::fromLatin1(qVersion())));
    QVERIFY(text.contains(QStringLiteral("QCustomPlot 2.")));
    QVERIFY(text.contains(QStringLiteral("Eigen 3.")));
    QCOMPARE(window.showAbout(), dialog);  // one box, kept
  }

  void iconRendersAtEverySize() {
    for (const int size : ps::kAppIconSizes) {
      const QImage image = ps::renderAppIcon(size);
      QCOMPARE(image.size(), QSize(size, size));
      QVERIFY(image.pixelColor(size / 2, size / 2).alpha() > 0);  // drawn, not blank
      QCOMPARE(image.pixelColor(0, 0).alpha(), 0);                // rounded corner
    }
    QCOMPARE(ps::appIcon().availableSizes().size(), qsizetype(ps::kAppIconSizes.size()));
  }

  // Without the rule's links the found ports keep their order and labels.
  void portListWithoutStableNames() {
    QTemporaryDir dev;
    const QList<ps::PortChoice> choices = ps::portChoices(
        {{"/dev/ttyACM0", "STM32 Virtual ComPort"}, {"/dev/ttyUSB0", ""}}, dev.path());
    QCOMPARE(choices.size(), 2);
    QCOMPARE(choices[0].location, QStringLiteral("/dev/ttyACM0"));
    QCOMPARE(choices[0].label, QStringLiteral("/dev/ttyACM0 — STM32 Virtual ComPort"));
    QCOMPARE(choices[1].label, QStringLiteral("/dev/ttyUSB0"));
    QVERIFY(choices[0].role == ps::PortRole::kNone);
  }

  // The links first (drive, then encoder), each naming the tty it points to; a dangling link is
  // left out.
  void portListStableNamesFirst() {
    QTemporaryDir dev;
    const QDir d(dev.path());
    for (const char* tty : {"ttyUSB3", "ttyACM1"}) {
      QFile f(d.filePath(QString::fromLatin1(tty)));
      QVERIFY(f.open(QIODevice::WriteOnly));
    }
    QVERIFY(QFile::link(d.filePath("ttyACM1"), d.filePath(ps::kEncoderLinkName)));
    QVERIFY(QFile::link(d.filePath("ttyUSB3"), d.filePath(ps::kDriveLinkName)));
    QList<ps::PortChoice> choices = ps::portChoices({{"/dev/ttyS0", "ttyS0"}}, dev.path());
    QCOMPARE(choices.size(), 3);
    QCOMPARE(choices[0].location, d.filePath(ps::kDriveLinkName));
    QCOMPARE(choices[0].label, d.filePath(ps::kDriveLinkName) + QStringLiteral(" → ") +
                                   QFileInfo(d.filePath("ttyUSB3")).canonicalFilePath());
    QVERIFY(choices[0].role == ps::PortRole::kDrive);
    QCOMPARE(choices[1].location, d.filePath(ps::kEncoderLinkName));
    QVERIFY(choices[1].role == ps::PortRole::kEncoder);
    QCOMPARE(choices[2].location, QStringLiteral("/dev/ttyS0"));

    QVERIFY(QFile::remove(d.filePath("ttyUSB3")));  // the drive's adapter unplugged
    choices = ps::portChoices({}, dev.path());
    QCOMPARE(choices.size(), 1);
    QVERIFY(choices[0].role == ps::PortRole::kEncoder);
  }
};

}  // namespace

QTEST_MAIN(TestAboutPorts)
#include "test_about_ports.moc"
