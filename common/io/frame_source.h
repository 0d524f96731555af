#pragma once
// Where a stage's input frames come from: one image file, a directory (searched recursively), a
// glob, or an HDF5 stack `file.h5[:/dataset]` of [frames][height][width] (or one [height][width]
// frame). Each frame has a name: its path relative to the directory (or the glob's fixed
// prefix) without the extension, or `frame_00000` for stack entries.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace lwir::io {

struct FrameSource {
  bool is_stack = false;
  std::string stack_path, dataset;  // stacks
  std::vector<std::string> files;   // image files, sorted
  std::vector<std::string> names;   // one per frame (stacks: filled by read_stack)
  std::string label;                // for messages: what the user gave
};

// Throws RuntimeError naming `spec` when nothing matches or the file is missing.
FrameSource resolve_frame_source(const std::string& spec, const std::string& default_dataset);

// Image extensions read as frames from directories and globs.
bool is_frame_image(const std::filesystem::path& path);

struct FrameStack {
  std::size_t count = 0;
  int width = 0, height = 0;
  std::vector<float> values;  // [count][height][width]
};
// Reads a stack source whole (names become frame_00000, ...).
FrameStack read_stack(FrameSource& source);

}  // namespace lwir::io
