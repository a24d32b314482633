#pragma once
/// \file What every JSON output carries and how it is written: the provenance object (docs/formats.md)
/// and an atomic JSON writer.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fuselab {

/// The provenance object of every JSON output: FuseLab's version and commit, the seed, the hash of
/// the inputs' names and bytes, and the inputs. How the outputs were asked for (--jobs, --out,
/// --shard) is left out: it does not change them.
nlohmann::json provenance(const std::vector<std::string>& files, std::uint64_t seed);

/// Writes JSON (2-space indent, trailing newline) atomically (write_file_atomic).
void write_json(const std::string& path, const nlohmann::json& j);

}  // namespace fuselab
