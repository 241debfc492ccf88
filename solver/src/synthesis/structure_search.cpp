// The BIC structure search of §4.1: greedy ascent of J = ln P(O | G, theta_G) - ½ m ln K over
// the domain sizes |R| and |S_l|.
//
// The paper: "greedy search ... by increasing the domain sizes". It does not say in which
// order; we take, at each step, the best of all single increments (|R| + 1 or one |S_l| + 1);
// when none improves J, the best of all pairs of increments; when none of those either, |R| + 1
// all the same (once) and on from there; the highest J seen is chosen. Each candidate's EM has cold restarts (k-means++) and warm
// ones from the current best with the grown value split in two (EmOptions::warm_start): a
// larger structure contains the smaller one, so its likelihood should not be lower, but
// from cold starts alone it often was (demo lamps: |S_pole| 2 -> 3 lost 35 nats; demo chairs
// in generator version 3: |R| 2 -> 3 lost likelihood) and BIC then stopped early. A
// candidate's J therefore depends on the step that first proposed it (it is fitted once).
// A candidate only matters if it beats the J of where the search is, so its EM is abandoned
// once it cannot (EmOptions::target_bic; its J is then the abandoned fit's, below that one):
// but |R| + 1 while the search may be forced on from it, whose fit must be finished.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include <memory>

#include "viewaware/synthesis.h"

namespace viewaware {

namespace {

constexpr int kRPatience = 1;  // |R| + 1 steps without a rise in J before the search stops

// One candidate's run, kept to be replayed to the real observers in candidate order (the
// candidates of a step are fitted on several threads).
class BufferedRun : public SolverObserver {
 public:
  void OnStart(const TraceHeader& header) override { header_ = header; }
  ObserverAction OnIteration(const IterationRecord& record) override {
    records_.push_back(record);
    return ObserverAction::kContinue;
  }
  void OnFinish(const SolveSummary& summary) override { summary_ = summary; }

  // False when an observer asked to stop.
  bool Replay(const std::vector<SolverObserver*>& observers) const {
    NotifyStart(observers, header_);
    bool stopped = false;
    for (const IterationRecord& record : records_) {
      if (NotifyIteration(observers, record) == ObserverAction::kStop) {
        stopped = true;
        break;
      }
    }
    SolveSummary summary = summary_;
    if (stopped) {
      summary.termination = Termination::kUserStop;
      summary.message = "Stopped by an observer.";
    }
    NotifyFinish(observers, summary);
    return !stopped;
  }

