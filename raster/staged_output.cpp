#include <spanshade_raster/error.hpp>
#include <spanshade_raster/staged_output.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace spanshade::raster {

StagedOutputs::~StagedOutputs() {
  for (const Entry& e : entries_) std::remove(e.temp.c_str());
}

std::string StagedOutputs::stage(const std::string& final_path) {
  // Same directory as the final file, so that rename() is atomic and cannot cross file systems.
  const std::string temp = final_path + ".partial-" + std::to_string(getpid()) + "-" + std::to_string(entries_.size());
  entries_.push_back({temp, final_path});
  return temp;
}

void StagedOutputs::commit() {
  std::vector<Entry> pending;
  pending.swap(entries_);
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (std::rename(pending[i].temp.c_str(), pending[i].final_path.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      for (std::size_t j = i; j < pending.size(); ++j) std::remove(pending[j].temp.c_str());
      fail(pending[i].final_path, "cannot rename the finished output into place: " + why);
    }
  }
}

}  // namespace spanshade::raster
