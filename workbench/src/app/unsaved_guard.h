// Asking before unsaved annotation edits are lost (issue 30 item 2): File > Quit, Ctrl+Q and
// the window's close button, opening another file (dialog, recent files, a drop) and
// selecting another image of the dataset all go through UnlessUnsaved. With nothing unsaved
// the action runs at once; otherwise it waits for the user's answer in a modal: Save (then
// the action), Discard (the action), Cancel (nothing). Scripts and the command line open
// files directly: they are not asked.
#pragma once

#include <functional>
#include <string>

namespace viewaware::app {

struct AppState;

// An action held back until the user answers.
struct UnsavedQuestion {
  std::string action;                      // what would lose the edits: "quit", "open chair_02.json"
  std::function<void(AppState*)> then;     // run on Save (once saved) or Discard
};

enum class UnsavedAnswer { kSave, kDiscard, kCancel };

// Whether the open annotation has edits its file does not hold.
bool HasUnsavedEdits(const AppState& state);
// Runs `then` now when nothing unsaved would be lost; else asks first (AppState::unsaved).
void UnlessUnsaved(AppState* state, const std::string& action, std::function<void(AppState*)> then);
// The user's answer to the question asked. Save of a never-saved photo's annotation opens
// the Save dialog instead (the action is dropped: the user repeats it once saved); a save
// that fails keeps the edits and drops the action.
void AnswerUnsaved(AppState* state, UnsavedAnswer answer);
// Quit through the question (File > Quit, Ctrl+Q, the window manager's close).
void RequestQuit(AppState* state);

// The modal, while a question is asked: Save (S), Discard (D), Cancel (Escape).
void DrawUnsavedQuestion(AppState* state);

}  // namespace viewaware::app
