// The proxy-fitting stage (§3.2, structure-aware 3D proxy fitting): one cuboid per
// component, lifted from its silhouette's hexagon, then E = wf Efitting + wu Eunary +
// wp Epair minimised over centres and log sizes (FitProxies). Input: the open image object,
// its category spec and the calibrated camera. Applies: the initial cuboids the views show
// until a trace gives cuboids. Adds the cuboid table of the Parameters tab and the script
// action "weights" (weights and constraint toggles).
#pragma once

#include <string>
#include <vector>

#include "app/stage.h"
#include "app/stage_calibration.h"

#include "viewaware/proxies.h"
#include "viewaware/trace.h"

namespace viewaware::app {

constexpr char kProxyFitStage[] = "proxy_fit";

StageDescriptor ProxyFitStage();

struct ProxyFitOutput : StageOutput {
  std::vector<ProxyInit> init;  // how each initial cuboid was lifted
  std::vector<Cuboid> initial;  // the initial cuboids
  std::vector<Cuboid> proxies;  // the result (when usable)
  bool stopped = false;         // Cancel ended it: apply keeps the last finished fit
};

// The stage's state in its slot.
struct ProxyFitData : StageData {
  ProxyFitOptions options;              // spec / initial / observers are set by the stage
  std::vector<Cuboid> initial_cuboids;  // of the last finished solve, until reset
  FinishedSolve finished;               // what a cancelled fit leaves on screen
  // The Parameters tab's cuboid table last frame: scrolled sideways (its columns' widest words
  // wider than the inspector), else every column in view.
  bool cuboid_table_scrolls = false;
};

ProxyFitData& ProxyFitState(AppState* state);
const ProxyFitData& ProxyFitState(const AppState& state);
// wf, wu, wp as the paper gives them (0.03, 10, 3) and every constraint on.
void ResetToPaperWeights(AppState* state);
// The last finished fit's output (a cancelled one's predecessor), or null.
const ProxyFitOutput* ProxyFitResult(const AppState& state);

// The cuboids of a proxy_fit trace at an iteration (parameters decoded by the labels
// "cx".."log_sz"); empty when the trace holds none.
std::vector<Cuboid> CuboidsAt(const Trace& trace, int iteration);

}  // namespace viewaware::app
