#include "common/kaist/sample_generator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "common/io/atomic_file.h"
#include "common/io/image_io.h"
#include "common/kaist/bbgt.h"

namespace lwir::kaist {

namespace fs = std::filesystem;

SampleConfig parse_sample_config(config::ConfigNode& node) {
  SampleConfig config;
  if (node.has("sets")) {
    config.sets.clear();
    for (double set : node.get_number_array("sets", 0, 11, 1, 12)) config.sets.push_back(int(set));
  }
  config.videos_per_set = int(node.get_int("videos_per_set", 1, 100, 1));
  config.frames_per_video = int(node.get_int("frames_per_video", 1, 10000, 3));
  node.finish();
  return config;
}

namespace {

struct Canvas {
  io::Image lwir, visible;
  void fill_ellipse(double cx, double cy, double rx, double ry, float thermal,
                    const std::array<float, 3>& colour) {
    for (int y = std::max(0, int(cy - ry)); y < std::min(lwir.height, int(cy + ry) + 1); ++y)
      for (int x = std::max(0, int(cx - rx)); x < std::min(lwir.width, int(cx + rx) + 1); ++x) {
        const double d = std::pow((x - cx) / rx, 2) + std::pow((y - cy) / ry, 2);
        if (d > 1) continue;
        lwir.at(y, x, 0) = thermal;
        for (int c = 0; c < 3; ++c) visible.at(y, x, c) = colour[std::size_t(c)];
      }
  }
  void fill_box(const Box& box, float thermal, const std::array<float, 3>& colour) {
    for (int y = std::max(0, int(box.top)); y < std::min(lwir.height, int(box.bottom())); ++y)
      for (int x = std::max(0, int(box.left)); x < std::min(lwir.width, int(box.right())); ++x) {
        lwir.at(y, x, 0) = thermal;
        for (int c = 0; c < 3; ++c) visible.at(y, x, c) = colour[std::size_t(c)];
      }
  }
};

// A standing person: head and body, filling the (0-based) box.
void draw_person(Canvas& canvas, const Box& box, float thermal, const std::array<float, 3>& shirt) {
  const double cx = box.left + box.width / 2;
  canvas.fill_ellipse(cx, box.top + box.height * 0.09, box.width * 0.22, box.height * 0.09,
                      thermal + 0.05f, {0.8f, 0.6f, 0.5f});
  canvas.fill_ellipse(cx, box.top + box.height * 0.42, box.width * 0.5, box.height * 0.25, thermal,
                      shirt);
  canvas.fill_ellipse(cx, box.top + box.height * 0.78, box.width * 0.32, box.height * 0.22,
                      thermal - 0.05f, {0.2f, 0.2f, 0.3f});
}

BbgtObject object(const std::string& label, const Box& box, int occlusion = 0,
                  const Box& visible = {}) {
  BbgtObject o;
  o.label = label;
  // 0-based continuous -> KAIST's 1-based integer pixels.
  o.box = {std::round(box.left) + 1, std::round(box.top) + 1, std::round(box.width),
           std::round(box.height)};
  o.occlusion = occlusion;
  if (visible.width > 0)
    o.visible = {std::round(visible.left) + 1, std::round(visible.top) + 1,
                 std::round(visible.width), std::round(visible.height)};
  return o;
}

}  // namespace

SampleSummary write_kaist_sample(const std::string& root, const SampleConfig& config,
                                 std::uint64_t seed) {
  SampleSummary summary;
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int w = config.width, h = config.height;
  for (int set : config.sets)
    for (int video = 0; video < config.videos_per_set; ++video)
      for (int index = 0; index < config.frames_per_video; ++index) {
        const bool night = !(set <= 2 || (set >= 6 && set <= 8));
        const int frame = 2 * index + 1;
        Canvas canvas{{w, h, 1, std::vector<float>(std::size_t(w) * h)},
                      {w, h, 3, std::vector<float>(std::size_t(w) * h * 3)}};
        // Sky (cool) above the horizon, road (warmer, brighter towards the camera) below.
        const int horizon = int(h * (0.40 + 0.05 * unit(random)));
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const bool sky = y < horizon;
            const double t =
                sky ? 0.15 + 0.05 * y / horizon : 0.30 + 0.20 * double(y - horizon) / (h - horizon);
            canvas.lwir.at(y, x, 0) = float(t + 0.02 * std::sin(0.05 * x + 0.3 * set));
            const std::array<float, 3> colour = sky ? std::array<float, 3>{0.5f, 0.7f, 0.95f}
                                                    : std::array<float, 3>{0.4f, 0.4f, 0.42f};
            for (int c = 0; c < 3; ++c)
              canvas.visible.at(y, x, c) = colour[std::size_t(c)] * (night ? 0.25f : 1.0f);
          }
        std::vector<BbgtObject> objects;
        // People standing on the road: feet below the horizon, height grows towards the camera.
        const int people = 1 + int(unit(random) * 4);
        for (int k = 0; k < people; ++k) {
          const double feet = horizon + (h - horizon) * (0.15 + 0.6 * unit(random));
          const double height = 30 + 1.2 * (feet - horizon) * (0.8 + 0.4 * unit(random));
          const double width = height * 0.4;
          const Box box{unit(random) * (w - width), feet - height, width, height};
          draw_person(canvas, box, float(0.80 + 0.1 * unit(random)),
                      {float(unit(random)), float(unit(random)), float(unit(random))});
          objects.push_back(object("person", box));
        }
        if (index % 2 == 1) {  // a person half behind a car: occluded, with its visible box
          const double feet = horizon + (h - horizon) * 0.5, height = 140, width = 56;
          const Box box{w * 0.55, feet - height, width, height};
          draw_person(canvas, box, 0.85f, {0.9f, 0.1f, 0.1f});
          const Box car{box.left - 40, box.top + height * 0.3, 170, height * 0.75};
          canvas.fill_box(car, 0.55f, {0.1f, 0.2f, 0.6f});
          const Box visible{box.left, box.top, width, height * 0.3};
          objects.push_back(object("person", box, 2, visible));
        }
        if (index % 3 == 2) {  // a cyclist and a group
          const Box cyclist{w * 0.1, horizon + 20.0, 60, 110};
          draw_person(canvas, cyclist, 0.8f, {0.2f, 0.8f, 0.2f});
          objects.push_back(object("cyclist", cyclist));
          const Box group{w * 0.7, horizon + 10.0, 120, 100};
          for (int g = 0; g < 3; ++g)
            draw_person(canvas, {group.left + 35 * g, group.top, 45, group.height}, 0.82f,
                        {0.7f, 0.7f, 0.1f});
          objects.push_back(object("people", group));
        }
        for (const auto& o : objects)
          (o.label == "person" ? summary.persons : summary.ignore_regions)++;
        const fs::path video_dir = fs::path(root) / "images" / fmt::format("set{:02d}", set) /
                                   fmt::format("V{:03d}", video);
        const std::string stem = fmt::format("I{:05d}", frame);
        // KAIST's LWIR frames are 3-channel grey JPEGs; so are these.
        io::Image lwir_rgb{w, h, 3, std::vector<float>(std::size_t(w) * h * 3)};
        for (std::size_t p = 0; p < std::size_t(w) * h; ++p)
          for (int c = 0; c < 3; ++c)
            lwir_rgb.pixels[p * 3 + std::size_t(c)] = canvas.lwir.pixels[p];
        fs::create_directories(video_dir / "lwir");
        fs::create_directories(video_dir / "visible");
        io::write_image((video_dir / "lwir" / (stem + ".jpg")).string(), lwir_rgb,
                        io::SampleFormat::uint8);
        io::write_image((video_dir / "visible" / (stem + ".jpg")).string(), canvas.visible,
                        io::SampleFormat::uint8);
        const fs::path annotation_dir = fs::path(root) / "annotations" /
                                        fmt::format("set{:02d}", set) /
                                        fmt::format("V{:03d}", video);
        fs::create_directories(annotation_dir);
        io::write_text_atomically((annotation_dir / (stem + ".txt")).string(),
                                  format_bbgt(objects));
        ++summary.frames;
      }
  return summary;
}

}  // namespace lwir::kaist
