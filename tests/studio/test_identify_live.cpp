// Experiment → Identify friction… "Run on: the rig the session drives": the studio on the
// simulated rig, unpaced and noise-free; the wizard hands the plan to the window's Session and
// shows the same analysis as the sim path, refuses while the motor is off (and never enables it),
// shows the session's refusal or early end with its reason, and Cancel ends it "cancelled".
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QtTest>
#include <memory>

#include "identification/identification.h"
#include "studio/identify_dialog.h"
#include "studio/identify_results_view.h"
#include "studio/main_window.h"
#include "studio/plant_panel.h"
#include "test_support.h"
#include "widget_support.h"

namespace {

using ps::test::child;
using ps::test::typeInto;

constexpr int kRunTimeoutMs = 60000;

struct Studio {
  std::unique_ptr<ps::MainWindow> window;
  ps::IdentifyDialog* dialog = nullptr;

  Studio() {
    ps::StudioOptions options;
    options.useSettings = false;
    options.pacing = ps::Pacing::kAsFastAsPossible;
    window = std::make_unique<ps::MainWindow>(options);
    window->show();
    auto* noise = child<QCheckBox>(window->plantPanel(), "encoderNoise");
    if (noise->isChecked()) noise->click();
    auto* drift = child<QCheckBox>(window->plantPanel(), "frictionDrift");
    if (drift->isChecked()) drift->click();
    auto* preset = child<QComboBox>(window->plantPanel(), "plantPreset");
    preset->setCurrentIndex(preset->findText("ideal-stribeck"));  // the wizard suite's preset
    child<QPushButton>(window->plantPanel(), "applyPlant")->click();
    window->findChild<QAction*>("identifyFrictionAction")->trigger();
    dialog = window->findChild<ps::IdentifyDialog*>();
    auto* runOn = child<QComboBox>(dialog, "identifyRunOn");
    runOn->setCurrentIndex(runOn->findText("the rig the session drives (real time)"));
  }
  [[nodiscard]] bool enabled() const {
    return window->session().status().rigState == ps::RigState::kEnabled;
  }
  void setSweep(const QString& list, const QString& settleS, const QString& windowS) {
    typeInto(child<QLineEdit>(dialog, "identifyVelocities"), list);
    typeInto(child<QLineEdit>(dialog, "settle time"), settleS);
    typeInto(child<QLineEdit>(dialog, "window"), windowS);
    typeInto(child<QLineEdit>(dialog, "window travel"), "0");
  }
  void clickRun() { child<QPushButton>(dialog, "identifyRun")->click(); }
  [[nodiscard]] QString status() const { return child<QLabel>(dialog, "identifyStatus")->text(); }
  [[nodiscard]] QString progress() const {
    return child<QProgressBar>(dialog, "identifyProgress")->format();
  }
};

// Enables the motor (as the Motion panel's button does) and waits for the loop to report it.
#define ENABLE(s)                                                             \
  do {                                                                        \
    (s).window->session().enable();                                           \
    QTRY_VERIFY_WITH_TIMEOUT((s).enabled(), kRunTimeoutMs);                   \
    QTRY_VERIFY((s).window->lastStatus().rigState == ps::RigState::kEnabled); \
  } while (false)

// A sweep long enough to be caught running: 2 × (3600 s settle + 3600 s window) at 0.0005 deg/s.
const QString kLongList = "0.0005,-0.0005";

}  // namespace

class TestIdentifyLive : public QObject {
  Q_OBJECT

