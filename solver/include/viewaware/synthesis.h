// Image object synthesis (§4): the features of a training set of fitted image objects
// (§4.1), the Bayesian network
//     P(R) P(V) prod_l P(N_l | R) P(S_l | R, V) P(C_l | S_l) P(D_l | S_l)
// fitted by MAP-EM with the exact E-step of App. A.2, the BIC structure search over the
// domain sizes of R and S_l (§4.1), and the DFS enumeration of component sets (§4.2).
//
// Variables (Table 1), for the component types l of a category:
//   R    structure style, latent, 1..|R| (0-based here: 0..|R|-1)
//   V    viewpoint cluster, observed (mean shift on the calibrated cameras)
//   S_l  component style, latent; 0 = "no component of type l", 1..|S_l| the styles
//   N_l  instance count, observed;  C_l geometry vector (proxy size + PDM weights), observed
//        when N_l > 0;  D_l adjacency counts per type, observed.
//
// Modelling choices where the paper is silent (each also in the source):
// - S_l = 0 <=> N_l = 0, deterministically. Presence is carried once, by P(N_l | R); the
//   CPT P(S_l | R, V) is over the styles 1..|S_l| and applies when N_l > 0
//   (P(S_l = 0 | N_l = 0) = 1). The paper's table would also give P(S_l = 0 | R, V), which
//   counts absence twice and puts mass on impossible states (N_l = 0 with a style).
// - N_l: a categorical over the counts seen in training for type l.
// - D_l: independent categoricals per entry D_l[j] | S_l, over the values entry j takes in
//   training (when type l is present). A categorical over whole seen vectors would cost one
//   parameter per distinct vector per style and never generalise to an unseen combination.
//   When N_l = 0, D_l is all zeros and contributes nothing.
// - C_l | S_l: Gaussian, diagonal (default; missing entries, NaN, are marginalised out: the
//   PDM blocks of the other viewpoint clusters) or full covariance, with a conjugate prior
//   (Normal-inverse-gamma per dimension / Normal-inverse-Wishart) centred on the training
//   mean of C_l with variance covariance_prior_scale x its training variance: the MAP
//   covariance of a style with few members is pulled towards that, never singular.
// - Dirichlet priors on the CPTs, BDeu (Heckerman, Geiger & Chickering 1995): each CPT holds
//   dirichlet_ess pseudo-observations spread evenly over its cells, alpha = 1 + ess / (q r)
//   for q parent configurations and r values (the MAP's alpha - 1 is the pseudo-count). A
//   fixed alpha per row (add-one smoothing, alpha = 2, up to format 1) gives a CPT as many
//   pseudo-observations as it has cells: P(S_l | R, V) at |R| = 3, |V| = 2, |S_l| = 3 held 18
//   against the 15 toy planes of Table 2, so the prior, not the data, decided against a third
//   family. The paper gives no prior.
// - P(S_l | R, V) rows of one R value, one per viewpoint, are pooled towards a shared row
//   (style_pooling; see BnModel).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "viewaware/category.h"
#include "viewaware/compose.h"
#include "viewaware/image.h"
#include "viewaware/observer.h"
#include "viewaware/scene.h"

namespace viewaware {

// ---------------------------------------------------------------------------------------
// Training data O = {O_1 .. O_K}

struct TypeObservation {
  int count = 0;                // N_l
  Eigen::VectorXd geometry;     // C_l; empty when count == 0; one dimension per type;
                                // NaN entries are missing (diagonal covariance only)
  std::vector<int> adjacency;   // D_l: per type j, the type-j components touching type l
};

struct Observation {
  std::string source;                  // the annotation it came from
  int viewpoint = 0;                   // V, 0..TrainingSet::viewpoints - 1
  std::vector<TypeObservation> types;  // one per TrainingSet::types
};

struct TrainingSet {
  std::string category;
  std::vector<std::string> types;  // component types l, in the category spec's order
  int viewpoints = 1;              // |V|
  std::vector<Observation> observations;

