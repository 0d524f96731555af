#pragma once
// The per-image score datasets that ustar.h5 (/quality/) and reconstruct.h5 (/) hold, each
// of the given shape (docs/artifacts.md): psnr_range_db and ssim_range against each scene's own
// dynamic range (the tables' definition, common/recon/image_quality.h), psnr_peak1_db and
// ssim_peak1 with peak 1, and cw_ssim (against the truth; read as NaN from artifacts written
// before it was scored).
#include <string>
#include <vector>

#include "common/io/artifact.h"
#include "common/recon/image_quality.h"

namespace lwir::recon {

// `prefix`: the group path with its trailing slash, e.g. "/quality/" or "/".
void write_image_scores(io::ArtifactWriter& writer, const std::string& prefix,
                        const std::vector<ImageScores>& scores, const io::Shape& shape);
// The scores, of the given shape (checked; the error names the file and the dataset).
std::vector<ImageScores> read_image_scores(const io::InputArtifact& input,
                                           const std::string& prefix, const io::Shape& shape);

}  // namespace lwir::recon
