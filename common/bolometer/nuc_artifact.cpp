#include "common/bolometer/nuc_artifact.h"

#include <fmt/format.h>

#include "common/core/errors.h"

namespace lwir::bolometer {

void write_nuc_artifact(const std::string& path, const NucArtifact& artifact,
                        const io::Provenance& provenance) {
  const auto& nuc = artifact.nuc;
  const std::uint64_t h = std::uint64_t(nuc.height), w = std::uint64_t(nuc.width);
  for (const auto& [name, size] : {std::pair{"/gain", nuc.gain.size()},
                                   {"/offset", nuc.offset.size()},
                                   {"/bad", nuc.bad.size()}})
    if (size != h * w)
      throw RuntimeError(fmt::format("{}: {} holds {} values, expected {}x{}", path, name, size,
                                     nuc.width, nuc.height));
  io::ArtifactWriter writer(path, provenance);
  writer.write("/gain", nuc.gain, {h, w});
  writer.write("/offset", nuc.offset, {h, w});
  writer.write("/bad", nuc.bad, {h, w});
  auto& file = writer.file();
  file.set_attribute("/", "cold_level", nuc.cold_level);
  file.set_attribute("/", "hot_level", nuc.hot_level);
  file.set_attribute("/", "cold_frames", artifact.cold_frames);
  file.set_attribute("/", "hot_frames", artifact.hot_frames);
  file.set_attribute("/", "binning", std::int64_t(artifact.binning));
  writer.commit();
}

NucArtifact read_nuc_artifact(const io::InputArtifact& input) {
  const auto& file = input.file();
  NucArtifact artifact;
  auto& nuc = artifact.nuc;
  nuc.gain = input.read<float>("/gain", {0, 0}).data;
  const auto shape = file.shape("/gain");
  nuc.height = int(shape[0]);
  nuc.width = int(shape[1]);
  nuc.offset = input.read<float>("/offset", shape).data;
  nuc.bad = input.read<std::uint8_t>("/bad", shape).data;
  nuc.cold_level = file.double_attribute("/", "cold_level");
  nuc.hot_level = file.double_attribute("/", "hot_level");
  artifact.cold_frames = file.string_attribute("/", "cold_frames");
  artifact.hot_frames = file.string_attribute("/", "hot_frames");
  artifact.binning = int(file.int_attribute("/", "binning"));
  return artifact;
}

}  // namespace lwir::bolometer
