// The registered stages. A new stage: its stage_<name>.h/.cpp, and one line below.
#include <cstdio>

#include "app/app_state.h"
#include "app/stage_annotate.h"
#include "app/stage_calibration.h"
#include "app/stage_conjoin.h"
#include "app/stage_em.h"
#include "app/stage_proxy_fit.h"

namespace viewaware::app {

const std::vector<StageDescriptor>& Stages() {
  static const std::vector<StageDescriptor> stages = {
      AnnotateStage(),     // the annotation of a photo: polygons, the frame, lines, arcs
      CalibrationStage(),  // §3.2, App. A.1: the camera from the coordinate frame
      ProxyFitStage(),     // §3.2: structure-aware 3D proxy fitting
      ConjoinStage(),      // §3.3: compositing, the 3D conjoin of proxies from several images
      EmStage(),           // §4.1, App. A.2: the BN's MAP-EM per candidate structure, BIC search
  };
  return stages;
}

const StageDescriptor* FindStage(const std::string& name) {
  for (const StageDescriptor& stage : Stages()) {
    if (stage.name == name) return &stage;
  }
  return nullptr;
}

const StageDescriptor& FirstStageTaking(StageInputKind kind) {
  for (const StageDescriptor& stage : Stages()) {
    if (stage.input == kind) return stage;
  }
  return Stages().front();
}

std::string StageNames(const std::string& separator) {
  std::string names;
  for (const StageDescriptor& stage : Stages()) {
    names += (names.empty() ? "" : separator) + stage.name;
  }
  return names;
}

bool InputAvailable(const AppState& state, StageInputKind kind) {
  switch (kind) {
    case StageInputKind::kAnnotation:
      return state.annotation.has_value();
    case StageInputKind::kImageObject:
      return state.object.has_value();
    case StageInputKind::kCompositeSpec:
      return state.object && !state.dataset.empty();
    case StageInputKind::kDataset:
      return !state.dataset.empty();
  }
  return false;
}

std::string ClockFreeReport(const std::string& stage, const SolveSummary& s) {
  return s.BriefReport(stage, SolveSummary::ReportStyle::kClockFree);
}

}  // namespace viewaware::app