  // False with "SOURCE: FIELD: REASON" for an inconsistent set (wrong sizes, a viewpoint
  // out of range, geometry of the wrong dimension, a negative count, ...).
  bool IsValid(std::string* why) const;
};

// ---------------------------------------------------------------------------------------
// The network

// The graph G: the domain sizes of the latent variables.
struct BnStructure {
  int r = 1;           // |R|
  std::vector<int> s;  // per type: |S_l|, the styles 1..|S_l|; 0 for a type never present
  // "R=2 seat=1 back=3 ..." (types named when given, else "S0=1 S1=3").
  std::string ToString(const std::vector<std::string>& types = {}) const;
  bool operator==(const BnStructure& other) const { return r == other.r && s == other.s; }
};

enum class CovarianceModel { kDiagonal, kFull };

struct TypeModel {
  std::vector<int> count_values;  // the values N_l takes in training, ascending
  Eigen::MatrixXd p_count;        // |R| x count_values: P(N_l = count_values[i] | R)
  std::vector<Eigen::MatrixXd> p_style;  // per V: |R| x |S_l|: P(S_l = s + 1 | R, V, N_l > 0)
  std::vector<Eigen::VectorXd> mean;        // per style: mean of C_l
  std::vector<Eigen::MatrixXd> covariance;  // per style (diagonal matrix for kDiagonal)
  std::vector<std::vector<int>> adjacency_values;  // per entry j: values of D_l[j], ascending
  std::vector<Eigen::MatrixXd> p_adjacency;  // per entry j: |S_l| x values: P(D_l[j] | S_l)
  // |R| x |S_l|: the pooled rows of BnModel::style_pooling that maximise the prior given
  // p_style, kept by the EM's M-step (a cache, not in the model file). Empty, or another
  // shape: LogPrior computes them. Clear it when changing p_style by hand.
  Eigen::MatrixXd p_style_pooled;
  // The prior of C_l (empirical Bayes, from the training set).
  Eigen::VectorXd prior_mean, prior_variance;
};

struct BnModel {
  std::vector<std::string> types;
  int viewpoints = 1;
  BnStructure structure;
  CovarianceModel covariance = CovarianceModel::kDiagonal;
  Eigen::VectorXd p_r;  // P(R)
  Eigen::VectorXd p_v;  // P(V)
  std::vector<TypeModel> type_models;
  // Prior hyperparameters (EmOptions), kept so LogPrior needs only the model.
  double dirichlet_ess = 2.0, mean_prior_weight = 0.01, covariance_prior_weight = 2.0;
  // beta: with |V| > 1 and beta > 0, each row P(S_l | R = r, V = v) has the prior
  // Dirichlet(1 + beta pbar_r), pbar_r (the pooled row, BDeu prior over |R| configurations)
  // a parameter too, maximised over given P(S_l | R, V) in every M-step (so the model file
  // need not store it; TypeModel::p_style_pooled keeps it between iterations): a generalised
  // EM whose objective, ln P(O | theta) + LogPrior, never decreases. Why: in the network of §4.1 only
  // P(N_l | R) and P(R) tie an R value to one meaning across viewpoints, so where two families
  // have the same component counts (walkers and androids, all lamps) independent rows let
  // each viewpoint cluster number the families its own way at no cost: R's posterior then
  // mixes families across viewpoints (robot ARI 0.50 with every style found). 0: independent
  // rows (BDeu over |R||V| configurations).
  double style_pooling = 2.0;
};

// m: the number of free parameters of the model (BIC's penalty ½ m ln K):
//   |R|-1 + |V|-1 + sum_l [ |R| (#counts_l - 1) + |R||V| (|S_l| - 1)
//                           + |S_l| (dim_l + cov_l) + |S_l| sum_j (#values_lj - 1) ]
// with cov_l = dim_l (diagonal) or dim_l (dim_l + 1) / 2 (full).
int FreeParameterCount(const BnModel& model);
// The BIC score of §4.1: J = ln P(O | G, theta) - ½ m ln K.
double BicScore(double log_likelihood, int parameters, int observations);

// P(R | O_k) and P(S_l | O_k), the exact posterior of App. A.2 (given R and V the S_l
// factorise: O(|R| sum_l |S_l|) per observation, in log space).
struct BnPosterior {
  Eigen::MatrixXd r;               // K x |R|
  std::vector<Eigen::MatrixXd> s;  // per type: K x (|S_l| + 1); column 0 = no component
  Eigen::VectorXd log_evidence;    // K: ln P(O_k | theta)
};
BnPosterior ComputePosterior(const BnModel& model, const TrainingSet& data);

// A hard assignment of the latent variables to the training observations: per observation
// its R value, per type and observation its style (0-based; -1 where the type is absent).
struct BnAssignment {
  std::vector<int> r;
  std::vector<std::vector<int>> s;
};

// The most probable R value and style of every observation (the argmax of its posterior).
BnAssignment MapAssignment(const BnModel& model, const TrainingSet& data);

double LogLikelihood(const BnModel& model, const TrainingSet& data);  // sum_k ln P(O_k)
double LogPrior(const BnModel& model);                                // ln P(theta | G)

// ---------------------------------------------------------------------------------------
// MAP-EM for one structure

struct EmOptions {
  int max_iterations = 200;      // EM iterations per restart
  double tolerance = 1e-7;       // stop when the objective gains < tolerance * (1 + |objective|)
  int restarts = 4;              // seeded initialisations; the highest ln P(O | theta) wins
  std::uint64_t seed = 1;        // restart i uses seed + i (deterministic)
  double dirichlet_ess = 2.0;    // BDeu equivalent sample size of every CPT, >= 1e-6
  double style_pooling = 2.0;    // BnModel::style_pooling, >= 0
  CovarianceModel covariance = CovarianceModel::kDiagonal;
  double mean_prior_weight = 0.01;       // kappa: pseudo-observations on a style's mean
  double covariance_prior_weight = 2.0;  // nu: pseudo-observations on its covariance, > 0
  // Their variance / the type's training variance, > 0. 0.01, not 0.05: a demo style's spread
  // is 0.4-5 % of its type's variance (a lamp pole's length: 0.0004 of 0.09), and a prior at
  // 5 % held such styles' variances up, which takes from the likelihood that separates them.
  double covariance_prior_scale = 0.01;
  std::vector<SolverObserver*> observers;  // not owned; stage "em", one run per fit
  // May be empty: asked before every E-step of every restart (the observers see a fit only
  // once it is done). True stops the fit at once, unusable (kUserStop); the structure search
  // then stops after the candidates in hand. `train`'s Ctrl-C, the BN stage's Cancel. The
  // search calls it from its worker threads (StructureSearchOptions::threads): thread-safe.
  std::function<bool()> stop_requested;
  std::string source;                      // the trace's source (the dataset)
  // Not owned, may be null: a model fitted to the same data whose structure has one value
  // fewer of R or of one S_l (the structure search's current best). The odd restarts then
  // start from its most probable labels with one value of the grown variable split in two
  // (restart 1 its largest, 3 its second largest, ...), the even ones cold (per-type
  // clusterings of C_l, then R on them; bn_em.cpp). Without it, every restart is cold.
  const BnModel* warm_start = nullptr;
  // Not owned, may be null: restart 0 starts from this assignment (of the structure being
  // fitted), e.g. the generator's truth, to see what J the true structure reaches.
  const BnAssignment* start = nullptr;
  // The J to beat (the structure search's current best; -inf: none). From iteration 3 on, a
  // restart is abandoned once it cannot matter: its ln P(O | theta) plus its largest objective
  // gain of the last 10 iterations for every iteration left of max_iterations (EM's gains
  // mostly shrink, so this rarely underestimates what the restart reaches) stays more than
  // abandon_margin below the ln P(O | theta) that J = target_bic needs (target_bic + ½ m ln K),
  // or below the best earlier restart's (the restart kept is the one with the highest). Why:
  // on an over-parameterised candidate (a value of R or S_l more than the data hold) EM
  // crawls along the redundant value at a rate that tends to 1 as K grows (its likelihood is
  // flat there, the prior's curvature does not grow with K), so its iterations grew with K;
  // these are the candidates BIC rejects by far (the penalty grows with ln K, their gain not).
  double target_bic = -std::numeric_limits<double>::infinity();
  double abandon_margin = 25.0;  // nats, >= 0 (infinity: never abandon)

