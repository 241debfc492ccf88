// The Bayesian network stage (§4.1, App. A.2; registered as "em"): MAP-EM of every candidate
// structure of the BIC search, on a dataset rather than one image.
//
// Input: a model file (`workbench MODEL.json`, or the open action) or, without one, the
// category folder of the open dataset image. Run re-trains on the stage worker, with the
// runner's progress (the live candidate's EM in the energy plot) and Cancel (the search stops
// at the candidate being replayed; a cancelled search never replaces a finished network: with
// none shown, its best so far is shown marked "cancelled", without a gallery). Run on a
// network already searched from the same inputs (EmInputKey: file or folder, category, seed,
// restarts, max |R|, max |S|) does nothing but say so; "Re-run search" (the solver panel, the
// script action bn's rerun_search) runs anyway:
// - a model file: the structure search again on the file's own training features (its
//   "training"), so nothing is re-fitted: the curves of every candidate in ~0.1 s for the 42
//   demo chairs (the file holds the search's J, not the EM iterations). Seed and restarts are
//   the solver panel's (train's defaults: seed 1, 4 restarts): with those the chosen structure
//   is the file's.
// - a folder: LoadTrainingObjects (calibrate and fit every annotation, as `viewaware train`),
//   ExtractFeatures, then the search.
// Why not a --trace file: the traces alone hold neither the features nor the model, so the
// posterior, the CPTs and the gallery would still need the model file; re-training from the
// file's features costs a tenth of a second and gives exactly those traces.
//
// While it is the active stage: the image view shows the EM objective ln P(O|theta) +
// ln P(theta) per iteration of every candidate (one curve each, the iteration cursor shared
// with the energy plot and the scrubber, which show the selected candidate's trace; beside
// it the list of every candidate, its colour, J and structure: hovering a row lights its
// curve, hovering a curve its row, a click selects) above J
// per candidate as bars, the chosen one marked (click a bar or a curve to select that
// candidate); the 3D view shows the posterior P(R | O_k) and P(S_l | O_k) per training image
// as a heat map (hover a row: that image). Inspector tabs: "gallery" (the most probable
// connected component sets, composited on a worker with progress, with their probabilities
// and a viewpoint selector; click one to open it in the compose stage) and "cpts".
// Script actions: "bn" (candidate, hover_image, highlight, rerun_search), "gallery" (viewpoint, count),
// "gallery_open" (index).
//
// The trained network is a document of its own: browsing the dataset's images (which resets
// every stage) keeps it; Reset puts the selected candidate's trace back in the slot.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/stage.h"

#include "viewaware/compose.h"
#include "viewaware/synthesis.h"
#include "viewaware/trace.h"
#include "viewaware/viz/plot.h"

