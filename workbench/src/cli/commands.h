// The `viewaware` subcommands. Each Register* adds one subcommand to the CLI11 app; its
// callback runs the command and stores the process exit code:
//   0 success, 1 the solver ran but did not converge or the result is unusable,
//   2 bad input or usage.
// With --json a command prints exactly one JSON object on stdout; human messages go to stderr.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace viewaware::cli {

constexpr int kExitOk = 0;
constexpr int kExitUnusable = 1;
constexpr int kExitBadInput = 2;

// Runs `body`, mapping InputError (and any std::exception) to a one-line message on stderr
// and exit code 2. Returns the exit code.
int RunGuarded(const std::function<int()>& body);

void RegisterDemo(CLI::App& app, int* exit_code);
void RegisterImport(CLI::App& app, int* exit_code);
void RegisterInspect(CLI::App& app, int* exit_code);
void RegisterCalibrate(CLI::App& app, int* exit_code);
void RegisterFit(CLI::App& app, int* exit_code);
void RegisterEvaluate(CLI::App& app, int* exit_code);
void RegisterCompose(CLI::App& app, int* exit_code);
void RegisterEvaluateCompose(CLI::App& app, int* exit_code);
void RegisterTrain(CLI::App& app, int* exit_code);
void RegisterSynthesize(CLI::App& app, int* exit_code);
void RegisterLines(CLI::App& app, int* exit_code);

}  // namespace viewaware::cli
