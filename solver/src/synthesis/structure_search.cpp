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

#include "viewaware/synthesis.h"

namespace viewaware {

namespace {

bool Fail(const std::string& message, StructureSearchSummary* summary) {
  summary->termination = Termination::kFailure;
  summary->message = message;
  return false;
}

}  // namespace

bool StructureSearchOptions::IsValid(std::string* why) const {
  if (!em.IsValid(why)) return false;
  if (max_r < 1 || max_styles < 1) {
    if (why) *why = "StructureSearchOptions: max_r and max_styles must be at least 1";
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
  // Fits a structure (once), returns its candidate index, -1 when it failed.
  auto evaluate = [&](const BnStructure& structure, int step) {
    for (size_t i = 0; i < summary->candidates.size(); ++i) {
      if (summary->candidates[i].structure == structure) return static_cast<int>(i);
    }
    StructureCandidate candidate;
    candidate.structure = structure;
    candidate.step = step;
    BnModel fitted;
    EmSummary em;
    const bool usable = FitBn(options.em, data, structure, &fitted, &em);
    candidate.solve = em.solve;
    candidate.log_likelihood = em.log_likelihood;
    candidate.log_prior = em.log_prior;
    candidate.parameters = FreeParameterCount(fitted);
    candidate.bic = em.log_likelihood - 0.5 * candidate.parameters * std::log(static_cast<double>(K));
    if (em.solve.termination == Termination::kUserStop) stopped = true;
    if (!usable) candidate.bic = -std::numeric_limits<double>::infinity();
    summary->candidates.push_back(candidate);
    models.push_back(std::move(fitted));
    return static_cast<int>(summary->candidates.size()) - 1;
  };

  int best = evaluate(current, 0);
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
    for (const BnStructure& next : neighbours) {
      const int index = evaluate(next, step);
      if (step_best < 0 || summary->candidates[index].bic > summary->candidates[step_best].bic) step_best = index;
      if (stopped) break;
    }
    if (step_best < 0 || !(summary->candidates[step_best].bic > summary->candidates[best].bic)) break;
    best = step_best;
    current = summary->candidates[best].structure;
  }
  summary->time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!std::isfinite(summary->candidates[best].bic)) {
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
