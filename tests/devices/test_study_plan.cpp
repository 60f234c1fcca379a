// Study plan files: a plan survives a round trip, and a bad plan is refused with its key named.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include "devices/formats/presets.h"
#include "devices/formats/study_plan.h"

using namespace ps;

class StudyPlanFiles : public QObject {
  Q_OBJECT

 private:
  PresetCatalog m_catalog;

  [[nodiscard]] static QJsonObject goodPlan() {
    return QJsonDocument::fromJson(R"({
      "format": "positioner-study-plan", "version": 1, "plant": "paper-rig",
      "controllers": [{"kind": "switching"}, {"kind": "reset", "reset_tuning": 2},
                      {"kind": "pid", "gains": {"kp": 30, "ki": 4.5, "kd": 0.25}}],
      "payloads_nm": [411.85, 200],
      "starts": {"from_deg": -0.05, "to_deg": 0.05, "count": 16},
      "seeds": {"first": 1, "last": 3},
      "duration_s": 150,
      "grid": {"rows": {"gain": "kp", "values": [20, 25]},
               "columns": {"gain": "kd", "values": [0.1, 0.2, 0.3]}}
    })")
        .object();
  }

  [[nodiscard]] QString refusal(const QJsonObject& plan) const {
    const StudyPlanLoad load = studyPlanFromJson(QJsonDocument(plan).toJson(), m_catalog);
    return load.plan ? QString() : load.error;
  }

 private slots:
  void initTestCase() {
    const PresetLoadResult presets = loadBuiltinPresets();
    QVERIFY2(presets.error.isEmpty(), qPrintable(presets.error));
    m_catalog = presets.catalog;
  }

  void readsAPlanWithCatalogDefaults() {
    const StudyPlanLoad load = studyPlanFromJson(QJsonDocument(goodPlan()).toJson(), m_catalog);
    QVERIFY2(load.plan, qPrintable(load.error));
    const StudyPlan& plan = *load.plan;
    QCOMPARE(plan.controllers.size(), std::size_t{3});
    QCOMPARE(plan.controllers[0].kind, ControllerKind::kSwitching);
    QCOMPARE(plan.controllers[0].gains.kp, m_catalog.gains.kp);
    QCOMPARE(plan.controllers[1].resetTuning, 2);
    QCOMPARE(plan.controllers[1].reset.dwellTimeS, m_catalog.resetTunings.at(2).dwellTimeS);
    QCOMPARE(plan.controllers[2].gains.kd, 0.25);
    QCOMPARE(plan.payloadsNm, (std::vector<double>{411.85, 200.0}));
    QCOMPARE(plan.startRange->count, 16);
    QCOMPARE(plan.lastSeed, std::uint64_t{3});
    QCOMPARE(plan.grid->columns.gain, std::size_t{2});
    QCOMPARE(plan.resolvedStartsDeg().size(), std::size_t{16});
    QCOMPARE(plan.grid->rows.values, (std::vector<double>{20.0, 25.0}));
  }

  void roundTrips() {
    const StudyPlan first = *studyPlanFromJson(QJsonDocument(goodPlan()).toJson(), m_catalog).plan;
    const QByteArray written = studyPlanToJson(first);
    const StudyPlanLoad again = studyPlanFromJson(written, m_catalog);
    QVERIFY2(again.plan, qPrintable(again.error));
    QCOMPARE(studyPlanToJson(*again.plan), written);
    QCOMPARE(again.plan->controllers[2].gains.kp, 30.0);
    QCOMPARE(again.plan->controllers[1].reset.staticFrictionEstimateA,
             first.controllers[1].reset.staticFrictionEstimateA);

    StudyPlan listed = first;
    listed.startRange.reset();
    listed.startsDeg = {-0.1, 0.1 / 3.0};
    listed.grid.reset();
    const StudyPlanLoad back = studyPlanFromJson(studyPlanToJson(listed), m_catalog);
    QVERIFY2(back.plan, qPrintable(back.error));
    QCOMPARE(back.plan->startsDeg, listed.startsDeg);
    QVERIFY(!back.plan->grid);
  }

  void refusesBadPlansNamingTheKey_data() {
    QTest::addColumn<QString>("key");
    QTest::addColumn<QJsonValue>("value");
    QTest::addColumn<QString>("error");
    QTest::newRow("unknown key") << "threads" << QJsonValue(4) << "threads: unknown key";
    QTest::newRow("missing key") << "duration_s" << QJsonValue(QJsonValue::Undefined)
                                 << "duration_s: missing";
    QTest::newRow("empty controllers") << "controllers" << QJsonValue(QJsonArray{})
                                       << "controllers: must list at least one controller";
    QTest::newRow("unknown controller")
        << "controllers" << QJsonValue(QJsonArray{QJsonObject{{"kind", "bang-bang"}}})
        << "controllers[0].kind: unknown controller 'bang-bang'";
    QTest::newRow("bad start range")
        << "starts" << QJsonValue(QJsonObject{{"from_deg", 0.05}, {"to_deg", -0.05}, {"count", 16}})
        << "starts.to_deg: must be above from_deg";
    QTest::newRow("start count") << "starts"
                                 << QJsonValue(QJsonObject{
                                        {"from_deg", -0.05}, {"to_deg", 0.05}, {"count", 1}})
                                 << "starts.count: must be an integer 2..100000";
    QTest::newRow("bad seeds") << "seeds" << QJsonValue(QJsonObject{{"first", 3}, {"last", 1}})
                               << "seeds.last: must be at least first";
    QTest::newRow("fractional seed")
        << "seeds" << QJsonValue(QJsonObject{{"first", 1.5}, {"last", 3}})
        << "seeds.first: must be an integer";
    QTest::newRow("grid on an unknown gain")
        << "grid"
        << QJsonValue(
               QJsonObject{{"rows", QJsonObject{{"gain", "kq"}, {"values", QJsonArray{1}}}},
                           {"columns", QJsonObject{{"gain", "kd"}, {"values", QJsonArray{1}}}}})
        << "grid.rows.gain: unknown gain 'kq'";
    QTest::newRow("empty grid axis")
        << "grid"
        << QJsonValue(
               QJsonObject{{"rows", QJsonObject{{"gain", "kp"}, {"values", QJsonArray{}}}},
                           {"columns", QJsonObject{{"gain", "kd"}, {"values", QJsonArray{1}}}}})
        << "grid.rows.values: must list at least one value";
    QTest::newRow("payload") << "payloads_nm" << QJsonValue(QJsonArray{411.85, -1})
                             << "payloads_nm[1]: must be > 0";
    QTest::newRow("format") << "format" << QJsonValue("positioner-plan") << "format: must be";
  }

  void refusesBadPlansNamingTheKey() {
    QFETCH(QString, key);
    QFETCH(QJsonValue, value);
    QFETCH(QString, error);
    QJsonObject plan = goodPlan();
    if (value.isUndefined())
      plan.remove(key);
    else
      plan[key] = value;
    const QString why = refusal(plan);
    QVERIFY2(why.startsWith(error), qPrintable(why));
  }

  void fileErrorsNameThePath() {
    const StudyPlanLoad load =
        loadStudyPlanFile(QStringLiteral("/nonexistent/plan.json"), m_catalog);
    QVERIFY(!load.plan);
    QVERIFY2(load.error.startsWith(QStringLiteral("/nonexistent/plan.json: ")),
             qPrintable(load.error));
  }
};

QTEST_GUILESS_MAIN(StudyPlanFiles)
#include "test_study_plan.moc"
