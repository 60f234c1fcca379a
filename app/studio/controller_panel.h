#pragma once
// Controller and tuning: the kind (standard, cascade, reset, switching robust/exact), its gains
// with Assumption 1 checked as the operator types, the reset PID's tunings of Table IV or custom
// F̂_s and δ, and when new gains take effect. Apply emits a spec that validated; while any field
// is refused the Apply button is off and a label says why, so nothing invalid leaves the panel.
#include <QWidget>
#include <optional>

#include "devices/formats/presets.h"
#include "session/session.h"

class QButtonGroup;
class QComboBox;
class QGroupBox;
class QLabel;
class QPushButton;

namespace ps {

class NumberField;

class ControllerPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ControllerPanel(const PresetCatalog& catalog, QWidget* parent = nullptr);

  void setSpec(const ControllerSpec& spec);  // shows a spec (e.g. a loaded configuration)
  // The spec the fields describe, or nullopt while a field is refused (problem() says why).
  [[nodiscard]] std::optional<ControllerSpec> spec() const;
  [[nodiscard]] QString problem() const;

  [[nodiscard]] GainsApply applyMode() const;
  void setApplyMode(GainsApply mode);

  // Selects the reset PID's custom tuning with this F̂_s, δ kept; the kind and the running
  // controller are left alone. False, nothing changed, when F̂_s is outside 0 … i_max.
  bool setResetStaticEstimate(double staticA);
  // F̂_s and δ as the reset fields show them, whatever the kind.
  [[nodiscard]] ResetParams resetFields() const;

 signals:
  void applyRequested(const ps::ControllerSpec& spec, ps::GainsApply mode);
  void changed();  // any field or choice changed (valid or not)

 private:
  [[nodiscard]] ControllerKind kind() const;
  [[nodiscard]] QWidget* buildPidGroup();
  [[nodiscard]] QWidget* buildCascadeGroup();
  [[nodiscard]] QWidget* buildResetGroup();
  [[nodiscard]] QWidget* buildApplyGroup();
  void showTuning(int tuning);
  void restoreTableDefaults();
  void revalidate();

  PresetCatalog m_catalog;
  QComboBox* m_kind = nullptr;
  QGroupBox* m_pidBox = nullptr;
  QGroupBox* m_cascadeBox = nullptr;
  QGroupBox* m_resetBox = nullptr;
  NumberField* m_kp = nullptr;
  NumberField* m_ki = nullptr;
  NumberField* m_kd = nullptr;
  NumberField* m_posKp = nullptr;
  NumberField* m_posKi = nullptr;
  NumberField* m_posKd = nullptr;
  NumberField* m_velKp = nullptr;
  NumberField* m_velKi = nullptr;
  NumberField* m_velKd = nullptr;
  QComboBox* m_tuning = nullptr;
  NumberField* m_staticEstimate = nullptr;
  NumberField* m_dwell = nullptr;
  QButtonGroup* m_applyMode = nullptr;
  QLabel* m_problem = nullptr;
  QPushButton* m_apply = nullptr;
};

}  // namespace ps
