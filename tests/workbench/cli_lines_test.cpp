// `viewaware lines`: a real photo's segments grouped by vanishing point, f with the lens's
// distortion undone, the documented JSON keys, and bad input.
#include <algorithm>
#include <string>

#include "test_util.h"
#include "workbench/cli_run.h"
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

namespace viewaware {
namespace {

using testing::Run;
using testing::RunCli;

// View 12 of the real circle grid (tests/data/real/assist/PROVENANCE.md) and the author's
// distortion; its f is 522.78 px.
const std::string kView12 =
    testing::SourcePath("tests/data/real/assist/ximea_circle_grid/left12.jpg");
constexpr const char* kGridDistortion = "-0.092101,0.185497,0,0,-0.139904";

TEST_CASE("lines --json: the board's two edge directions and f, with the documented keys") {
  const Run run = RunCli("lines " + kView12 + " --json --distortion=" + kGridDistortion);
  REQUIRE(run.exit_code == 0);
  const auto out = nlohmann::ordered_json::parse(run.out);  // one object, nothing else
  std::string keys;
  for (const auto& item : out.items()) keys += item.key() + " ";
  CHECK(keys ==
        "image width height segments groups orthogonal_groups focal_px focal_relative_sigma "
        "principal_point message ");
  CHECK(out["width"] == 640);
  CHECK(out["segments"].size() >= 10);
  REQUIRE(out["groups"].size() >= 2);
  CHECK(out["orthogonal_groups"].get<int>() >= 2);
  for (const auto& group : out["groups"]) CHECK(group["segments"].size() >= 3);
  REQUIRE(out["focal_px"].is_number());
  CHECK(out["focal_px"].get<double>() == doctest::Approx(522.78).epsilon(0.03));
  CHECK(run.err.find(kView12 + ": ") == 0);
}

TEST_CASE("lines: a table without --json, --focal held, bad input exits 2 in one line") {
  const Run table = RunCli("lines " + kView12);
  CHECK(table.exit_code == 0);
  CHECK(table.out.find("group  segments  weight") != std::string::npos);
  const Run held = RunCli("lines " + kView12 + " --json --focal 522.78");
  REQUIRE(held.exit_code == 0);
  CHECK(nlohmann::ordered_json::parse(held.out)["focal_px"].is_null());
  const Run missing = RunCli("lines /no/such.png");
  CHECK(missing.exit_code == 2);
  CHECK(missing.out.empty());
  CHECK(missing.err.find("/no/such.png: ") != std::string::npos);
  CHECK(std::count(missing.err.begin(), missing.err.end(), '\n') == 1);
  CHECK(RunCli("lines " + kView12 + " --focal -3").exit_code == 2);
}

}  // namespace
}  // namespace viewaware
