// The shared test helpers themselves (tests/common/test_support.h): TempDir, data_dir(), FF_REQUIRE_FILE.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "test_support.h"

namespace ff {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// Sets (or, with nullptr, unsets) an environment variable for one scope and puts the old value back.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value) ::setenv(name, value, 1);
        else ::unsetenv(name);
    }
    ~ScopedEnv() {
        if (old_) ::setenv(name_, old_->c_str(), 1);
        else ::unsetenv(name_);
    }

  private:
    const char* name_;
    std::optional<std::string> old_;
};

TEST(TestSupport, TempDirIsFreshUniqueAndRemoved) {
    fs::path kept;
    {
        TempDir a, b;
        EXPECT_NE(a.path(), b.path());
        EXPECT_TRUE(fs::is_directory(a.path()));
        EXPECT_EQ(a.entries(), 0u);
        EXPECT_EQ(a.path().parent_path(), (fs::temp_directory_path() / "x").parent_path());
        EXPECT_TRUE(a.path().filename().string().starts_with("ff_TestSupport_TempDirIsFreshUniqueAndRemoved_"))
            << a.path();
        const fs::path f = a.write("sub/dir/f.bin", std::string("x\0y", 3));
        EXPECT_EQ(f, a.path() / "sub/dir/f.bin");
        EXPECT_EQ(test::read_file(f), std::string("x\0y", 3));
        EXPECT_EQ(a.entries(), 1u);
        fs::create_directories(a.path() / "locked" / "inner");
        fs::permissions(a.path() / "locked", fs::perms::owner_read);  // removed all the same
        kept = a.path();
    }
    EXPECT_FALSE(fs::exists(kept));
}

TEST(TestSupport, ReadFileOfMissingFileIsEmpty) {
    TempDir dir;
    EXPECT_EQ(test::read_file(dir.path() / "nope"), "");
}

TEST(TestSupport, DataDirPrefersFfDataDir) {
    {
        ScopedEnv data("FF_DATA_DIR", "/some/data");
        EXPECT_EQ(test::data_dir(), fs::path("/some/data"));
    }
    {
        ScopedEnv data("FF_DATA_DIR", nullptr);
        ScopedEnv src("FF_SOURCE_DIR", "/repo/filiform");
        EXPECT_EQ(test::source_dir(), fs::path("/repo/filiform"));
        EXPECT_EQ(test::data_dir(), fs::path("/repo/shared/data"));
    }
    {
        // Neither set: next to the source folder this build was configured from, never a fixed path.
        ScopedEnv data("FF_DATA_DIR", "");
        ScopedEnv src("FF_SOURCE_DIR", nullptr);
        EXPECT_TRUE(fs::exists(test::source_dir() / "tests" / "common" / "test_support.h")) << test::source_dir();
        EXPECT_EQ(test::data_dir(), (test::source_dir() / ".." / "shared" / "data").lexically_normal());
    }
}

TEST(TestSupport, MissingFileReasonNamesTheFileAndTheFolder) {
    TempDir dir;
    const fs::path present = dir.write("here.txt", "x");
    EXPECT_EQ(test::missing_file_reason(present), "");
    {
        ScopedEnv data("FF_DATA_DIR", dir.path().c_str());
        const std::string why = test::missing_file_reason(dir.path() / "teapot.gltf");
        EXPECT_NE(why.find("data file " + (dir.path() / "teapot.gltf").string() + " not found"), std::string::npos)
            << why;
        EXPECT_NE(why.find("FF_DATA_DIR"), std::string::npos) << why;
        EXPECT_EQ(why.find("does not exist"), std::string::npos) << why;  // the folder is there
    }
    {
        const fs::path gone = dir.path() / "no_data";
        ScopedEnv data("FF_DATA_DIR", gone.c_str());
        const std::string why = test::missing_file_reason(gone / "Fox.glb");
        EXPECT_NE(why.find((gone / "Fox.glb").string()), std::string::npos) << why;
        EXPECT_NE(why.find("the data folder " + gone.string() + " does not exist"), std::string::npos) << why;
    }
    const std::string other = test::missing_file_reason(dir.path() / "elsewhere.txt");
    EXPECT_TRUE(other.starts_with("file ")) << other;
}

}  // namespace
}  // namespace ff
