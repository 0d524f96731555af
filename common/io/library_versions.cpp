#include "common/io/library_versions.h"

#include <OpenImageIO/oiioversion.h>
#include <fftw3.h>
#include <fmt/format.h>
#include <openssl/crypto.h>

#include <Eigen/Core>

#include "common/io/hdf5_file.h"

namespace lwir {

nlohmann::json library_versions() {
  return {
      {"eigen",
       fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"fftw", std::string(fftw_version)},
      {"hdf5", io::hdf5_version_string()},
      {"openimageio", OIIO_VERSION_STRING},
      {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                    NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
      {"openssl", OpenSSL_version(OPENSSL_VERSION)},
      {"fmt",
       fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
  };
}

}  // namespace lwir
