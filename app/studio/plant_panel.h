#pragma once
// Plant and payload of the simulated rig: the plant preset of the catalog and its main
// parameters, the payload (presets of Fig. 10 or custom Nm), the gravity compensation, the
// initial angle, encoder noise and the seed. It builds the scenario the way positioner-cli does
// (ps::makeScenario on the catalog's paper setup, the payload mapped by the catalog's
// calibration), so the GUI and the CLI run the same plant for the same choices.
#include <QWidget>
#include <array>
#include <optional>

#include "devices/formats/presets.h"
#include "experiment/param_schema.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace ps {

class NumberField;

class PlantPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlantPanel(const PresetCatalog& catalog, QWidget* parent = nullptr);

  // The scenario for a controller, or nullopt while a field or the result is refused.
  [[nodiscard]] std::optional<Scenario> scenario(const ControllerSpec& controller) const;
  // Why the plant side is refused ("" when fine); scenario() also refuses an invalid controller.
  [[nodiscard]] QString problem() const;
  void setScenario(const Scenario& scenario);  // shows the plant side of a scenario

  void setNoiseEnabled(bool enabled);
  // What the Apply button does, for a caller that set the fields (the identification wizard):
  // emits applyRequested, which MainWindow answers by restarting the rig.
  void requestApply() { emit applyRequested(); }

 signals:
  void applyRequested();  // the operator asked to restart the rig with these settings
  void changed();

 private:
  [[nodiscard]] QWidget* buildPlantGroup();
  [[nodiscard]] QWidget* buildLoadGroup();
  void showPreset(const QString& name);
  void showPlant(const PlantParams& plant);
  [[nodiscard]] std::optional<double> payloadNm() const;
  [[nodiscard]] QString fieldProblem() const;
  [[nodiscard]] Scenario build(const ControllerSpec& controller) const;  // fields must be valid
  void revalidate();

  PresetCatalog m_catalog;
  QComboBox* m_preset = nullptr;
  QLabel* m_presetText = nullptr;
  NumberField* m_inertia = nullptr;
  std::array<NumberField*, kFrictionFields.size()> m_friction{};  // in kFrictionFields' order
  QCheckBox* m_vibration = nullptr;
  QCheckBox* m_drift = nullptr;
  QComboBox* m_payload = nullptr;
  NumberField* m_customPayload = nullptr;
  NumberField* m_compensation = nullptr;
  NumberField* m_theta0 = nullptr;
  QCheckBox* m_noise = nullptr;
  QSpinBox* m_seed = nullptr;
  QLabel* m_problem = nullptr;
  QPushButton* m_apply = nullptr;
};

}  // namespace ps
