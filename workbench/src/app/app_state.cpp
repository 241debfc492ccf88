#include "app/app_state.h"

#include <cassert>

#include "app/session.h"

namespace viewaware::app {

AppState::AppState() : demo_options(AppDemoOptions()) {
  for (const StageDescriptor& stage : Stages()) {
    auto slot = std::make_unique<StageSlot>();
    slot->stage = &stage;
    slot->data = stage.make_data();
    stages.push_back(std::move(slot));
  }
  active_stage = FirstStageTaking(StageInputKind::kImageObject).name;
  for (const PanelDescriptor& panel : Panels()) panels[panel.name].shown = panel.shown;
}

AppState::~AppState() {
  for (auto& slot : stages) {
    slot->runner.Cancel();
    slot->runner.Join();
  }
  if (demo_progress && demo_progress->thread.joinable()) demo_progress->thread.join();
}

const StageSlot& AppState::slot(const std::string& stage) const {
  for (const auto& slot : stages) {
    if (slot->name() == stage) return *slot;
  }
  assert(false && "AppState::slot: no stage of that name is registered (stage_registry.cpp)");
  return *stages.front();
}

StageSlot& AppState::slot(const std::string& stage) {
  return const_cast<StageSlot&>(static_cast<const AppState&>(*this).slot(stage));
}

bool AppState::shown(const std::string& panel) const {
  const auto it = panels.find(panel);
  return it != panels.end() && it->second.shown;
}

}  // namespace viewaware::app
