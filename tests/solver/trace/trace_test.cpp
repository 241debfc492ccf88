#include "viewaware/trace.h"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "viewaware/errors.h"

namespace viewaware {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Trace SampleTrace() {
  Trace trace;
  trace.header.stage = "calibration";
  trace.header.source = "chair_001.json";
  trace.header.terms = {{"frame", 1.0}, {"focal_prior", 0.01}};
  trace.header.parameter_blocks = {{"focal", {"f"}}, {"rotation", {"a", "b", "c"}}};
  trace.header.residual_blocks = {{0, "frame", "origin", {}}, {1, "focal_prior", "prior", {}}};
  for (int i = 0; i < 3; ++i) {
    IterationRecord record;
    record.iteration = i;
    record.accepted = i != 1;
    record.cost = 10.0 / (i + 1) + 1e-17;
    record.terms = {0.1 * i + 1.0 / 3.0, kNaN};
    record.gradient_norm = 1e-300 * i;
    record.step_norm = std::numeric_limits<double>::infinity();  // non-finite -> null
    record.trust_region_radius = 1e4;
    record.time_s = 0.001 * i;
    record.parameters = {800.0 + i, 0.1, -0.2, M_PI};
    record.residuals = {0.5, kNaN};
    trace.iterations.push_back(record);
  }
  trace.summary.termination = Termination::kConvergence;
  trace.summary.message = "Function tolerance reached.";
  trace.summary.iterations = 2;
  trace.summary.initial_cost = 10.0;
  trace.summary.final_cost = 3.3333333333333335;
  trace.summary.time_s = 0.25;
  return trace;
}

bool SameNumber(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool SameNumbers(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!SameNumber(a[i], b[i])) return false;
  }
  return true;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseTraces(text, "t.jsonl");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a trace survives a JSON Lines round trip, NaN as null and back") {
  const Trace trace = SampleTrace();
  const std::string text = TracesToJsonLines({trace, trace});
  CHECK(text.find("NaN") == std::string::npos);
  CHECK(text.find("null") != std::string::npos);
  const std::vector<Trace> back = ParseTraces(text, "t.jsonl");
  REQUIRE(back.size() == 2);
  const Trace& t = back[1];
  CHECK(t.header.stage == trace.header.stage);
  CHECK(t.header.source == trace.header.source);
  REQUIRE(t.header.terms.size() == 2);
  CHECK(t.header.terms[1].name == "focal_prior");
  CHECK(t.header.terms[1].weight == 0.01);
  CHECK(t.header.parameter_blocks[1].labels == trace.header.parameter_blocks[1].labels);
  CHECK(t.header.residual_blocks[1].constraint == "prior");
  REQUIRE(t.iterations.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    const IterationRecord& a = trace.iterations[i];
    const IterationRecord& b = t.iterations[i];
    CHECK(a.iteration == b.iteration);
    CHECK(a.accepted == b.accepted);
    CHECK(a.cost == b.cost);  // exact: shortest round-trip representation
    CHECK(SameNumbers(a.terms, b.terms));
    CHECK(a.gradient_norm == b.gradient_norm);
    CHECK(std::isnan(b.step_norm));  // inf was written as null
    CHECK(a.time_s == b.time_s);
    CHECK(SameNumbers(a.parameters, b.parameters));
    CHECK(SameNumbers(a.residuals, b.residuals));
  }
  CHECK(t.summary.termination == Termination::kConvergence);
  CHECK(t.summary.final_cost == trace.summary.final_cost);
  CHECK(t.TermIndex("focal_prior") == 1);
  CHECK(t.TermIndex("nope") == -1);
}

TEST_CASE("the first line of a trace file is the header, the last the summary") {
  const std::string text = TraceToJsonLines(SampleTrace());
  const std::string first = text.substr(0, text.find('\n'));
  CHECK(first.find("{\"trace\":\"viewaware\",\"version\":1,") == 0);
  CHECK(first.find("\"version\":1") != std::string::npos);
  CHECK(text.rfind("{\"summary\":") == text.rfind('\n', text.size() - 2) + 1);
}

