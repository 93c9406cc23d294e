// Output files that appear complete or not at all, and output paths checked before any work is done.
#pragma once

#include <filesystem>
#include <string>

#include "core/result.h"

namespace ff {

// A file written under a temporary name in its destination folder (so the rename into place stays within one
// file system and is atomic); commit() renames it into place, and the destructor removes it otherwise. The
// temporary name is ".NAME.tmpPID-N.EXT" (the real extension last, for libraries that choose a format by it),
// with NAME cut short when the whole would exceed the 255-byte limit on a file name.
class StagedFile {
  public:
    explicit StagedFile(std::filesystem::path final_path);
    StagedFile(StagedFile&& other) noexcept;
    StagedFile& operator=(StagedFile&&) = delete;
    ~StagedFile();

    const std::filesystem::path& path() const { return final_; }
    const std::filesystem::path& temp_path() const { return temp_; }
    // Renames the temporary file into place; an error names the final path.
    Result<void> commit();

  private:
    std::filesystem::path final_, temp_;
    bool done_ = false;  // committed or moved from: nothing to remove
};

// Checks that `path` can be written as an output, before the work that produces it: its folder exists, the path
// is not a folder or another non-regular file (renaming over /dev/null would replace the device), and the folder
// accepts a new file, probed by creating and removing one under a temporary name (permission bits say nothing
// for root, nor for /proc). Errors read "<path>: cannot write: <why>".
Result<void> check_output_path(const std::filesystem::path& path);

// `text` written to a StagedFile for `path`, ready to commit.
Result<StagedFile> stage_text(const std::filesystem::path& path, const std::string& text);

}  // namespace ff
