#include "common/io/frame_source.h"

#include <fmt/format.h>
#include <glob.h>

#include <algorithm>
#include <cctype>

#include "common/core/errors.h"
#include "common/io/hdf5_file.h"

namespace lwir::io {

namespace fs = std::filesystem;

bool is_frame_image(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension == ".exr" || extension == ".png" || extension == ".tif" || extension == ".tiff";
}

namespace {

bool is_hdf5(const std::string& path) {
  const std::string extension = fs::path(path).extension().string();
  return extension == ".h5" || extension == ".hdf5" || extension == ".hdf";
}

std::string name_without_extension(const fs::path& path, const fs::path& base) {
  fs::path relative = base.empty() ? path.filename() : path.lexically_relative(base);
  return relative.replace_extension().generic_string();
}

}  // namespace

FrameSource resolve_frame_source(const std::string& spec, const std::string& default_dataset) {
  FrameSource source;
  source.label = spec;
  if (spec.empty()) throw RuntimeError("no input frames given (empty path)");
  // file.h5 or file.h5:/dataset
  const auto colon = spec.find(":/");
  const std::string file_part = colon == std::string::npos ? spec : spec.substr(0, colon);
  if (is_hdf5(file_part)) {
    if (!fs::is_regular_file(file_part))
      throw RuntimeError(fmt::format("{}: no such HDF5 file", file_part));
    source.is_stack = true;
    source.stack_path = file_part;
    source.dataset = colon == std::string::npos ? default_dataset : spec.substr(colon + 1);
    return source;
  }
  fs::path base;
  if (fs::is_directory(spec)) {
    base = spec;
    for (const auto& entry : fs::recursive_directory_iterator(spec))
      if (entry.is_regular_file() && is_frame_image(entry.path()))
        source.files.push_back(entry.path().string());
  } else if (spec.find_first_of("*?[") != std::string::npos) {
    glob_t matches{};
    if (glob(spec.c_str(), 0, nullptr, &matches) == 0)
      for (std::size_t k = 0; k < matches.gl_pathc; ++k)
        if (fs::is_regular_file(matches.gl_pathv[k])) source.files.push_back(matches.gl_pathv[k]);
    globfree(&matches);
    // Names relative to the pattern's directory part before the first wildcard.
    const std::string fixed = spec.substr(0, spec.find_first_of("*?["));
    base = fs::path(fixed).has_filename() ? fs::path(fixed).parent_path() : fs::path(fixed);
  } else if (fs::is_regular_file(spec)) {
    source.files.push_back(spec);
  } else {
    throw RuntimeError(fmt::format("{}: no such file or directory", spec));
  }
  std::sort(source.files.begin(), source.files.end());
  if (source.files.empty())
    throw RuntimeError(fmt::format("{}: no image frames (.exr, .png, .tif) found", spec));
  for (const auto& file : source.files) source.names.push_back(name_without_extension(file, base));
  return source;
}

FrameStack read_stack(FrameSource& source) {
  const auto file = Hdf5File::open_read_only(source.stack_path);
  if (!file.exists(source.dataset))
    throw RuntimeError(fmt::format("{}: no dataset {}", source.stack_path, source.dataset));
  auto array = file.read_as_float(source.dataset);
  FrameStack stack;
  if (array.shape.size() == 3) {
    stack.count = array.shape[0];
    stack.height = int(array.shape[1]);
    stack.width = int(array.shape[2]);
  } else if (array.shape.size() == 2) {
    stack.count = 1;
    stack.height = int(array.shape[0]);
    stack.width = int(array.shape[1]);
  } else {
    throw RuntimeError(fmt::format("{}:{}: a frame stack must be [frames][height][width], not {}-D",
                                   source.stack_path, source.dataset, array.shape.size()));
  }
  stack.values = std::move(array.data);
  source.names.clear();
  for (std::size_t k = 0; k < stack.count; ++k)
    source.names.push_back(fmt::format("frame_{:05d}", k));
  return stack;
}

}  // namespace lwir::io
