#pragma once
// The KAIST multispectral pedestrian dataset's layout: images/setXX/VYYY/{visible,lwir}/IZZZZZ.
// {jpg,png} and annotations/setXX/VYYY/IZZZZZ.txt. Sets 00-05 are train, 06-11 test; day is
// 00-02 and 06-08, night the rest.
#include <optional>
#include <string>
#include <vector>

namespace lwir::kaist {

struct FrameId {
  int set = 0, video = 0, frame = 0;
  std::string key() const;       // "set06/V001/I00459"
  std::string flat_key() const;  // "set06_V001_I00459"
  bool train() const { return set <= 5; }
  bool day() const { return set <= 2 || (set >= 6 && set <= 8); }
  auto operator<=>(const FrameId&) const = default;
};
// "setXX/VYYY/IZZZZZ" or "setXX_VYYY_IZZZZZ" (an extension is ignored); nullopt if neither.
std::optional<FrameId> parse_frame_key(const std::string& text);

struct FrameFiles {
  FrameId id;
  std::string visible, lwir, annotation;  // "" when missing
};
// Every frame with an LWIR or a visible image under root/images, sorted; the counterpart image
// and the annotation are "" when absent (the caller decides whether that is an error).
std::vector<FrameFiles> find_frames(const std::string& root);

// KAIST-style subsampling: keep frame z when (z + 1) % stride == 0 (stride 20 keeps I00019,
// I00039, ... as in test-all-20; stride 2 keeps I00001, I00003, ...).
bool keep_by_stride(const FrameId& id, int train_stride, int test_stride);

// A frame list file: one key per line (either form), '#' comments.
std::vector<FrameId> read_frame_list(const std::string& path);

}  // namespace lwir::kaist
