#include "film/atomic_file.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace pmj {

void check_output_path(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (ec || !std::filesystem::exists(status) || std::filesystem::is_regular_file(status)) return;
  const char* kind = std::filesystem::is_symlink(status)     ? "a symbolic link"
                     : std::filesystem::is_directory(status) ? "a folder"
                                                             : "not a regular file (a device, a pipe or a socket)";
  throw std::runtime_error(path + ": will not write over it: it is " + std::string(kind));
}

void write_atomically(const std::string& path, std::string_view extension,
                      const std::function<void(const std::string& temporary)>& write) {
  check_output_path(path);
  const std::string temporary = path + ".partial" + std::string(extension);
  check_output_path(temporary);
  auto fail = [&](const std::string& cause) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error(path + ": cannot write: " + cause);
  };
  try {
    write(temporary);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) fail(ec.message());
}

}  // namespace pmj
