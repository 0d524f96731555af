#include "common/stages/reconstruct_frames.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "common/core/errors.h"
#include "common/io/image_io.h"
#include "common/io/input_files.h"
#include "common/recon/reconstruct_config.h"

namespace lwir::stages {

namespace fs = std::filesystem;

FrameReader::FrameReader(io::FrameSource& source) : source_(source) {
  if (source.is_stack) stack_ = io::read_stack(source);
}

std::string FrameReader::location(std::size_t k) const {
  return source_.is_stack ? fmt::format("{}:{}[{}]", source_.stack_path, source_.dataset, k)
                          : source_.files[k];
}

LoadedFrame FrameReader::load(std::size_t k, int width, int height, double saturation_level) const {
  LoadedFrame frame;
  if (source_.is_stack) {
    if (stack_.width != width || stack_.height != height) {
      frame.problem = fmt::format("frames are {}x{}, expected {}x{}", stack_.width, stack_.height,
                                  width, height);
      return frame;
    }
    const std::size_t size = std::size_t(width) * height;
    frame.values.assign(stack_.values.begin() + std::ptrdiff_t(k * size),
                        stack_.values.begin() + std::ptrdiff_t((k + 1) * size));
  } else {
    io::Image image;
    try {
      image = io::read_image(source_.files[k]);
    } catch (const std::exception& error) {
      frame.problem = fmt::format("unreadable ({})", error.what());
      return frame;
    }
    if (image.channels != 1) {
      frame.problem = fmt::format("has {} channels, expected 1", image.channels);
      return frame;
    }
    if (image.width != width || image.height != height) {
      frame.problem =
          fmt::format("is {}x{}, expected {}x{}", image.width, image.height, width, height);
      return frame;
    }
    frame.values = std::move(image.pixels);
  }
  frame.problem = recon::frame_problem(frame.values.data(), width, height, saturation_level);
  return frame;
}

void note_frame_source(const std::string& spec, const io::FrameSource& source) {
  if (source.is_stack) {
    io::note_input_file(source.stack_path);
    return;
  }
  for (const auto& file : source.files) io::note_input_file(file);
  if (std::filesystem::is_directory(spec))
    io::note_input_tree(spec);
  else if (spec.find_first_of("*?[") != std::string::npos)
    io::note_input_tree(std::filesystem::path(spec).parent_path().empty()
                            ? std::filesystem::path(".")
                            : std::filesystem::path(spec).parent_path());
}

io::FrameStack read_flat_stack(const std::string& spec, const std::string& default_dataset,
                               int width, int height) {
  auto source = io::resolve_frame_source(spec, default_dataset);
  FrameReader reader(source);
  io::FrameStack stack;
  stack.width = width;
  stack.height = height;
  for (std::size_t k = 0; k < reader.count(); ++k) {
    auto frame = reader.load(k, width, height, 0);
    if (!frame.problem.empty())
      throw RuntimeError(fmt::format("{}: flat-field frame {}", reader.location(k), frame.problem));
    stack.values.insert(stack.values.end(), frame.values.begin(), frame.values.end());
    ++stack.count;
  }
  return stack;
}

void write_preview(const fs::path& path, const std::vector<float>& scene, int width, int height) {
  std::vector<float> sorted(scene);
  std::sort(sorted.begin(), sorted.end());
  const float low = sorted[std::size_t(0.005 * double(sorted.size() - 1))];
  const float high = sorted[std::size_t(0.995 * double(sorted.size() - 1))];
  fs::create_directories(path.parent_path());
  io::write_image(path.string(),
                  io::grey_image(scene, width, height, low, high > low ? high : low + 1e-6f),
                  io::SampleFormat::uint8);
}

std::string stack_stem(const io::FrameSource& source) {
  std::string dataset = source.dataset;
  std::replace(dataset.begin(), dataset.end(), '/', '_');
  return fs::path(source.stack_path).stem().string() + dataset;
}

std::string input_output_name(std::string spec) {
  if (const auto colon = spec.find(".h5:"); colon != std::string::npos) spec.resize(colon + 3);
  fs::path path(spec);
  while (!path.empty() && (path.filename().empty() ||
                           path.filename().string().find_first_of("*?[") != std::string::npos))
    path = path.parent_path();
  std::string name = path.stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return name.empty() ? "input" : name;
}

}  // namespace lwir::stages
