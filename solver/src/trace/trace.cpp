#include "viewaware/trace.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/json_text.h"
#include "viewaware/json_writers.h"

namespace viewaware {
namespace {

using nlohmann::json;
using ojson = nlohmann::ordered_json;  // writing: keys in the documented order

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Records reserved per trace: most solves report fewer (conjoin 4, proxy fits some 10-20), so
// recording them moves no record and reallocates nothing; longer ones grow as usual.
constexpr size_t kReservedIterations = 16;

// Non-finite numbers become null (nlohmann would do it too, but say it where it matters).
ojson Number(double value) { return std::isfinite(value) ? ojson(value) : ojson(nullptr); }

ojson Numbers(const std::vector<double>& values) {
  ojson array = ojson::array();
  for (double value : values) array.push_back(Number(value));
  return array;
}

ojson HeaderToJson(const TraceHeader& header) {
  ojson j;
  j["trace"] = "viewaware";
  j["version"] = 1;
  j["stage"] = header.stage;
  j["source"] = header.source;
  j["terms"] = ojson::array();
  for (const TermInfo& term : header.terms) {
    j["terms"].push_back({{"name", term.name}, {"weight", Number(term.weight)}});
  }
  j["parameter_blocks"] = ojson::array();
  for (const ParameterBlockInfo& block : header.parameter_blocks) {
    j["parameter_blocks"].push_back({{"name", block.name}, {"labels", block.labels}});
  }
  j["residual_blocks"] = ojson::array();
  for (const ResidualBlockInfo& block : header.residual_blocks) {
    j["residual_blocks"].push_back({{"id", block.id},
                                    {"term", block.term},
                                    {"constraint", block.constraint},
                                    {"components", block.components}});
  }
  return j;
}

ojson IterationToJson(const TraceHeader& header, const IterationRecord& record) {
  ojson j;
  j["iteration"] = record.iteration;
  j["accepted"] = record.accepted;
  j["cost"] = Number(record.cost);
  ojson terms = ojson::object();
  for (size_t i = 0; i < header.terms.size(); ++i) {
    terms[header.terms[i].name] = Number(i < record.terms.size() ? record.terms[i] : kNaN);
  }
  j["terms"] = std::move(terms);
  j["gradient_norm"] = Number(record.gradient_norm);
  j["step_norm"] = Number(record.step_norm);
  j["trust_region_radius"] = Number(record.trust_region_radius);
  j["time_s"] = Number(record.time_s);
  j["parameters"] = Numbers(record.parameters);
  j["residuals"] = Numbers(record.residuals);
  return j;
}

// Reads fields of one JSON line; every error names the origin, the line and the field.
class LineReader {
 public:
  LineReader(const std::string& origin, int line) : origin_(origin), line_(line) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const {
    throw InputError(origin_, "line " + std::to_string(line_) + ": " + field, reason);
  }

  const json& Member(const json& object, const std::string& key, const std::string& field) const {
    auto it = object.find(key);
    if (it == object.end()) Fail(field, "missing");
    return *it;
  }

  double Double(const json& value, const std::string& field) const {
    if (value.is_null()) return kNaN;
    if (!value.is_number()) Fail(field, "expected a number or null, got " + TypeName(value));
    return value.get<double>();
  }

  int Int(const json& value, const std::string& field) const {
    if (!value.is_number_integer()) Fail(field, "expected an integer, got " + TypeName(value));
    return value.get<int>();
  }

  std::string String(const json& value, const std::string& field) const {
    if (!value.is_string()) Fail(field, "expected a string, got " + TypeName(value));
    return value.get<std::string>();
  }

