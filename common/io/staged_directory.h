#pragma once
// A folder of outputs that replaces the previous run's folder whole (issue 25): written under
// <parent>/.<name>.tmp-<pid>/ and swapped in by commit(), so that the folder never mixes the
// files of two runs (a run that writes fewer frames leaves none of the earlier run's beside its
// own). A killed writer's staging folder (its pid gone) is removed by the next writer.
#include <filesystem>

namespace lwir::io {

class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path final_path);
  ~StagedDirectory();  // removes the staging folder unless committed
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where to write: the staging folder, created empty.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  // The previous folder is renamed aside, the staging folder renamed into its place, and the
  // previous one removed.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace lwir::io