  bool IsValid(std::string* why) const;
};

struct EmSummary {
  SolveSummary solve;  // cost = -(log_likelihood + log_prior) of the best restart
  double log_likelihood = 0.0, log_prior = 0.0;
  int best_restart = 0;
  std::vector<double> objective;  // ln P(O|theta) + ln P(theta) per iteration, best restart
  std::vector<double> restart_objectives;  // final objective of each restart
  int iterations_all_restarts = 0;         // E-steps over every restart (the cost of the fit)
  int abandoned_restarts = 0;              // stopped early by target_bic (see EmOptions)
};

// Fits theta_G = argmax P(O | G, theta) P(theta | G). The observers see the best restart's
// iterations (replayed after the restarts), as one run: header stage "em", source
// "<options.source> [R=2 seat=1 ...]" (the candidate structure), terms
// log_likelihood and log_prior with weight -1 (cost = -(ln P(O|theta) + ln P(theta)), which
// decreases like every solver's), parameter block "P(R)", one residual block per observation
// (its -ln P(O_k)). Bad options or data: false, kFailure, the reason in solve.message.
bool FitBn(const EmOptions& options, const TrainingSet& data, const BnStructure& structure,
           BnModel* model, EmSummary* summary);

// ---------------------------------------------------------------------------------------
// Structure search (§4.1): J = ln P(O | G, theta_G) - ½ m ln K

struct StructureSearchOptions {
  EmOptions em;        // per candidate; its observers see every candidate as one run
  int max_r = 8;       // |R| at most (and at most K)
  int max_styles = 8;  // |S_l| at most (and at most the observations with type l)
  int threads = 2;     // the candidates of one step are fitted in parallel; the observers
                       // still see them one after the other, in candidate order

