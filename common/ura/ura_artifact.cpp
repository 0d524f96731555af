#include "common/ura/ura_artifact.h"

#include "common/core/errors.h"

namespace lwir::ura {

void write_ura_artifact(const std::string& path, const CodedAperture& aperture,
                        io::Provenance provenance) {
  io::ArtifactWriter writer(path, std::move(provenance));
  const io::Shape grid = {std::uint64_t(aperture.height), std::uint64_t(aperture.width)};
  const io::Shape mosaic_grid = {std::uint64_t(2 * aperture.height - 1),
                                 std::uint64_t(2 * aperture.width - 1)};
  writer.write("/pattern", aperture.pattern, grid);
  writer.write("/mosaic", mosaic(aperture), mosaic_grid);
  writer.write("/decoder", aperture.decoder, grid);
  const auto& set = aperture.difference_set;
  writer.write("/difference_set", set.elements, {std::uint64_t(set.elements.size())});
  auto& file = writer.file();
  file.set_attribute("/", "family", name_of(aperture.family, kApertureFamilyNames));
  file.set_attribute("/", "width", std::int64_t(aperture.width));
  file.set_attribute("/", "height", std::int64_t(aperture.height));
  file.set_attribute("/", "open_cells", std::int64_t(aperture.open_cells()));
  file.set_attribute("/", "open_fraction",
                     double(aperture.open_cells()) / double(aperture.pattern.size()));
  if (aperture.family == ApertureFamily::singer) {
    file.set_attribute("/", "q", std::int64_t(aperture.order));
    file.set_attribute("/", "v", std::int64_t(set.v));
    file.set_attribute("/", "k", std::int64_t(set.k));
    file.set_attribute("/", "lambda", std::int64_t(set.lambda));
  } else if (aperture.family == ApertureFamily::mura) {
    file.set_attribute("/", "p", std::int64_t(aperture.order));
  }
  writer.commit();
}

CodedAperture read_ura_artifact(const io::InputArtifact& artifact) {
  const auto& file = artifact.file();
  CodedAperture aperture;
  const auto family_name = file.string_attribute("/", "family");
  const auto family = value_named(family_name, kApertureFamilyNames);
  if (!family) throw RuntimeError(file.path() + ": unknown aperture family '" + family_name + "'");
  aperture.family = *family;
  aperture.width = static_cast<int>(file.int_attribute("/", "width"));
  aperture.height = static_cast<int>(file.int_attribute("/", "height"));
  const io::Shape grid = {std::uint64_t(aperture.height), std::uint64_t(aperture.width)};
  aperture.pattern = artifact.read<std::uint8_t>("/pattern", grid).data;
  aperture.decoder = artifact.read<double>("/decoder", grid).data;
  if (aperture.family == ApertureFamily::singer) {
    aperture.order = static_cast<std::uint64_t>(file.int_attribute("/", "q"));
    auto& set = aperture.difference_set;
    set.v = static_cast<std::uint64_t>(file.int_attribute("/", "v"));
    set.k = static_cast<std::uint64_t>(file.int_attribute("/", "k"));
    set.lambda = static_cast<std::uint64_t>(file.int_attribute("/", "lambda"));
    set.elements = artifact.read<std::uint64_t>("/difference_set", {set.k}).data;
  } else if (aperture.family == ApertureFamily::mura) {
    aperture.order = static_cast<std::uint64_t>(file.int_attribute("/", "p"));
  }
  return aperture;
}

UraSummary read_ura_summary(const io::InputArtifact& artifact) {
  const auto& file = artifact.file();
  return {file.string_attribute("/", "family"), int(file.int_attribute("/", "width")),
          int(file.int_attribute("/", "height")), int(file.int_attribute("/", "open_cells")),
          file.double_attribute("/", "open_fraction")};
}

}  // namespace lwir::ura
