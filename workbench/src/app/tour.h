// The guided tour: calibration -> initial cuboids -> structure-aware fit, one screen per
// step, each naming the energy term or constraint at work and the paper's section or
// equation. The steps ship as workbench/tours/tour.json (compiled in); each holds script
// actions (script.h) that set the screen up, so `workbench --tour` (Next / Back) and
// `workbench --headless --tour --out DIR` (one PNG per step) show the same screens.
#pragma once

#include <string>
#include <vector>

#include "app/app_state.h"
#include "app/script.h"

namespace viewaware::app {

const std::string& EmbeddedTourJson();  // generated from workbench/tours/tour.json

// {"steps": [{"title", "text", "reference", "capture", "actions": [...]}]}. Throws
// InputError naming the step and field.
std::vector<TourStep> ParseTour(const std::string& json_text, const std::string& origin);

// Loads the embedded tour, resets the weights to the paper's, shows its panel and applies
// step 0.
void StartTour(AppState* state);
// Shows step `index` (its actions are the caller's business: a script or PollTour).
void ShowTourStep(AppState* state, int index);
// Hides the tour and clears what its steps highlighted (bar, component).
void EndTour(AppState* state);
// GUI: when Next / Back changed the step, queues that step's actions.
void PollTour(AppState* state);
// The headless tour: per step, tour_step + its actions + a capture of the whole UI.
Script TourScript();

}  // namespace viewaware::app
