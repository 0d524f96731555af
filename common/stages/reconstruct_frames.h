#pragma once
// The frames `reconstruct` reads and the files it names: a frame source read one frame at a time
// (stack entries from memory, images from disk) with each frame's problem, the flat-field stacks
// of the two-point NUC, the 8-bit previews and the output names of `--input` runs.
#include <filesystem>
#include <string>
#include <vector>

#include "common/io/frame_source.h"

namespace lwir::stages {

// One input frame as floats [height][width], or why it cannot be used.
struct LoadedFrame {
  std::vector<float> values;
  std::string problem;
};

class FrameReader {
 public:
  explicit FrameReader(io::FrameSource& source);
  std::size_t count() const { return source_.names.size(); }
  const std::string& name(std::size_t k) const { return source_.names[k]; }
  std::string location(std::size_t k) const;
  // Frame k, checked for its size, finite values and saturation (recon::frame_problem).
  LoadedFrame load(std::size_t k, int width, int height, double saturation_level) const;

 private:
  io::FrameSource& source_;
  io::FrameStack stack_;
};

// The user's frames as inputs by content (common/io/input_files.h): each file (or the stack) and,
// for a directory or a glob, the listing of its folder.
void note_frame_source(const std::string& spec, const io::FrameSource& source);

// All frames of a flat-field source as one stack (images or an HDF5 stack); a RuntimeError names
// the first unusable frame.
io::FrameStack read_flat_stack(const std::string& spec, const std::string& default_dataset,
                               int width, int height);

// The documented 8-bit preview: the 0.5th..99.5th percentile of the frame mapped to 0..255.
void write_preview(const std::filesystem::path& path, const std::vector<float>& scene, int width,
                   int height);

// The stem of a stack input's outputs: the file's stem and the dataset ("s.h5:/a/b" -> "s_a_b").
std::string stack_stem(const io::FrameSource& source);

// A directory name for the outputs of `--input SPEC`: its last path component without extension
// or dataset ("frames/*.exr" -> "frames", "stack.h5:/sensor" -> "stack").
std::string input_output_name(std::string spec);

}  // namespace lwir::stages