namespace viewaware::app {

constexpr char kEmStage[] = "em";

StageDescriptor EmStage();

// One trained network: what the BN views show.
struct BnResult {
  std::string model_path;  // the model file; for a folder, "<dir>/workbench.model.json"
  BnModelFile file;        // model, training features (sources resolved), search
  std::vector<Trace> traces;  // one em run per candidate, in file.search.candidates order
  BnPosterior posterior;      // of file.model on file.data
  std::vector<std::string> warnings;  // images left out of a folder's training
  std::string input_key;  // what it was searched from (EmInputKey); "" = the file's own search
  // Cancel stopped the search: the best structure so far, not the search's choice.
  bool cancelled() const { return file.search.termination == Termination::kUserStop; }
};

struct EmOutput : StageOutput {
  std::shared_ptr<const BnResult> result;  // null when the input was bad or nothing was fitted
  bool cancelled = false;                  // the search (or the folder's fit) was stopped by Cancel
  int candidates = 0;                      // fitted before it ended
  std::string fit_cancelled;  // Cancel came while the folder's annotations were fitted: why
};

// One synthesised object of the gallery.
struct GalleryItem {
  ComponentSet set;
  ComposeSpec spec;  // SynthesisComposeSpec of the set
  Image composite;   // empty when it did not compose
  std::string error;
};

// The gallery's compositing, on its own thread (window) or at once (headless).
struct GalleryJob {
  std::atomic<int> done{0}, total{0};
  std::atomic<bool> running{false}, cancel{false};
  std::atomic<bool> cancelled{false};  // Cancel stopped it: `items` holds the `done` composited
  std::mutex mutex;
  std::vector<GalleryItem> items;  // filled by the thread, taken by PollGallery
  std::string error;               // the enumeration's
  std::thread thread;
  ~GalleryJob();
};

// The stage's state in its slot.
struct EmData : StageData {
  StructureSearchOptions options;  // em.seed, em.restarts; observers are set by the stage
  std::string model_path;          // the opened model file ("" = train on the open folder)
  std::shared_ptr<const BnResult> result;  // the network shown (survives stage resets)
  int candidate = -1;                      // the selected candidate (its trace in the slot)
  int hovered_image = -1;   // heat map row under the mouse this frame
  int forced_image = -1;    // set by a script: shown as hovered
  viz::LinePlotState curves_plot;
  // What the views drew last frame (for tests).
  int drawn_curves = 0, drawn_bars = 0, drawn_chosen_bar = -1, drawn_rows = 0;
  // The gallery.
  int viewpoint = -1;     // -1: V enumerated with P(V); else fixed
  int gallery_count = 8;  // the N most probable connected sets
  std::vector<GalleryItem> gallery;
  bool gallery_cancelled = false;  // stopped: `gallery` holds the first of gallery_requested
  int gallery_requested = 0;       // the connected sets the last gallery set out to composite
  std::string gallery_error;
  std::uint64_t gallery_version = 0;  // increments with every new gallery (texture keys)
  std::unique_ptr<GalleryJob> job;
  std::shared_ptr<SourceCache> cache = std::make_shared<SourceCache>();  // the job's only
  bool tabs_offered = false;  // its inspector tabs were shown once
  std::string search_note;    // why the shown network is not the last Run's (a cancel), or ""
  bool force_search = false;  // "Re-run search": Run even when the network is up to date
  int hovered_candidate = -1; // the candidate list's row under the mouse: its curve lit
  int forced_candidate = -1;  // set by a script (bn's highlight): lit as if hovered
  int drawn_list_rows = 0, drawn_highlight = -1;  // the list and the lit curve last frame
};

EmData& EmState(AppState* state);
const EmData& EmState(const AppState& state);

// Whether `path` is a model file ("format": "viewaware-bn").
bool IsBnModelFile(const std::string& path);
// Reads the model (errors: ReportError, false), opens its training images' folder as the
// dataset, makes em the active stage and re-trains on the file's features.
bool OpenBnModel(AppState* state, const std::string& path);

// What a Run would search from: the model file or the folder (its annotations' names, sizes
// and times), the category and the search options. Equal keys: the same search.
std::string EmInputKey(const AppState& state);
// Whether the shown network is a finished search of the inputs a Run would take (Run then
// does nothing; "Re-run search" runs anyway), with the reason for the status bar.
bool EmUpToDate(const AppState& state, std::string* why);
// "Re-run search": the structure search again, even when the network is up to date.
void RerunSearch(AppState* state);

// Puts candidate `index` (-1: the chosen one) of the shown network in the slot.
bool SelectCandidate(AppState* state, int index, std::string* why = nullptr);
// Enumerates the network's component sets (EmData::viewpoint), keeps the gallery_count most
// probable that connect and composites them (window: on a thread; headless: now).
void StartGallery(AppState* state);
void CancelGallery(AppState* state);  // drops the job and what it composited
void StopGallery(AppState* state);    // the Cancel button: stops after the composite in hand,
                                      // keeping those done (gallery_cancelled)
void PollGallery(AppState* state);  // takes a finished job's items
bool GalleryBusy(const AppState& state);
// Opens gallery item `index`'s spec in the compose stage.
bool OpenGalleryItem(AppState* state, int index, std::string* why);

// StructureSearchSummary::BriefReport without the wall-clock time (the status bar):
// "em: structure search CONVERGENCE, 15 candidates, chosen 1: J = 532.111, m = 310: R=2 ...".
std::string ClockFreeSearchReport(const BnModelFile& file);

// Per candidate: ln P(O|theta) + ln P(theta) at each EM iteration (-cost).
std::vector<double> MapObjective(const Trace& trace);

// The panels (panel_bn.cpp).
void DrawBnCurvesView(AppState* state, GpuResources* gpu);
void DrawBnPosteriorView(AppState* state, GpuResources* gpu);
void DrawBnGalleryTab(AppState* state, GpuResources* gpu);
void DrawBnCptTab(AppState* state, GpuResources* gpu);

}  // namespace viewaware::app
