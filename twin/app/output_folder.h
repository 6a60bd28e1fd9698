// Commands that write a folder of results (twin synth, later twin build) build it beside the
// target and move it into place only when every file is complete, so an error leaves no partial
// output and an earlier result stays untouched until the new one is whole.
#pragma once

#include <filesystem>

namespace twin::app {

class OutputFolder {
 public:
  // Refuses a target that exists and is not a folder. Creates a fresh staging folder beside it.
  explicit OutputFolder(const std::filesystem::path& target);
  ~OutputFolder();  // removes the staging folder unless commit() succeeded
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Where to write now.
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  // Replaces the target with the staging folder (the old target is removed after the swap).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace twin::app
