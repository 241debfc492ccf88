#include "app/app_state.h"

#include "app/session.h"

namespace viewaware::app {
namespace {

constexpr const char* kPanelNames[kPanelCount] = {
    "dataset", "image", "scene3d", "solver", "energy", "residuals", "parameters",
    "calibration", "tour"};

}  // namespace

const char* ToString(Panel panel) { return kPanelNames[static_cast<int>(panel)]; }

bool PanelFromString(const std::string& name, Panel* panel) {
  for (int i = 0; i < kPanelCount; ++i) {
    if (name == kPanelNames[i]) {
      *panel = static_cast<Panel>(i);
      return true;
    }
  }
  return false;
}

std::string PanelNames() {
  std::string names;
  for (int i = 0; i < kPanelCount; ++i) names += (i ? ", " : "") + std::string(kPanelNames[i]);
  return names;
}

AppState::AppState() : demo_options(AppDemoOptions()) {
  stages[0].kind = StageKind::kCalibration;
  stages[1].kind = StageKind::kProxyFit;
}

AppState::~AppState() {
  for (StageSlot& slot : stages) {
    slot.runner.Cancel();
    slot.runner.Join();
  }
  if (demo_progress && demo_progress->thread.joinable()) demo_progress->thread.join();
}

}  // namespace viewaware::app
