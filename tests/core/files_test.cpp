// core/files.h: write_file_atomic leaves the whole new content or the whole old one and never a
// temporary beside it; read_file, prepare_output_dir, the temporaries' registry and their cleanup,
// data_dir and resolve_data_path.
#include "core/files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  TempDir() {
    static int n = 0;
    path = fs::temp_directory_path() / ("fuselab_files_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

bool has_temp(const fs::path& dir) {
  for (const std::string& n : names_in(dir))
    if (n.find(".tmp.") != std::string::npos) return true;
  return false;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(WriteFileAtomic, WritesTheWholeContentAndNoTemporary) {
  TempDir d;
  const fs::path p = d.path / "out.csv";
  write_file_atomic(p, "a,b\n1,2\n");
  EXPECT_EQ(bytes_of(p), "a,b\n1,2\n");
  EXPECT_EQ(names_in(d.path), (std::vector<std::string>{"out.csv"}));
  // binary content with NULs and 1 MiB of it
  std::string big(1 << 20, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>((i * 7919) % 256);
  write_file_atomic(p, big);
  EXPECT_EQ(bytes_of(p), big);
  EXPECT_EQ(read_file(p), big);
  write_file_atomic(p, "");
  EXPECT_TRUE(fs::exists(p));
  EXPECT_EQ(fs::file_size(p), 0u);
  EXPECT_FALSE(has_temp(d.path));
}

TEST(WriteFileAtomic, ReplacesTheOldContentWhole) {
  TempDir d;
  const fs::path p = d.path / "report.md";
  write_file_atomic(p, std::string(1000, 'o'));
  write_file_atomic(p, "new");
  EXPECT_EQ(bytes_of(p), "new");  // no tail of the longer old content
  EXPECT_EQ(names_in(d.path), (std::vector<std::string>{"report.md"}));
}

TEST(WriteFileAtomic, AFailedWriteLeavesTheOldAndNoTemporary) {
  TempDir d;
  // the target is a non-empty folder: the temporary is written, the rename fails
  const fs::path target = d.path / "taken";
  fs::create_directories(target);
  write_file_atomic(target / "old.txt", "old");
  EXPECT_THROW(write_file_atomic(target, "new"), RunError);
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(bytes_of(target / "old.txt"), "old");
  EXPECT_EQ(names_in(d.path), (std::vector<std::string>{"taken", "taken/old.txt"}));
  // the folder does not exist: nothing is written at all
  EXPECT_THROW(write_file_atomic(d.path / "missing" / "x.csv", "x"), RunError);
  EXPECT_FALSE(fs::exists(d.path / "missing"));
  EXPECT_FALSE(has_temp(d.path));
}

TEST(CopyFileAtomic, CopiesEveryByteAndAMissingSourceWritesNothing) {
  TempDir d;
  std::string bytes;
  for (int i = 0; i < 70000; ++i) bytes += static_cast<char>(i * 37 % 256);  // every byte value, 70 kB
  write_file_atomic(d.path / "from.bin", bytes);
  copy_file_atomic(d.path / "from.bin", d.path / "to.bin");
  EXPECT_TRUE(bytes_of(d.path / "to.bin") == bytes);
  copy_file_atomic(d.path / "from.bin", d.path / "to.bin");  // over an existing copy
  EXPECT_TRUE(bytes_of(d.path / "to.bin") == bytes);
  EXPECT_THROW(copy_file_atomic(d.path / "none.bin", d.path / "none_copy.bin"), InputError);
  EXPECT_FALSE(fs::exists(d.path / "none_copy.bin"));
  EXPECT_FALSE(has_temp(d.path));
}

TEST(ReadFile, MissingAndFolderAreInputErrors) {
  TempDir d;
  const fs::path missing = d.path / "nope.yaml";
  EXPECT_INPUT_ERROR(read_file(missing), missing.string(), 0, "cannot read file");
  EXPECT_INPUT_ERROR(read_file(d.path), d.path.string(), 0, "is a directory, not a file");
}

TEST(PrepareOutputDir, CreatesRefusesAndForces) {
  TempDir d;
  const fs::path out = d.path / "a" / "b";
  prepare_output_dir(out, false);  // created, parents too
  EXPECT_TRUE(fs::is_directory(out));
  prepare_output_dir(out, false);  // empty: fine
  write_file_atomic(out / "x.csv", "x");
  fs::create_directories(out / "sub");
  write_file_atomic(out / "sub" / "y.csv", "y");
  EXPECT_INPUT_ERROR(prepare_output_dir(out, false), "--out", 0, out.string() + " is not empty (use --force");
  EXPECT_TRUE(fs::exists(out / "x.csv"));  // untouched
  prepare_output_dir(out, true);
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));
  const fs::path file = d.path / "file";
  write_file_atomic(file, "f");
  EXPECT_INPUT_ERROR(prepare_output_dir(file, true), "--out", 0, file.string() + " exists and is not a folder");
  EXPECT_EQ(bytes_of(file), "f");
}

TEST(TempFiles, RegisteredOnesAreRemovedUnregisteredOnesKept) {
  TempDir d;
  const fs::path a = d.path / "a.tmp.1", b = d.path / "b.tmp.1";
  write_file_atomic(a, "a");
  write_file_atomic(b, "b");
  register_temp_file(a);
  register_temp_file(b);
  unregister_temp_file(b);
  remove_registered_temp_files();
  EXPECT_FALSE(fs::exists(a));
  EXPECT_TRUE(fs::exists(b));
  unregister_temp_file(a);
}

TEST(TempFiles, RemoveTempFilesOfOneProcess) {
  TempDir d;
  fs::create_directories(d.path / "units");
  for (const char* n : {"a.csv.tmp.4242", "units/u1.json.tmp.4242", "b.csv.tmp.42421", "c.csv.tmp.424", "d.csv", ".tmp.4242"})
    write_file_atomic(d.path / n, "x");
  remove_temp_files_of(d.path, 4242);
  EXPECT_EQ(names_in(d.path),
            (std::vector<std::string>{".tmp.4242", "b.csv.tmp.42421", "c.csv.tmp.424", "d.csv", "units"}));
}

// Sets an environment variable for the scope, restoring the old value after.
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value, 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  const char* name_;
  std::optional<std::string> old_;
};

