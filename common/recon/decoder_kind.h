#pragma once
// The decoders a stage chooses by name (reconstruct.method, mtf.decoders, mtf-compare's rows):
// U* (the fitted fast decoder, paper section 4.3), the plain URA correlation decoder U^-1, F*
// (the dense Tikhonov inverse) and the direct decoder of a camera of one aperture (a lens or
// pinhole: the flat-field-corrected sensor image).
#include <string>

#include "common/core/named_enum.h"

namespace lwir::recon {

enum class DecoderKind { ustar, ura_decoder, fstar, direct };
inline constexpr EnumNames<DecoderKind, 4> kDecoderKindNames{{{DecoderKind::ustar, "ustar"},
                                                              {DecoderKind::ura_decoder, "decoder"},
                                                              {DecoderKind::fstar, "fstar"},
                                                              {DecoderKind::direct, "direct"}}};

inline std::string decoder_name(DecoderKind kind) {
  return name_of(kind, kDecoderKindNames);
}
// For figures and logs: "U*", "U^-1", "F*", "direct".
inline std::string decoder_label(DecoderKind kind) {
  switch (kind) {
    case DecoderKind::ustar:
      return "U*";
    case DecoderKind::ura_decoder:
      return "U^-1";
    case DecoderKind::fstar:
      return "F*";
    case DecoderKind::direct:
      return "direct";
  }
  return "unknown";
}
// The label of a decoder named in an artifact's JSON; an unknown name as it is.
inline std::string decoder_label(const std::string& name) {
  const auto kind = value_named(name, kDecoderKindNames);
  return kind ? decoder_label(*kind) : name;
}

}  // namespace lwir::recon
