// libFuzzer target: the model file reader (ParseBnModelFile) and its writer (a model read
// back writes the same text), then the likelihood, the posterior and the enumeration on an
// accepted model: the reader's checks are what make a model safe to use, so an accepted file
// must never crash, hang or hit UB in them. Bad input must end in InputError.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "viewaware/synthesis.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace viewaware;
  const auto written = [](const BnModelFile& file) {
    return BnModelToJson(file.model, file.data, file.has_search ? &file.search : nullptr).dump(1);
  };
  const auto file = fuzz::ReadAndRoundTrip(data, size, "model: a read model writes back the same text",
                                           ParseBnModelFile, written);
  if (!file) return 0;
  const double log_likelihood = LogLikelihood(file->model, file->data);
  fuzz::Require(!std::isnan(log_likelihood), "model: the likelihood of an accepted model is a number");
  ComputePosterior(file->model, file->data);
  EnumerationOptions options;
  options.max_leaves = 20000;
  options.max_sets = 1000;
  EnumerationSummary summary;
  double total = 0.0;
  for (const ComponentSet& set : EnumerateComponentSets(options, file->model, file->data, &summary)) {
    fuzz::Require(set.probability > 0.0 && set.sources.size() == file->model.types.size(),
                  "model: enumerated sets have a probability and a source per type");
    total += set.probability;
  }
  fuzz::Require(summary.message.empty(), "model: an accepted model enumerates");
  fuzz::Require(total <= 1.0 + 1e-3, "model: the enumerated probabilities sum to at most 1");
  return 0;
}
