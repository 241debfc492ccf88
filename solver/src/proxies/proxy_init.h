// Private: the initial cuboids of §3.2 (proxy_init.cpp), which FitProxies computes unless
// ProxyFitOptions::initial gives them; exposed for the tests and the benchmarks.
#pragma once

#include <string>
#include <vector>

#include "viewaware/proxies.h"

namespace viewaware::internal {

// Lifts one cuboid per component (in component order) from its silhouette under the
// calibrated camera. Parts are processed so that supports (On partners) and Side partners
// come first. False with the reason in *why, "FILE: components[back#1]: silhouette too small
// to fit a cuboid ...", for a silhouette that is too small or degenerate, an uncalibrated
// camera or invalid options ("ProxyInitOptions: ...").
bool InitialCuboids(const ProxyInitOptions& options, const Camera& camera, const CategorySpec& spec,
                    const ImageObject& object, std::vector<ProxyInit>* init, std::string* why);

}  // namespace viewaware::internal
