// Whole-file reads and atomic writes (infrastructure, no section of the paper). Every output
// file of the project goes through WriteFileAtomically: the bytes land in a temporary file
// beside the target, which is then renamed over it, so a crash or an error never leaves a
// half-written file.
#pragma once

#include <string>

namespace viewaware {

// Reads a whole file. Throws InputError(path, "", reason) when it cannot.
std::string ReadFileToString(const std::string& path);

// Writes `bytes` to `path` through a temporary file and rename(2). Creates missing parent
// folders. Throws InputError(path, "", reason) on failure; the target is then untouched.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace viewaware
