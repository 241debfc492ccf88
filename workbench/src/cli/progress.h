// Terminal progress for long CLI jobs: a bar redrawn in place when stderr is a terminal, a
// line every 10 % otherwise (CI logs). Ctrl-C asks the job to stop: Update() then returns
// false, the job finishes the item in hand (never leaving a half-written file) and returns.
#pragma once

#include <atomic>
#include <memory>
#include <string>

namespace viewaware::cli {

// While it lives, Ctrl-C sets a flag instead of killing the process (the handler before it is
// back afterwards): for a job that checks it (a ProgressBar's, or a solver's cancel flag as
// ComposeOptions::cancel). Not nested.
class InterruptScope {
 public:
  InterruptScope();  // clears the flag
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  const std::atomic<bool>* flag() const;
  bool interrupted() const { return flag()->load(); }

 private:
  void (*previous_)(int) = nullptr;
};

class ProgressBar {
 public:
  // `interrupt`: the command's own scope, when it has one (scopes do not nest); null: the
  // bar's own, for as long as it lives.
  ProgressBar(std::string label, int total, const InterruptScope* interrupt = nullptr);
  ~ProgressBar();  // ends the bar's line

  // Shows `done` of `total`; returns false once the user has pressed Ctrl-C, after a line
  // "LABEL: cancelled after DONE of TOTAL".
  bool Update(int done, const std::string& detail = "");
  // Shows `done` of `total` only: for a job that reads the interrupt flag itself and says
  // in its own words where it stopped.
  void Draw(int done, const std::string& detail = "");
  bool cancelled() const;

 private:
  std::string label_;
  int total_;
  int last_decile_ = -1;
  bool tty_;
  std::unique_ptr<InterruptScope> own_interrupt_;
  const InterruptScope* interrupt_;
};

}  // namespace viewaware::cli
