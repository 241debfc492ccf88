// How many threads OpenCV may use for the solver's image operations.
#pragma once

namespace viewaware {

// The worker threads OpenCV may use for the solver's image operations (cv::setNumThreads;
// 0: none, everything on the calling thread; negative: OpenCV's default). Process-wide, for
// an executable to call before any image work. The CLI sets 0: its images are small, and
// starting OpenCV's thread pool (the first k-means of a major colour asks for it) costs a
// process more than the pool saves. Results do not depend on it.
void SetImageThreads(int threads);

}  // namespace viewaware