  bool IsValid(std::string* why) const;
};

struct StructureCandidate {
  BnStructure structure;
  int step = 0;  // greedy step that proposed it (0: the start)
  double log_likelihood = 0.0, log_prior = 0.0, bic = 0.0;
  int parameters = 0;
  SolveSummary solve;               // of the best restart
  int iterations_all_restarts = 0;  // E-steps over every restart
};

struct StructureSearchSummary {
  std::vector<StructureCandidate> candidates;  // in evaluation order
  int chosen = -1;                             // index into candidates
  Termination termination = Termination::kNotRun;
  std::string message;
  double time_s = 0.0;
  std::string BriefReport(const std::vector<std::string>& types = {}) const;
};

// Greedy ascent from |R| = 1, |S_l| = 1 (0 for absent types): each step fits every structure
// one larger in |R| or in one |S_l| and moves to the best J while it improves. *model is the
// chosen structure's fit. False with the reason in summary->message for bad options or data.
bool SearchStructure(const StructureSearchOptions& options, const TrainingSet& data,
                     BnModel* model, StructureSearchSummary* summary);

// ---------------------------------------------------------------------------------------
// Component set enumeration (§4.2)

struct EnumerationOptions {
  double threshold = 1e-10;  // prune a branch none of whose sets, given (R, V), reaches this
  int viewpoint = -1;        // -1: enumerate V with P(V); else fixed (probabilities | V)
  int max_sets = 100000;     // keep the most probable sets
  long long max_leaves = 20000000;  // stop the search after this many complete assignments
                                    // (or 8 x as many nodes visited)

  bool IsValid(std::string* why) const;
};

struct ComponentSet {
  double probability = 0.0;  // summed over the latent paths (R, S, and V unless fixed)
  int viewpoint = 0;         // V fixed: it; else the V of the set's most probable path
  std::vector<int> sources;  // per type: the training observation supplying it; -1: absent
  bool is_new = true;        // not the set of any training observation
  int components() const;    // types present
  int source_images() const; // distinct sources
};

struct EnumerationSummary {
  long long leaves = 0;  // complete assignments reached
  bool truncated = false;  // max_leaves reached
  std::string message;     // bad options
};

// DFS from R: R, V (when not fixed), then per type the training component that gives C_l
// (and D_l), S_l summed out: C_l takes only values of existing components, the observations
// with N_l instances of type l, weighted P(j | S_l) = p(C_j | S_l) P(D_j | S_l) / sum over
// them. A branch is pruned when no completion of it reaches options.threshold.
// Returns the sets ranked by probability (ties by sources).
std::vector<ComponentSet> EnumerateComponentSets(const EnumerationOptions& options,
                                                 const BnModel& model, const TrainingSet& data,
                                                 EnumerationSummary* summary);

// ---------------------------------------------------------------------------------------
// Features (§4.1)

struct FeatureOptions {
  double viewpoint_radius = 0.2;  // mean shift flat kernel radius, normalised camera units
  int key_points = 6;             // silhouette key points per component, 4..6
  int pdm_components = 2;         // PDM principal components per viewpoint cluster, >= 1

