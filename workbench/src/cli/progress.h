// Terminal progress for long CLI jobs: a bar redrawn in place when stderr is a terminal, a
// line every 10 % otherwise (CI logs). Ctrl-C asks the job to stop: Update() then returns
// false, the job finishes the item in hand (never leaving a half-written file) and returns.
#pragma once

#include <string>

namespace viewaware::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, int total);
  ~ProgressBar();  // ends the bar's line

  // Shows `done` of `total`; returns false once the user has pressed Ctrl-C.
  bool Update(int done, const std::string& detail = "");
  bool cancelled() const;

 private:
  std::string label_;
  int total_;
  int last_decile_ = -1;
  bool tty_;
};

}  // namespace viewaware::cli
