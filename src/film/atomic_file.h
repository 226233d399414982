// Output files written whole or not at all: into a temporary file beside the target, then
// renamed over it, so that a reader (or an interrupted render) never sees a partial file.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace pmj {

// Throws std::runtime_error naming `path` when it exists and is not a regular file (a
// symbolic link, a device, a folder): renaming over it would replace it with a file.
void check_output_path(const std::string& path);

// `write(temporary)` writes the file under a temporary name ending in `extension` (which
// tells image libraries the format); it is then renamed over `path`. A failure removes the
// temporary and throws std::runtime_error naming `path` and the cause.
void write_atomically(const std::string& path, std::string_view extension,
                      const std::function<void(const std::string& temporary)>& write);

}  // namespace pmj