TEST(DataDir, EnvironmentFirstThenTheSourceTree) {
  {
    ScopedEnv env("FUSELAB_DATA_DIR", "/opt/fuselab-data");
    EXPECT_EQ(data_dir(), fs::path("/opt/fuselab-data"));
  }
  {
    ScopedEnv env("FUSELAB_DATA_DIR", "");  // empty: as if unset
    EXPECT_TRUE(fs::equivalent(data_dir(), FUSELAB_SOURCE_DIR));
  }
  ScopedEnv env("FUSELAB_DATA_DIR", nullptr);
  const fs::path d = data_dir();
  EXPECT_TRUE(fs::equivalent(d, FUSELAB_SOURCE_DIR));  // a build tree: no PREFIX/share/fuselab
  EXPECT_TRUE(fs::exists(d / "models" / "pioneer3dx" / "pioneer3dx.urdf"));
}

TEST(DataDir, ResolveDataPath) {
  ScopedEnv env("FUSELAB_DATA_DIR", FUSELAB_SOURCE_DIR);
  const std::string rel = "config/pioneer3dx.yaml";
  ASSERT_FALSE(fs::exists(rel)) << "the test runs outside the source tree";
  EXPECT_EQ(resolve_data_path(rel), fs::path(FUSELAB_SOURCE_DIR) / rel);
  EXPECT_EQ(resolve_data_path("/abs/not/there.yaml"), fs::path("/abs/not/there.yaml"));  // absolute: as given
  EXPECT_EQ(resolve_data_path("no/such/file.yaml"), fs::path("no/such/file.yaml"));  // nowhere: as given
  TempDir d;
  const fs::path here = d.path / "local.yaml";
  write_file_atomic(here, "x: 1\n");
  const fs::path cwd = fs::current_path();
  fs::current_path(d.path);
  EXPECT_EQ(resolve_data_path("local.yaml"), fs::path("local.yaml"));  // exists in the current folder
  fs::current_path(cwd);
}

TEST(Version, VersionAndCommitAreSet) {
  const std::string v = fuselab_version();
  int dots = 0;
  for (char c : v) {
    if (c == '.') ++dots;
    else EXPECT_TRUE(c >= '0' && c <= '9') << v;
  }
  EXPECT_EQ(dots, 2) << v;  // MAJOR.MINOR.PATCH
  const std::string c = fuselab_commit();
  EXPECT_FALSE(c.empty());
  if (c != "unknown") {
    const std::string hex = c.substr(0, c.find('-'));
    EXPECT_EQ(hex.size(), 12u) << c;
    EXPECT_EQ(hex.find_first_not_of("0123456789abcdef"), std::string::npos) << c;
  }
}

}  // namespace
}  // namespace fuselab
