#include "common/recon/image_scores_io.h"

#include <limits>

namespace lwir::recon {
namespace {

struct ScoreField {
  const char* name;
  double ImageScores::*member;
  bool optional;  // absent from artifacts written before it was scored: read as NaN
};
constexpr ScoreField kFields[] = {{"psnr_range_db", &ImageScores::psnr_range_db, false},
                                  {"ssim_range", &ImageScores::ssim_range, false},
                                  {"psnr_peak1_db", &ImageScores::psnr_peak1_db, false},
                                  {"ssim_peak1", &ImageScores::ssim_peak1, false},
                                  {"cw_ssim", &ImageScores::cw_ssim, true}};

}  // namespace

void write_image_scores(io::ArtifactWriter& writer, const std::string& prefix,
                        const std::vector<ImageScores>& scores, const io::Shape& shape) {
  for (const auto& field : kFields) {
    std::vector<double> values;
    values.reserve(scores.size());
    for (const auto& score : scores) values.push_back(score.*field.member);
    io::DatasetOptions options;
    options.nan_means_missing = true;  // "not scored" (a flat scene has no range)
    writer.write(prefix + field.name, values, shape, options);
  }
}

std::vector<ImageScores> read_image_scores(const io::InputArtifact& input,
                                           const std::string& prefix, const io::Shape& shape) {
  std::size_t count = 1;
  for (const auto extent : shape) count *= std::size_t(extent);
  std::vector<ImageScores> scores(count);  // every score "not scored" (NaN) until read
  for (auto& score : scores)
    for (const auto& field : kFields)
      score.*field.member = std::numeric_limits<double>::quiet_NaN();
  for (const auto& field : kFields) {
    if (field.optional && !input.file().exists(prefix + field.name)) continue;
    const auto values = input.read<double>(prefix + field.name, shape).data;
    for (std::size_t k = 0; k < values.size(); ++k) scores[k].*field.member = values[k];
  }
  return scores;
}

}  // namespace lwir::recon