  bool IsValid(std::string* why) const;
};

// The seven calibrated parameters normalised so that one radius fits them all: the Euler
// angles a, b, c divided by pi (period 2: wrapped in distances), ln(f / median f), and
// t / median |t| (scale-free: 0.2 is 36 degrees, or 20 % of the focal or distance).
std::vector<Eigen::VectorXd> NormalizedCameraParameters(const std::vector<Camera>& cameras);
// Entries 1..3 of a normalised camera vector are periodic with period 2.
std::vector<double> CameraParameterPeriods();  // {0, 2, 2, 2, 0, 0, 0}

// Mean shift with a flat kernel: every point climbs to the mean of the points within
// `radius` (a period > 0 wraps that coordinate) until it moves less than 1e-6 radius; modes
// closer than radius / 2 merge. Returns each point's cluster, numbered by decreasing size
// (ties: the cluster of the lower first point first).
std::vector<int> MeanShiftClusters(const std::vector<Eigen::VectorXd>& points, double radius,
                                   const std::vector<double>& periods, int* clusters);

// `count` key points of a silhouette in a consistent order: its extreme points along the
// directions at 360 / count degree steps from +x (image x right, y down: clockwise); the
// mean of the vertices tied for extreme (an edge facing that direction).
std::vector<Eigen::Vector2d> SilhouetteKeyPoints(const Polygon2d& silhouette, int count);

// The training set of fitted image objects (each with a camera and every component's proxy).
// V: mean shift of the normalised cameras; C_l: the mean proxy size of the type's instances,
// then the PDM weights of their mean normalised key points (centred, unit RMS radius) in the
// block of the observation's viewpoint cluster (NaN, missing, elsewhere); N_l: instances; D_l[j]:
// the components of type j that touch an instance of l in the contact graph. Throws
// InputError (file = the object's source) for an object without a camera or a proxy, or of
// another category.
TrainingSet ExtractFeatures(const FeatureOptions& options, const CategorySpec& spec,
                            const std::vector<ImageObject>& objects);

// ---------------------------------------------------------------------------------------
// A training folder and the model file

// What LoadTrainingObjects did with a folder: its annotations, the ones used and skipped
// (each skipped one named in the warnings), and the fit cache entries read and written.
struct TrainingFolderUse {
  int annotations = 0, used = 0, skipped = 0;
  int cache_read = 0, cache_written = 0;
};

// How LoadTrainingObjects reads a folder.
struct TrainingFolderOptions {
  std::string category;  // a built-in name or a spec file; "": each annotation's category.json
  int min_images = 4;    // fewer usable annotations: InputError
  std::array<double, 5> distortion{};  // the lens's (CalibrationOptions::distortion)
  // The workbench stage's Cancel, train's Ctrl-C (may be null): read before each annotation,
  // at every iteration of its calibration and cuboid fit (which it stops), and after the
  // last; once set, LoadTrainingObjects throws TrainingCancelled and returns nothing.
  const std::atomic<bool>* cancel = nullptr;
  // The compose stage's fit cache (ComposeOptions::cache_dir; "" none): an annotation fitted
  // before is read from it (that object holds its image's size, not its pixels), one fitted
  // now is written to it without textures.
  std::string cache_dir;
  // Called with (annotations handled so far, annotations in the folder) before each
  // annotation and once after the last (done == total), each time just before `cancel` is
  // read: train's progress bar, and an observable point for a test to cancel at.
  std::function<void(int done, int total)> progress;
  // An annotation that cannot be used (a malformed file, a missing image, a degenerate or
  // left-handed frame: its InputError) fails the whole folder; by default it is skipped
  // with a warning naming it and the reason (train --strict).
  bool strict = false;
};

// Every annotation of a category folder (*.json but category.json, *.truth.json, compose specs
// *.spec.json and model files, sorted), loaded, calibrated and fitted with the default options
// (as `viewaware fit`). An annotation that does not load, or whose calibration or fit is
// unusable, is skipped with a line in *warnings ("FILE: FIELD: reason; skipped"; with
// options.strict one that does not load throws its InputError). Throws InputError: not a
// folder, "FILE: category: 'cup', the first annotation's is 'chair'" for a mixed folder, and
// "DIR: annotations: N usable of M, the structure search needs at least min_images" when too
// few remain. `use` (may be null) gets the counts.
std::vector<ImageObject> LoadTrainingObjects(const std::string& dir, const TrainingFolderOptions& options,
                                             std::vector<std::string>* warnings,
                                             TrainingFolderUse* use = nullptr);

// Thrown when LoadTrainingObjects' cancel is set: "DIR: cancelled after N of M annotations"
// (N: the annotations fitted before it).
class TrainingCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The model file (JSON, "format": "viewaware-bn", "version": 2; version 1 had a per-row
// prior.dirichlet_alpha instead of the BDeu dirichlet_ess and style_pooling):
//   category, types, viewpoints, covariance ("diagonal" | "full"),
//   prior {dirichlet_ess, style_pooling, mean_prior_weight, covariance_prior_weight},
//   structure {R, S: {type: |S_l|}}, P(R) [|R|], P(V) [|V|],
//   components {type: {count_values, "P(N|R)" [|R|][counts], "P(S|R,V)" [|V|][|R|][|S_l|],
//               styles [{mean, covariance}], adjacency_values [L][..], "P(D|S)" [L][|S_l|][..],
//               prior_mean, prior_variance}},
//   training [{source, viewpoint, components {type: {count, geometry, adjacency}}}]
//   (the features: the enumeration picks C_l among them),
//   search {chosen, candidates [{R, S, step, log_likelihood, log_prior, parameters, bic,
//           iterations, termination}]} when a search summary is given.
constexpr int kBnModelFileVersion = 2;
nlohmann::ordered_json BnModelToJson(const BnModel& model, const TrainingSet& data,
                                     const StructureSearchSummary* search);
// The search candidates alone, as in the model file's "search".
nlohmann::ordered_json StructureSearchToJson(const StructureSearchSummary& search,
                                             const std::vector<std::string>& types);

// The model file read back: what BnModelToJson wrote. data.category is the file's category;
// the training sources are as written (train writes them relative to the model file's folder).
struct BnModelFile {
  BnModel model;
  TrainingSet data;
  bool has_search = false;
  StructureSearchSummary search;  // candidates and chosen (when has_search)
};
// Every field is checked before use (JSON type; sizes against the types, |R|, |S_l|, |V| and
// the geometry's dimension; probabilities in [0, 1], each CPT row summing to 1 within 1e-6;
// covariances symmetric positive definite, diagonal for "diagonal"; value lists ascending;
// training consistent with the model). Unknown fields are refused. Throws
// InputError(path, FIELD, REASON), FIELD the JSON path ("components.seat.P(S|R,V)[0][1]");
// a file of another format or version names "format" / "version" before anything else.
// BnModelToJson of the result writes the same text again.
BnModelFile ParseBnModelFile(const std::string& text, const std::string& path);
BnModelFile ReadBnModelFile(const std::string& path);

// ---------------------------------------------------------------------------------------
// Batch synthesis (§4.2, Fig. 13): component sets to compose specs, shards, histograms

// A training source as the model file names it, resolved against the model file's folder.
std::string ResolveModelSource(const std::string& model_path, const std::string& source);

// The compose spec (compose.h) of a component set: base = the training image supplying the
// category's base type (when the set has none: its first present type's), so the composite
// is seen with that image's camera; every other present type imported whole ("seat", all its
// instances) from its source; the types the set lacks but the base image has left out
// ("without"). spec.path = model_path (errors name the model file); paths as in the model,
// resolved against its folder.
ComposeSpec SynthesisComposeSpec(const BnModelFile& file, const std::string& model_path,
                                 const std::string& base_type, const ComponentSet& set);

// Whether the set's components can be assembled (where the paper is silent: the BN draws
// each C_l, D_l from its own source and nothing ties them together): the graph over its
// present types, with an edge l - j when the category pairs them in `slots` and each one's
// source has a contact with the other type (D_l[j] > 0 in l's source, D_j[l] > 0 in j's), is
// connected. An imported part with no such partner has no slot to connect to (compose.h).
bool ComponentSetConnects(const CategorySpec& spec, const TrainingSet& data, const ComponentSet& set);

// "I/N" with 1 <= I <= N: the I-th of N equal parts. False with the reason otherwise.
bool ParseShard(const std::string& text, int* index, int* count, std::string* why);
// The items [*begin, *end) of the index-th (1-based) of `count` equal parts of 0..total-1:
// consecutive, disjoint, their union everything, sizes differing by at most one.
void ShardRange(int total, int index, int count, int* begin, int* end);

// Fig. 13: two bar charts side by side, the number of objects per component count and per
// source image count (RGB, 960 x 400).
Image DrawSynthesisHistograms(const std::vector<int>& components_per_object,
                              const std::vector<int>& sources_per_object);

}  // namespace viewaware
