#include "common/stages/kaist_sample.h"

#include "common/kaist/sample_generator.h"
#include "common/logging/log.h"
#include "common/recon/tikhonov.h"

namespace lwir::stages {

void run_kaist_sample(cli::StageContext& context) {
  const auto config = context.parse("kaist_sample", kaist::parse_sample_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const auto root = context.output_path("kaist-sample");
  std::filesystem::remove_all(root);
  const auto summary = kaist::write_kaist_sample(root.string(), config, noise.seed + 77);
  logging::log_info("{} frame pairs with {} persons and {} ignore regions in {}", summary.frames,
                    summary.persons, summary.ignore_regions, root.string());
  write_kaist_sample_artifact(context.output_path(context.stage().artifact).string(),
                              {root.string(), std::int64_t(summary.frames),
                               std::int64_t(summary.persons), std::int64_t(summary.ignore_regions)},
                              context.provenance());
}

void write_kaist_sample_artifact(const std::string& path, const KaistSampleArtifact& artifact,
                                 const io::Provenance& provenance) {
  io::ArtifactWriter writer(path, provenance);
  auto& file = writer.file();
  file.set_attribute("/", "root", artifact.root);
  file.set_attribute("/", "frames", artifact.frames);
  file.set_attribute("/", "persons", artifact.persons);
  file.set_attribute("/", "ignore_regions", artifact.ignore_regions);
  writer.commit();
}

KaistSampleArtifact read_kaist_sample_artifact(const io::InputArtifact& input) {
  const auto& file = input.file();
  return {file.string_attribute("/", "root"), file.int_attribute("/", "frames"),
          file.int_attribute("/", "persons"), file.int_attribute("/", "ignore_regions")};
}

}  // namespace lwir::stages
