// Output files that appear only when everything succeeded: each is written under a temporary name beside
// its final path and renamed into place by commit(); on error (or without commit) the temporaries are
// removed, so a failed command leaves no partial or stale-looking output behind.
#pragma once

#include <string>
#include <vector>

namespace spanshade::raster {

class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs();  // removes whatever was staged and not committed

  // The temporary path to write instead of final_path.
  std::string stage(const std::string& final_path);
  // Renames every staged file to its final path. Throws Error if a rename fails (the rest are removed).
  void commit();

 private:
  struct Entry {
    std::string temp, final_path;
  };
  std::vector<Entry> entries_;
};

}  // namespace spanshade::raster
