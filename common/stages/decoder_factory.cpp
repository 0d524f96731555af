#include "common/stages/decoder_factory.h"

#include "common/core/errors.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/measurement.h"
#include "common/recon/ustar_artifact.h"

namespace lwir::stages {

recon::Reconstructor make_reconstructor(recon::DecoderKind kind, const DecoderSources& sources,
                                        int batch, fft::Planning planning) {
  const std::size_t n = std::size_t(sources.width) * std::size_t(sources.height);
  switch (kind) {
    case recon::DecoderKind::ustar:
      return recon::Reconstructor::ustar(recon::read_ustar_model(sources.open("bfgs-fit")), batch,
                                         planning);
    case recon::DecoderKind::ura_decoder:
      if (!sources.aperture)
        throw RuntimeError("make_reconstructor: the plain URA decoder needs the aperture");
      return recon::Reconstructor::decoder(
          *sources.aperture, recon::read_ustar_summary(sources.open("bfgs-fit")).decoder_flat_gain,
          batch, planning);
    case recon::DecoderKind::fstar:
      return recon::Reconstructor::dense(
          recon::read_fstar_artifact(sources.open("tikhonov"), sources.width, sources.height).fstar,
          n, batch);
    case recon::DecoderKind::direct:
      return recon::Reconstructor::direct(sources.f
                                              ? recon::flat_response(*sources.f, n)
                                              : recon::read_flat_response(sources.open("bfgs-fit")),
                                          batch);
  }
  throw RuntimeError("make_reconstructor: unknown decoder kind");
}

}  // namespace lwir::stages