 private:
  TraceHeader header_;
  std::vector<IterationRecord> records_;
  SolveSummary summary_;
};

struct Fitted {
  StructureCandidate candidate;
  BnModel model;
  BufferedRun run;
};

// Fits one structure, warm-started from `parent` (may be null); the observers (if any) are
// replaced by a buffer.
void FitCandidate(const StructureSearchOptions& options, const TrainingSet& data, int step,
                  const BnModel* parent, double target_bic, Fitted* out) {
  const int K = static_cast<int>(data.observations.size());
  EmOptions em = options.em;
  em.warm_start = parent;
  em.target_bic = std::max(em.target_bic, target_bic);
  em.observers.clear();
  if (!options.em.observers.empty()) em.observers.push_back(&out->run);
  EmSummary summary;
  const bool usable = FitBn(em, data, out->candidate.structure, &out->model, &summary);
  StructureCandidate& c = out->candidate;
  c.step = step;
  c.solve = summary.solve;
  c.iterations_all_restarts = summary.iterations_all_restarts;
  c.log_likelihood = summary.log_likelihood;
  c.log_prior = summary.log_prior;
  c.parameters = FreeParameterCount(out->model);
  c.bic = usable ? BicScore(summary.log_likelihood, c.parameters, K) : -std::numeric_limits<double>::infinity();
}

bool Fail(const std::string& message, StructureSearchSummary* summary) {
  summary->termination = Termination::kFailure;
  summary->message = message;
  return false;
}

}  // namespace

double BicScore(double log_likelihood, int parameters, int observations) {
  return log_likelihood - 0.5 * parameters * std::log(static_cast<double>(observations));
}

bool StructureSearchOptions::IsValid(std::string* why) const {
  if (!em.IsValid(why)) return false;
  if (max_r < 1 || max_styles < 1 || threads < 1) {
    if (why) *why = "StructureSearchOptions: max_r, max_styles and threads must be at least 1";
    return false;
  }
  return true;
}

std::string StructureSearchSummary::BriefReport(const std::vector<std::string>& types) const {
  char text[160];
  if (chosen < 0) return "structure search: " + std::string(ToString(termination)) + ": " + message;
  const StructureCandidate& c = candidates[chosen];
  std::snprintf(text, sizeof(text), "structure search: %s, %zu candidates, J = %.6g, m = %d (%.3f s): ",
                ToString(termination), candidates.size(), c.bic, c.parameters, time_s);
  return text + c.structure.ToString(types);
}

bool SearchStructure(const StructureSearchOptions& options, const TrainingSet& data,
                     BnModel* model, StructureSearchSummary* summary) {
  *summary = StructureSearchSummary();
  std::string why;
  if (!options.IsValid(&why) || !data.IsValid(&why)) return Fail(why, summary);
  const auto start = std::chrono::steady_clock::now();
  const int K = static_cast<int>(data.observations.size());
  const int L = static_cast<int>(data.types.size());
  std::vector<int> present(L, 0);
  for (const Observation& o : data.observations) {
    for (int l = 0; l < L; ++l) present[l] += o.types[l].count > 0 ? 1 : 0;
  }
  BnStructure current{1, std::vector<int>(L, 0)};
  for (int l = 0; l < L; ++l) current.s[l] = present[l] > 0 ? 1 : 0;

  std::vector<BnModel> models;  // per candidate
  bool stopped = false;
  // Fits the structures not seen yet (in parallel), replays their runs in order; returns each
  // one's candidate index.
  // parents[i]: the fitted model structures[i] is warm-started from (may be null).
  // targets[i]: the J structures[i] must beat to matter (EmOptions::target_bic).
  auto evaluate = [&](const std::vector<BnStructure>& structures, int step,
                      const std::vector<const BnModel*>& parents, const std::vector<double>& targets) {
    std::vector<int> index(structures.size(), -1);
    std::vector<std::unique_ptr<Fitted>> fresh;
    std::vector<const BnModel*> fresh_parents;
    std::vector<double> fresh_targets;
    for (size_t i = 0; i < structures.size(); ++i) {
      for (size_t c = 0; c < summary->candidates.size(); ++c) {
        if (summary->candidates[c].structure == structures[i]) index[i] = static_cast<int>(c);
      }
      if (index[i] >= 0) continue;
      fresh.push_back(std::make_unique<Fitted>());
      fresh.back()->candidate.structure = structures[i];
      fresh_parents.push_back(parents[i]);
      fresh_targets.push_back(targets[i]);
    }
    const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(fresh.size())));
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) {
      workers.emplace_back([&, t] {
        for (size_t i = t; i < fresh.size(); i += threads) FitCandidate(options, data, step, fresh_parents[i], fresh_targets[i], fresh[i].get());
      });
    }
    for (std::thread& worker : workers) worker.join();
    // After a stop, the candidates fitted beside the stopped one are dropped (never seen);
    // the stopped one is kept, unusable.
    size_t next = 0;
    for (size_t i = 0; i < structures.size(); ++i) {
      if (index[i] >= 0) continue;
      Fitted& f = *fresh[next++];
      if (stopped) continue;
      // A fit stopped on request (EmOptions::stop_requested) never reached its observers:
      // nothing to replay; it is kept, unusable (J = -inf).
      const bool requested_stop = f.candidate.solve.termination == Termination::kUserStop;
      if (!requested_stop && !options.em.observers.empty() && !f.run.Replay(options.em.observers)) {
        stopped = true;
        f.candidate.solve.termination = Termination::kUserStop;
        f.candidate.bic = -std::numeric_limits<double>::infinity();
      }
      index[i] = static_cast<int>(summary->candidates.size());
      summary->candidates.push_back(f.candidate);
      models.push_back(std::move(f.model));
    }
    // A stop requested while this step's candidates were fitted: those it cut short are
    // kept, unusable (kUserStop, J = -inf), those done count, and the search ends here.
    if (options.em.stop_requested && options.em.stop_requested()) stopped = true;
    return index;
  };

  // One increment of `from`: |R| + 1 (which < 0) or |S_which| + 1; false when not allowed.
  auto grow = [&](const BnStructure& from, int which, BnStructure* next) {
    *next = from;
    if (which < 0) {
      ++next->r;
      return next->r <= std::min(options.max_r, K);
    }
    ++next->s[which];
    return from.s[which] > 0 && next->s[which] <= std::min(options.max_styles, present[which]);
  };
  // The candidate of `indices` with the highest J (-1 if none).
  auto best_of = [&](const std::vector<int>& indices) {
    int chosen = -1;
    for (int index : indices) {
      if (index < 0) continue;
      if (chosen < 0 || summary->candidates[index].bic > summary->candidates[chosen].bic) chosen = index;
    }
    return chosen;
  };
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  int best = evaluate({current}, 0, {nullptr}, {kNone})[0];  // where the search is
  int chosen = best;                                 // the highest J seen
  int forced = 0;  // |R| + 1 steps taken since J last rose
  for (int step = 1; !stopped; ++step) {
    std::vector<BnStructure> neighbours;
    for (int which = -1; which < L; ++which) {
      BnStructure next;
      if (grow(current, which, &next)) neighbours.push_back(next);
    }
    const bool r_grows = !neighbours.empty() && neighbours[0].r > current.r;
    const BnModel parent = models[best];  // models grows in evaluate
    // A candidate matters only if it beats the current J (the search moves to one that does,
    // the highest J seen is chosen), and its EM may stop once it cannot: but for |R| + 1
    // while the search may still be forced to go on from it.
    const double target = summary->candidates[best].bic;
    std::vector<double> targets(neighbours.size(), target);
    if (r_grows && forced < kRPatience) targets[0] = kNone;
    const std::vector<int> fitted =
        evaluate(neighbours, step, std::vector<const BnModel*>(neighbours.size(), &parent), targets);
    int step_best = best_of(fitted);
    if (!stopped && (step_best < 0 || !(summary->candidates[step_best].bic > summary->candidates[best].bic))) {
      // No single increment improves J: look two increments ahead before stopping, each pair
      // warm-started from the fit of its first increment. A larger |R| pays only once the
      // styles it correlates are there, and a style only once R explains it: on the demo
      // lamps (30 images) |R| 2 -> 3 and |S_pole| 2 -> 3 each lowered J, both together raised
      // it above every single step.
      std::vector<BnStructure> pairs;
      std::vector<BnModel> pair_parents;
      for (size_t i = 0; i < neighbours.size(); ++i) {
        if (fitted[i] < 0) continue;
        for (int which = -1; which < L; ++which) {
          BnStructure next;
          if (!grow(neighbours[i], which, &next) ||
              std::find(pairs.begin(), pairs.end(), next) != pairs.end()) {
            continue;
          }
          pairs.push_back(next);
          pair_parents.push_back(models[fitted[i]]);
        }
      }
      std::vector<const BnModel*> parents;
      for (const BnModel& m : pair_parents) parents.push_back(&m);
      step_best = best_of(evaluate(pairs, step, parents, std::vector<double>(pairs.size(), target)));
    }
    if (stopped) break;
    if (step_best >= 0 && summary->candidates[step_best].bic > summary->candidates[best].bic) {
      best = step_best;
    } else {
      // Stuck: take |R| + 1 all the same, kRPatience times, and search the styles again
      // from there; the highest J seen is chosen. A family that correlates three types'
      // styles pays only once all three are there: on the demo lamps the truth's structure
      // is three increments from where single steps and pairs stop.
      if (!r_grows || fitted[0] < 0 || forced >= kRPatience) break;
      best = fitted[0];
      ++forced;
    }
    if (summary->candidates[best].bic > summary->candidates[chosen].bic) {
      chosen = best;
      forced = 0;
    }
    current = summary->candidates[best].structure;
  }
  best = chosen;
  summary->time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!std::isfinite(summary->candidates[best].bic)) {
    if (stopped) {  // at the first candidate: a stop, not a failure
      Fail("Stopped by an observer or on request before a candidate was fitted.", summary);
      summary->termination = Termination::kUserStop;
      return false;
    }
    return Fail("no candidate structure could be fitted: " + summary->candidates[best].solve.message, summary);
  }
  summary->chosen = best;
  *model = models[best];
  summary->termination = stopped ? Termination::kUserStop : Termination::kConvergence;
  summary->message = stopped ? "Stopped by an observer or on request; the best structure so far."
                             : "No increment of |R| or an |S_l|, single or two together, improves J, nor |R| + 1 then the styles.";
  return true;
}

}  // namespace viewaware
