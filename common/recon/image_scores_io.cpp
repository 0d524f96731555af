#include "common/recon/image_scores_io.h"

#include <limits>

namespace lwir::recon {
namespace {

struct ScoreField {
  const char* name;
  double ImageScores::*member;
};
constexpr ScoreField kFields[] = {{"psnr_range_db", &ImageScores::psnr_range_db},
                                  {"ssim_range", &ImageScores::ssim_range},
                                  {"psnr_peak1_db", &ImageScores::psnr_peak1_db},
                                  {"ssim_peak1", &ImageScores::ssim_peak1},
                                  {"cw_ssim", &ImageScores::cw_ssim}};
// Artifacts written before CW-SSIM was scored lack it: read as NaN ("not scored").
constexpr const char* kOptionalField = "cw_ssim";

}  // namespace

void write_image_scores(io::ArtifactWriter& writer, const std::string& prefix,
                        const std::vector<ImageScores>& scores, const io::Shape& shape) {
  for (const auto& field : kFields) {
    std::vector<double> values;
    values.reserve(scores.size());
    for (const auto& score : scores) values.push_back(score.*field.member);
    writer.write(prefix + field.name, values, shape);
  }
}

std::vector<ImageScores> read_image_scores(const io::InputArtifact& input,
                                           const std::string& prefix, const io::Shape& shape) {
  std::vector<ImageScores> scores;
  for (const auto& field : kFields) {
    if (std::string(field.name) == kOptionalField && !input.file().exists(prefix + field.name)) {
      const std::size_t count = scores.size();
      for (std::size_t k = 0; k < count; ++k)
        scores[k].*field.member = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const auto values = input.read<double>(prefix + field.name, shape).data;
    scores.resize(values.size());
    for (std::size_t k = 0; k < values.size(); ++k) scores[k].*field.member = values[k];
  }
  return scores;
}

}  // namespace lwir::recon
