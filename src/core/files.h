#pragma once
/// \file Output files that are never half-written, and data-file lookup.
#include <filesystem>
#include <string>
#include <vector>

namespace fuselab {

/// Writes `content` to `path` whole: to a temporary name beside it, then renamed.
/// Throws RunError on I/O failure (and removes the temporary).
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// Copies `from` to `to` whole, as write_file_atomic writes (a copy cut short by a full disk leaves nothing).
void copy_file_atomic(const std::filesystem::path& from, const std::filesystem::path& to);

/// Reads a whole file; throws InputError(path, 0, "cannot read file") when it cannot.
std::string read_file(const std::filesystem::path& path);

/// Prepares an output folder: creates it when missing; when it exists and is not empty, throws
/// InputError("--out", ...) unless `force`, in which case its contents are removed.
void prepare_output_dir(const std::filesystem::path& dir, bool force);

/// Temporary files of the running process that are removed if the process is interrupted
/// (SIGINT/SIGTERM): write_file_atomic registers its temporary here while it writes.
void register_temp_file(const std::filesystem::path& p);
void unregister_temp_file(const std::filesystem::path& p);
/// Removes every registered temporary (async-signal-unsafe parts are avoided: unlink only).
void remove_registered_temp_files() noexcept;
/// Removes, anywhere under `dir`, the temporaries write_file_atomic in process `pid` left behind (a
/// process killed by a signal it could not catch has no chance to remove them itself).
void remove_temp_files_of(const std::filesystem::path& dir, int pid);
/// Removes every temporary file (NAME.tmp.PID, any PID) below `dir`: what killed processes left.
void remove_temp_files(const std::filesystem::path& dir);

/// The folder holding FuseLab's data (models/, worlds/, config/): $FUSELAB_DATA_DIR when set, else the
/// installed prefix next to the running executable (PREFIX/share/fuselab), else the source tree.
std::filesystem::path data_dir();
/// Resolves a data path: absolute or existing relative to the current directory as given, else
/// relative to data_dir().
std::filesystem::path resolve_data_path(const std::string& path);

/// FuseLab's version, and the commit it was built from ("unknown" when not built from git).
std::string fuselab_version();
std::string fuselab_commit();

}  // namespace fuselab
