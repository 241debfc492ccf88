#include "viewaware/file_io.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "viewaware/errors.h"

namespace viewaware {

namespace fs = std::filesystem;

std::string ReadFileToString(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path, "",
                     fs::exists(path, ec) ? "cannot be opened for reading" : "no such file");
  }
  // One read into a string of the file's size (a stringstream would copy it twice more).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::string bytes;
  if (size > 0) {
    bytes.resize(static_cast<size_t>(size));
    in.read(bytes.data(), size);
    bytes.resize(static_cast<size_t>(in.gcount()));
  } else {  // not seekable (a pipe): read it as a stream
    std::ostringstream buffer;
    buffer << in.rdbuf();
    bytes = buffer.str();
  }
  if (in.bad()) throw InputError(path, "", "read failed");
  return bytes;
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(path, "", "cannot create its folder: " + ec.message());
  }
  const std::string temp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  {
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file) throw InputError(path, "", std::string("cannot write: ") + std::strerror(errno));
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    const bool closed = std::fclose(file) == 0;
    if (!written || !closed) {
      std::remove(temp.c_str());
      throw InputError(path, "", "write failed (disk full?)");
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::remove(temp.c_str());
    throw InputError(path, "", "cannot replace the file: " + ec.message());
  }
}

}  // namespace viewaware
