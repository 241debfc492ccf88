// The BIC structure search of §4.1: greedy ascent of J = ln P(O | G, theta_G) - ½ m ln K over
// the domain sizes |R| and |S_l|.
//
// The paper: "greedy search ... by increasing the domain sizes". It does not say in which
// order; we take, at each step, the best of all single increments (|R| + 1 or one |S_l| + 1)
// and stop when none improves J. Every candidate is fitted from scratch (its own restarts),
// not warm-started from its parent, so its J does not depend on the path to it.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include <memory>

#include "viewaware/synthesis.h"

namespace viewaware {

namespace {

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

// Fits one structure; the observers (if any) are replaced by a buffer.
void FitCandidate(const StructureSearchOptions& options, const TrainingSet& data, int step, Fitted* out) {
  const int K = static_cast<int>(data.observations.size());
  EmOptions em = options.em;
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
  c.bic = usable ? summary.log_likelihood - 0.5 * c.parameters * std::log(static_cast<double>(K))
                 : -std::numeric_limits<double>::infinity();
}

bool Fail(const std::string& message, StructureSearchSummary* summary) {
  summary->termination = Termination::kFailure;
  summary->message = message;
  return false;
}

}  // namespace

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
  auto evaluate = [&](const std::vector<BnStructure>& structures, int step) {
    std::vector<int> index(structures.size(), -1);
    std::vector<std::unique_ptr<Fitted>> fresh;
    for (size_t i = 0; i < structures.size(); ++i) {
      for (size_t c = 0; c < summary->candidates.size(); ++c) {
        if (summary->candidates[c].structure == structures[i]) index[i] = static_cast<int>(c);
      }
      if (index[i] >= 0) continue;
      fresh.push_back(std::make_unique<Fitted>());
      fresh.back()->candidate.structure = structures[i];
    }
    const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(fresh.size())));
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) {
      workers.emplace_back([&, t] {
        for (size_t i = t; i < fresh.size(); i += threads) FitCandidate(options, data, step, fresh[i].get());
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
      if (!options.em.observers.empty() && !f.run.Replay(options.em.observers)) {
        stopped = true;
        f.candidate.solve.termination = Termination::kUserStop;
        f.candidate.bic = -std::numeric_limits<double>::infinity();
      }
      index[i] = static_cast<int>(summary->candidates.size());
      summary->candidates.push_back(f.candidate);
      models.push_back(std::move(f.model));
    }
    return index;
  };

  int best = evaluate({current}, 0)[0];
  for (int step = 1; !stopped; ++step) {
    std::vector<BnStructure> neighbours;
    if (current.r + 1 <= std::min(options.max_r, K)) {
      BnStructure next = current;
      ++next.r;
      neighbours.push_back(next);
    }
    for (int l = 0; l < L; ++l) {
      if (current.s[l] == 0 || current.s[l] + 1 > std::min(options.max_styles, present[l])) continue;
      BnStructure next = current;
      ++next.s[l];
      neighbours.push_back(next);
    }
    int step_best = -1;
    for (int index : evaluate(neighbours, step)) {
      if (index < 0) continue;
      if (step_best < 0 || summary->candidates[index].bic > summary->candidates[step_best].bic) step_best = index;
    }
    if (step_best < 0 || !(summary->candidates[step_best].bic > summary->candidates[best].bic)) break;
    best = step_best;
    current = summary->candidates[best].structure;
  }
  summary->time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!std::isfinite(summary->candidates[best].bic)) {
    if (stopped) {  // at the first candidate: a stop, not a failure
      Fail("Stopped by an observer before a candidate was fitted.", summary);
      summary->termination = Termination::kUserStop;
      return false;
    }
    return Fail("no candidate structure could be fitted: " + summary->candidates[best].solve.message, summary);
  }
  summary->chosen = best;
  *model = models[best];
  summary->termination = stopped ? Termination::kUserStop : Termination::kConvergence;
  summary->message = stopped ? "Stopped by an observer; the best structure so far."
                             : "No single increment of |R| or an |S_l| improves J.";
  return true;
}

}  // namespace viewaware
