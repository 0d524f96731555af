#pragma once
// Complex-wavelet structural similarity (Wang & Simoncelli, ICASSP 2005) on a complex steerable
// pyramid built in the frequency domain: `scales` octave bands (log-radial raised-cosine windows
// below Nyquist) x `orientations` one-sided angular windows cos^(K-1), so each subband is
// complex (analytic). Per subband and position, over a `window` x `window` box,
//   S = (2 |sum c1 conj(c2)| + K) / (sum |c1|^2 + sum |c2|^2 + K),
// averaged over positions and subbands. Insensitive to small translations (a consistent phase
// shift), sensitive to structural change and noise; 1 for identical images.
#include <vector>

namespace lwir::recon {

struct CwSsimOptions {
  int scales = 3;
  int orientations = 4;
  int window = 7;
  double stabiliser = 1e-6;  // K, relative to the mean subband energy
};

double cw_ssim(const std::vector<double>& first, const std::vector<double>& second, int width,
               int height, const CwSsimOptions& options = {});

// The window of the misalignment study and of the quality scores: 7, or a third of the shorter
// side on small grids (the other options their defaults). Under 3 (a side under 9) the score
// is not defined there.
CwSsimOptions cw_ssim_options_for(int width, int height);

}  // namespace lwir::recon
