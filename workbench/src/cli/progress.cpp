#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>

namespace viewaware::cli {

namespace {

std::atomic<bool> g_interrupted{false};

void OnInterrupt(int) { g_interrupted = true; }

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted = false;
  previous_ = std::signal(SIGINT, OnInterrupt);
  if (previous_ == SIG_ERR) previous_ = SIG_DFL;
}

InterruptScope::~InterruptScope() { std::signal(SIGINT, previous_); }

const std::atomic<bool>* InterruptScope::flag() const { return &g_interrupted; }

ProgressBar::ProgressBar(std::string label, int total, const InterruptScope* interrupt)
    : label_(std::move(label)),
      total_(std::max(1, total)),
      tty_(::isatty(STDERR_FILENO)),
      own_interrupt_(interrupt == nullptr ? std::make_unique<InterruptScope>() : nullptr),
      interrupt_(interrupt == nullptr ? own_interrupt_.get() : interrupt) {}

ProgressBar::~ProgressBar() {
  if (tty_) std::fprintf(stderr, "\n");
}

bool ProgressBar::cancelled() const { return interrupt_->interrupted(); }

void ProgressBar::Draw(int done, const std::string& detail) {
  const double fraction = std::clamp(double(done) / total_, 0.0, 1.0);
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth + 0.5);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %d/%d %-24.24s", label_.c_str(), filled,
                 "##############################", kWidth - filled, "",
                 static_cast<int>(fraction * 100 + 0.5), done, total_, detail.c_str());
    std::fflush(stderr);
  } else {
    const int decile = static_cast<int>(fraction * 10);
    if (decile != last_decile_) {
      last_decile_ = decile;
      std::fprintf(stderr, "%s: %d/%d\n", label_.c_str(), done, total_);
    }
  }
}

bool ProgressBar::Update(int done, const std::string& detail) {
  Draw(done, detail);
  const bool interrupted = interrupt_->interrupted();
  if (interrupted) {
    std::fprintf(stderr, "%s%s: cancelled after %d of %d\n", tty_ ? "\n" : "", label_.c_str(),
                 done, total_);
    tty_ = false;
  }
  return !interrupted;
}

}  // namespace viewaware::cli
