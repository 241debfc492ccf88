// Traces: the recorded history of one solve of any stage (observer.h; no section of the
// paper: what the workbench replays), and its JSON Lines file (DESIGN.md):
//   line 1    {"trace":"viewaware","version":1,"stage":..,"source":..,"terms":[..],
//              "parameter_blocks":[..],"residual_blocks":[..]}
//   then      one line per iteration (IterationRecord)
//   last      {"summary":{termination, message, iterations, initial_cost, final_cost, time_s}}
// A file may hold several traces one after the other (e.g. EM per structure candidate):
// each starts with its header line.
#pragma once

#include <string>
#include <vector>

#include "viewaware/observer.h"

namespace viewaware {

struct Trace {
  TraceHeader header;
  std::vector<IterationRecord> iterations;
  SolveSummary summary;

  // Index of a term by name, -1 when absent.
  int TermIndex(const std::string& name) const;
};

// An observer that records everything it is told into a Trace.
class TraceRecorder : public SolverObserver {
 public:
  void OnStart(const TraceHeader& header) override;
  void OnStartOwning(TraceHeader&& header) override;  // moves it into the trace
  ObserverAction OnIteration(const IterationRecord& record) override;
  void OnFinish(const SolveSummary& summary) override;

  const Trace& trace() const { return trace_; }
  Trace TakeTrace() { return std::move(trace_); }

 private:
  Trace trace_;
};

// An observer that records every run it is told of as its own Trace, in order (a structure
// search: one run per candidate).
class TraceListRecorder : public SolverObserver {
 public:
  void OnStart(const TraceHeader& header) override;
  void OnStartOwning(TraceHeader&& header) override;  // moves it into the trace
  ObserverAction OnIteration(const IterationRecord& record) override;
  void OnFinish(const SolveSummary& summary) override;

  const std::vector<Trace>& traces() const { return traces_; }
  std::vector<Trace> TakeTraces() { return std::move(traces_); }

 private:
  std::vector<Trace> traces_;
};

std::string TraceToJsonLines(const Trace& trace);
std::string TracesToJsonLines(const std::vector<Trace>& traces);

// Parses every trace in a JSON Lines text. Errors name the line: "fit.jsonl: line 7:
// iterations[5].parameters: expected 36 numbers, got 30". Non-finite numbers are written
// as null and read back as NaN.
std::vector<Trace> ParseTraces(const std::string& text, const std::string& origin);
std::vector<Trace> ReadTraces(const std::string& path);
void WriteTraces(const std::string& path, const std::vector<Trace>& traces);  // atomic

}  // namespace viewaware
