// Reading a whole input file without trusting what the path names: only regular files, and a bounded size.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/result.h"

namespace ff {

// What a path is, for messages: "a directory", "a FIFO", "a character device", "a block device", "a socket",
// "a regular file"; "missing" when it does not exist (or cannot be examined).
std::string file_kind(const std::filesystem::path& path);

// Reads the whole file at `path`. A directory, FIFO, device or socket is refused before it is opened (a FIFO
// would block, /dev/zero would never end), and checked again on the open descriptor, so a path swapped in
// between is caught too; so is a file of more than `max_bytes` bytes. The error message says what is wrong
// without the path ("cannot open: No such file or directory", "cannot open: a FIFO, not a regular file",
// "too large: 5000000 bytes, more than the limit of 4194304"), for the caller to prefix with the file.
Result<std::vector<unsigned char>> read_regular_file(const std::filesystem::path& path, uint64_t max_bytes);

}  // namespace ff