TEST_CASE("trace read errors name the line and the field") {
  const std::string good = TraceToJsonLines(SampleTrace());
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < good.size()) {
    const size_t end = good.find('\n', start);
    lines.push_back(good.substr(start, end - start));
    start = end + 1;
  }
  auto join = [](const std::vector<std::string>& parts) {
    std::string out;
    for (const std::string& p : parts) out += p + "\n";
    return out;
  };

  std::vector<std::string> short_parameters = lines;
  const std::string from = "\"parameters\":[801.0,";
  const size_t at = short_parameters[2].find(from);
  REQUIRE(at != std::string::npos);
  short_parameters[2].replace(at, from.size(), "\"parameters\":[");
  CHECK(ErrorOf(join(short_parameters)) ==
        "t.jsonl: line 3: iterations[1].parameters: expected 4 numbers, got 3");

  std::vector<std::string> no_header(lines.begin() + 1, lines.end());
  CHECK(ErrorOf(join(no_header)).find("t.jsonl: line 1: iteration:") == 0);

  std::vector<std::string> truncated(lines.begin(), lines.end() - 1);
  CHECK(ErrorOf(join(truncated)).find("no summary line") != std::string::npos);

  std::vector<std::string> broken = lines;
  broken[1] = "{\"iteration\": 0,";
  CHECK(ErrorOf(join(broken)).find("t.jsonl: line 2: json:") == 0);

  std::vector<std::string> bad_cost = lines;
  const size_t cost_at = bad_cost[1].find("\"cost\":");
  bad_cost[1].insert(cost_at + 7, "\"x\",\"old_cost\":");
  CHECK(ErrorOf(join(bad_cost)) ==
        "t.jsonl: line 2: iterations[0].cost: expected a number or null, got string");

  std::vector<std::string> bad_term = lines;
  const size_t terms_at = bad_term[1].find("\"terms\":{");
  bad_term[1].insert(terms_at + 9, "\"ghost\":1,");
  CHECK(ErrorOf(join(bad_term)) ==
        "t.jsonl: line 2: iterations[0].terms.ghost: not a term of the header");

  std::vector<std::string> bad_termination = lines;
  const std::string converged = "\"termination\":\"CONVERGENCE\"";
  const size_t termination_at = bad_termination.back().find(converged);
  REQUIRE(termination_at != std::string::npos);
  bad_termination.back().replace(termination_at, converged.size(), "\"termination\":\"CONVERGED\"");
  CHECK(ErrorOf(join(bad_termination)) ==
        "t.jsonl: line " + std::to_string(lines.size()) +
            ": summary.termination: unknown termination 'CONVERGED' (NOT_RUN, CONVERGENCE, "
            "NO_CONVERGENCE, USER_STOP, FAILURE)");
}

TEST_CASE("terminations spell as Ceres does, and the brief report has a clock-free form") {
  for (Termination t :
       {Termination::kNotRun, Termination::kConvergence, Termination::kNoConvergence,
        Termination::kUserStop, Termination::kFailure}) {
    Termination parsed = Termination::kNotRun;
    REQUIRE(TerminationFromString(ToString(t), &parsed));
    CHECK(parsed == t);
  }
  CHECK(std::string(ToString(Termination::kNoConvergence)) == "NO_CONVERGENCE");
  SolveSummary summary;
  summary.termination = Termination::kConvergence;
  summary.message = "Function tolerance reached. |cost_change|/cost: 1e-13";
  summary.iterations = 12;
  summary.initial_cost = 310.0;
  summary.final_cost = 4.5;
  summary.time_s = 0.0123;
  CHECK(summary.BriefReport("proxy_fit") ==
        "proxy_fit: CONVERGENCE after 12 iterations, cost 310 -> 4.5 (0.012 s): Function "
        "tolerance reached. |cost_change|/cost: 1e-13");
  CHECK(summary.BriefReport("proxy_fit", SolveSummary::ReportStyle::kClockFree) ==
        "proxy_fit: CONVERGENCE after 12 iterations, cost 310 -> 4.5: Function tolerance "
        "reached");
  CHECK(summary.IsSolutionUsable());
  summary.termination = Termination::kUserStop;
  CHECK_FALSE(summary.IsSolutionUsable());
}

TEST_CASE("TraceRecorder starts a fresh trace on every OnStart") {
  TraceRecorder recorder;
  TraceHeader header;
  header.stage = "a";
  recorder.OnStart(header);
  recorder.OnIteration(IterationRecord());
  header.stage = "b";
  recorder.OnStart(header);
  CHECK(recorder.trace().header.stage == "b");
  CHECK(recorder.trace().iterations.empty());
  SolveSummary summary;
  summary.termination = Termination::kConvergence;
  recorder.OnFinish(summary);
  CHECK(recorder.TakeTrace().summary.termination == Termination::kConvergence);
}

}  // namespace viewaware