  std::vector<std::string> Strings(const json& value, const std::string& field) const {
    if (!value.is_array()) Fail(field, "expected an array of strings, got " + TypeName(value));
    std::vector<std::string> out;
    for (size_t i = 0; i < value.size(); ++i) {
      out.push_back(String(value[i], field + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

  std::vector<double> Doubles(const json& value, const std::string& field, size_t expected) const {
    if (!value.is_array()) Fail(field, "expected an array of numbers, got " + TypeName(value));
    if (value.size() != expected) {
      Fail(field, "expected " + std::to_string(expected) + " numbers, got " +
                      std::to_string(value.size()));
    }
    std::vector<double> out(value.size());
    for (size_t i = 0; i < value.size(); ++i) {
      out[i] = Double(value[i], field + "[" + std::to_string(i) + "]");
    }
    return out;
  }

  const json& Array(const json& object, const std::string& key, const std::string& field) const {
    const json& value = Member(object, key, field);
    if (!value.is_array()) Fail(field, "expected an array, got " + TypeName(value));
    return value;
  }

 private:
  static std::string TypeName(const json& value) { return value.type_name(); }

  const std::string& origin_;
  int line_;
};

TraceHeader ParseHeader(const LineReader& in, const json& j) {
  if (in.String(in.Member(j, "trace", "trace"), "trace") != "viewaware") {
    in.Fail("trace", "expected \"viewaware\"");
  }
  const int version = in.Int(in.Member(j, "version", "version"), "version");
  if (version != 1) in.Fail("version", "unsupported version " + std::to_string(version));
  TraceHeader header;
  header.stage = in.String(in.Member(j, "stage", "stage"), "stage");
  header.source = in.String(in.Member(j, "source", "source"), "source");
  const json& terms = in.Array(j, "terms", "terms");
  for (size_t i = 0; i < terms.size(); ++i) {
    const std::string field = "terms[" + std::to_string(i) + "]";
    TermInfo term;
    term.name = in.String(in.Member(terms[i], "name", field + ".name"), field + ".name");
    term.weight = in.Double(in.Member(terms[i], "weight", field + ".weight"), field + ".weight");
    header.terms.push_back(term);
  }
  const json& blocks = in.Array(j, "parameter_blocks", "parameter_blocks");
  for (size_t i = 0; i < blocks.size(); ++i) {
    const std::string field = "parameter_blocks[" + std::to_string(i) + "]";
    ParameterBlockInfo block;
    block.name = in.String(in.Member(blocks[i], "name", field + ".name"), field + ".name");
    block.labels =
        in.Strings(in.Member(blocks[i], "labels", field + ".labels"), field + ".labels");
    header.parameter_blocks.push_back(block);
  }
  const json& residuals = in.Array(j, "residual_blocks", "residual_blocks");
  for (size_t i = 0; i < residuals.size(); ++i) {
    const std::string field = "residual_blocks[" + std::to_string(i) + "]";
    ResidualBlockInfo block;
    block.id = in.Int(in.Member(residuals[i], "id", field + ".id"), field + ".id");
    block.term = in.String(in.Member(residuals[i], "term", field + ".term"), field + ".term");
    block.constraint = in.String(in.Member(residuals[i], "constraint", field + ".constraint"),
                                 field + ".constraint");
    block.components = in.Strings(
        in.Member(residuals[i], "components", field + ".components"), field + ".components");
    header.residual_blocks.push_back(block);
  }
  return header;
}

IterationRecord ParseIteration(const LineReader& in, const json& j, const TraceHeader& header,
                               size_t index) {
  const std::string prefix = "iterations[" + std::to_string(index) + "].";
  auto member = [&](const char* key) -> const json& { return in.Member(j, key, prefix + key); };
  IterationRecord record;
  record.iteration = in.Int(member("iteration"), prefix + "iteration");
  if (!member("accepted").is_boolean()) in.Fail(prefix + "accepted", "expected true or false");
  record.accepted = member("accepted").get<bool>();
  record.cost = in.Double(member("cost"), prefix + "cost");
  const json& terms = member("terms");
  if (!terms.is_object()) in.Fail(prefix + "terms", "expected an object {name: cost}");
  for (auto it = terms.begin(); it != terms.end(); ++it) {
    bool known = false;
    for (const TermInfo& term : header.terms) known |= term.name == it.key();
    if (!known) in.Fail(prefix + "terms." + it.key(), "not a term of the header");
  }
  for (const TermInfo& term : header.terms) {
    record.terms.push_back(in.Double(in.Member(terms, term.name, prefix + "terms." + term.name),
                                     prefix + "terms." + term.name));
  }
  record.gradient_norm = in.Double(member("gradient_norm"), prefix + "gradient_norm");
  record.step_norm = in.Double(member("step_norm"), prefix + "step_norm");
  record.trust_region_radius =
      in.Double(member("trust_region_radius"), prefix + "trust_region_radius");
  record.time_s = in.Double(member("time_s"), prefix + "time_s");
  size_t parameter_count = 0;
  for (const ParameterBlockInfo& block : header.parameter_blocks) {
    parameter_count += block.labels.size();
  }
  record.parameters = in.Doubles(member("parameters"), prefix + "parameters", parameter_count);
  record.residuals =
      in.Doubles(member("residuals"), prefix + "residuals", header.residual_blocks.size());
  return record;
}

SolveSummary ParseSummary(const LineReader& in, const json& j) {
  if (!j.is_object()) in.Fail("summary", "expected an object");
  auto member = [&](const char* key) -> const json& {
    return in.Member(j, key, std::string("summary.") + key);
  };
  SolveSummary summary;
  const std::string termination = in.String(member("termination"), "summary.termination");
  if (!TerminationFromString(termination, &summary.termination)) {
    in.Fail("summary.termination", "unknown termination '" + termination +
                                       "' (NOT_RUN, CONVERGENCE, NO_CONVERGENCE, USER_STOP, "
                                       "FAILURE)");
  }
  summary.message = in.String(member("message"), "summary.message");
  summary.iterations = in.Int(member("iterations"), "summary.iterations");
  summary.initial_cost = in.Double(member("initial_cost"), "summary.initial_cost");
  summary.final_cost = in.Double(member("final_cost"), "summary.final_cost");
  summary.time_s = in.Double(member("time_s"), "summary.time_s");
  return summary;
}

}  // namespace

int Trace::TermIndex(const std::string& name) const {
  for (size_t i = 0; i < header.terms.size(); ++i) {
    if (header.terms[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void TraceRecorder::OnStart(const TraceHeader& header) {
  TraceRecorder::OnStartOwning(TraceHeader(header));
}

void TraceRecorder::OnStartOwning(TraceHeader&& header) {
  trace_ = Trace();
  trace_.header = std::move(header);
  trace_.iterations.reserve(kReservedIterations);
}

ObserverAction TraceRecorder::OnIteration(const IterationRecord& record) {
  trace_.iterations.push_back(record);
  return ObserverAction::kContinue;
}

void TraceRecorder::OnFinish(const SolveSummary& summary) { trace_.summary = summary; }

void TraceListRecorder::OnStart(const TraceHeader& header) {
  TraceListRecorder::OnStartOwning(TraceHeader(header));
}

void TraceListRecorder::OnStartOwning(TraceHeader&& header) {
  traces_.emplace_back();
  traces_.back().header = std::move(header);
  traces_.back().iterations.reserve(kReservedIterations);
}

ObserverAction TraceListRecorder::OnIteration(const IterationRecord& record) {
  traces_.back().iterations.push_back(record);
  return ObserverAction::kContinue;
}

void TraceListRecorder::OnFinish(const SolveSummary& summary) { traces_.back().summary = summary; }

std::string TraceToJsonLines(const Trace& trace) {
  std::string out = HeaderToJson(trace.header).dump();
  out += '\n';
  for (const IterationRecord& record : trace.iterations) {
    out += IterationToJson(trace.header, record).dump();
    out += '\n';
  }
  out += ojson{{"summary", SolveSummaryToJson(trace.summary)}}.dump();
  out += '\n';
  return out;
}

std::string TracesToJsonLines(const std::vector<Trace>& traces) {
  std::string out;
  for (const Trace& trace : traces) out += TraceToJsonLines(trace);
  return out;
}

std::vector<Trace> ParseTraces(const std::string& text, const std::string& origin) {
  std::vector<Trace> traces;
  bool open = false;  // a header was read and its summary not yet
  std::istringstream stream(text);
  std::string line;
  int line_number = 0;
  while (std::getline(stream, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const LineReader in(origin, line_number);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {  // parse_error, out_of_range (number overflow)
      in.Fail("json", "malformed JSON: " + DescribeJsonParseError(e));
    }
    if (!j.is_object()) in.Fail("json", "expected one JSON object per line");
    if (j.contains("trace")) {
      if (open) in.Fail("trace", "a new header before the summary of the previous trace");
      traces.emplace_back();
      traces.back().header = ParseHeader(in, j);
      open = true;
    } else if (j.contains("summary")) {
      if (!open) in.Fail("summary", "a summary without a header line before it");
      traces.back().summary = ParseSummary(in, j["summary"]);
      open = false;
    } else {
      if (!open) in.Fail("iteration", "an iteration line without a header line before it");
      Trace& trace = traces.back();
      trace.iterations.push_back(
          ParseIteration(in, j, trace.header, trace.iterations.size()));
    }
  }
  if (open) {
    throw InputError(origin, "line " + std::to_string(line_number) + ": summary",
                     "the last trace has no summary line (truncated file?)");
  }
  return traces;
}

std::vector<Trace> ReadTraces(const std::string& path) {
  return ParseTraces(ReadFileToString(path), path);
}

void WriteTraces(const std::string& path, const std::vector<Trace>& traces) {
  WriteFileAtomically(path, TracesToJsonLines(traces));
}

}  // namespace viewaware