 private slots:
  void runOnTheSessionShowsTheSimPathsAnalysis() {
    Studio s;
    ENABLE(s);
    s.setSweep("0.03,-0.03,0.05,-0.05,0.08,-0.08,0.12,-0.12,0.2,-0.2,0.5,-0.5", "1", "3");
    QSignalSpy finished(s.dialog, &ps::IdentifyDialog::finished);
    s.clickRun();
    QVERIFY(s.dialog->isRunning());
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kRunTimeoutMs);
    const ps::IdentifyOutcome* outcome = s.dialog->outcome();
    QVERIFY2(outcome, qPrintable(s.status()));
    QCOMPARE(outcome->endReason, QStringLiteral("completed"));
    QCOMPARE(outcome->points.size(), std::size_t{12});
    QVERIFY(!outcome->setup.serial);  // the session's rig here is the simulated one
    // The same analysis as the sim path, of the points the loop recorded.
    const ps::SweepAnalysis again = ps::analyzeSweep(outcome->points);
    QCOMPARE(outcome->analysis.fit.ok, again.fit.ok);
    auto* table = child<QTableWidget>(s.dialog, "identifyParameters");
    using V = ps::IdentifyResultsView;
    QVERIFY2(again.fit.ok, again.fit.error.c_str());  // noise-free ideal-stribeck: accepted
    for (int r = 0; r < ps::kFrictionParameterCount; ++r)
      QCOMPARE(table->item(r, V::kValue)->data(Qt::UserRole).toDouble(),
               again.fit.parameters[static_cast<std::size_t>(r)].value);
    QVERIFY(s.status().startsWith("Identified from 12 points."));
    QVERIFY(child<QPushButton>(s.dialog, "identifyApplyReset")->isEnabled());
    QVERIFY(child<QPushButton>(s.dialog, "identifyExportJson")->isEnabled());
    QCOMPARE(s.progress(), QStringLiteral("12 points done"));
    // After the sweep the loop holds the shaft with the motor still on.
    QVERIFY(s.enabled());
  }

  void seedAppliesToTheSimulatedRigOnly() {
    Studio s;
    auto* seed = child<QSpinBox>(s.dialog, "identifySeed");
    QVERIFY(!seed->isEnabled());  // the session's rig: its own seed
    QVERIFY(seed->toolTip().contains("own seed"));
    auto* runOn = child<QComboBox>(s.dialog, "identifyRunOn");
    runOn->setCurrentIndex(runOn->findText("simulated rig (unpaced)"));
    QVERIFY(seed->isEnabled());
  }

  void refusedWhileTheMotorIsOff() {
    Studio s;
    QTRY_VERIFY(s.window->session().status().rigState == ps::RigState::kDisabled);
    s.setSweep("0.05,-0.05", "1", "2");
    QSignalSpy messages(s.dialog, &ps::IdentifyDialog::message);
    const QString why = s.dialog->run();
    QVERIFY2(why.contains("the motor is off"), qPrintable(why));
    QVERIFY(!s.dialog->isRunning());
    QVERIFY(s.status().contains("enable it in the Motion panel first"));
    QVERIFY(child<QLabel>(s.dialog, "identifyRig")->text().contains("motor off"));
    QCOMPARE(messages.count(), 1);
    QTest::qWait(200);  // nothing enabled the motor behind the operator's back
    QCOMPARE(s.window->session().status().rigState, ps::RigState::kDisabled);
    QVERIFY(!s.window->session().status().sweep.active);
  }

  void cancelEndsItCancelled() {
    Studio s;
    ENABLE(s);
    s.setSweep(kLongList, "3600", "3600");
    QSignalSpy finished(s.dialog, &ps::IdentifyDialog::finished);
    QCOMPARE(s.dialog->run(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(s.window->session().status().sweep.active, kRunTimeoutMs);
    QVERIFY(child<QPushButton>(s.dialog, "identifyCancel")->isEnabled());
    child<QPushButton>(s.dialog, "identifyCancel")->click();
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kRunTimeoutMs);
    QVERIFY(!s.dialog->isRunning());
    QCOMPARE(s.dialog->outcome(), nullptr);
    QCOMPARE(s.progress(), QStringLiteral("cancelled"));
    QVERIFY2(s.status().startsWith("Cancelled after"), qPrintable(s.status()));
    QVERIFY(!child<QPushButton>(s.dialog, "identifyExportCsv")->isEnabled());
  }

  void disablingEndsItWithItsReason() {
    Studio s;
    ENABLE(s);
    s.setSweep(kLongList, "3600", "3600");
    QSignalSpy finished(s.dialog, &ps::IdentifyDialog::finished);
    QCOMPARE(s.dialog->run(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(s.window->session().status().sweep.active, kRunTimeoutMs);
    s.window->session().disable();
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kRunTimeoutMs);
    QCOMPARE(s.dialog->outcome(), nullptr);
    QCOMPARE(s.progress(), QStringLiteral("motor disabled"));
    QVERIFY2(s.status().contains("(motor disabled): nothing was fitted."), qPrintable(s.status()));
  }

  void theSessionsRefusalIsShown() {
    Studio s;
    ENABLE(s);
    // 0.2 deg/s for 60 s each way leaves the ±10° soft limits: the loop refuses the plan.
    s.setSweep("0.2,-0.2", "30", "30");
    QSignalSpy finished(s.dialog, &ps::IdentifyDialog::finished);
    QCOMPARE(s.dialog->run(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, kRunTimeoutMs);
    QCOMPARE(s.dialog->outcome(), nullptr);
    QVERIFY2(s.status().contains("sweep refused: its path"), qPrintable(s.status()));
    QVERIFY(s.status().contains("after 0 of 2 points"));
    QVERIFY(s.enabled());
  }
};

QTEST_MAIN(TestIdentifyLive)
#include "test_identify_live.moc"
