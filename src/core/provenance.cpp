#include "core/provenance.h"

#include "core/files.h"
#include "core/hash.h"

namespace fuselab {

nlohmann::json provenance(const std::vector<std::string>& files, std::uint64_t seed) {
  Hasher h;
  for (const auto& f : files) {
    h.add(f);
    h.add(read_file(f));
  }
  return {{"fuselab_version", fuselab_version()}, {"commit", fuselab_commit()}, {"seed", seed},
          {"inputs_hash", h.hex()}, {"inputs", files}};
}

void write_json(const std::string& path, const nlohmann::json& j) { write_file_atomic(path, j.dump(2) + "\n"); }

}  // namespace fuselab
