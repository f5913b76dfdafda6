#pragma once
// A camera sensor model applied to an ideal (rendered) 8-bit image: optional defocus blur, shot
// noise, read noise, then 8-bit quantisation with clipping. Seeded: the same seed gives the same
// bytes on every platform (own splitmix64 counter-based generator and own normal table, no std::
// distribution).
//
// Per pixel, with s the (blurred) ideal signal in grey levels (DN):
//   variance = read_noise_sigma_dn² + shot_noise_gain_dn * max(s, 0)
//   out      = clamp(round(s + sqrt(variance) * z), 0, 255),   z ~ N(0, 1)
// shot_noise_gain_dn is DN per electron (photon noise is Poisson in electrons: var_e = N_e, so
// var_DN = gain² N_e = gain * s); Gaussian approximation of the Poisson law, fine above ~10 e-.
//
// Defaults: a Sony XC-ES51-like CCD (monochrome, 640x480, 8-bit through a frame grabber). Its data
// sheet S/N of ~60 dB is ~0.3 DN at full scale; with the analogue video path and digitiser, ~1 DN
// of read noise is typical. Shot noise: ~20 000 e- at full scale (255 DN) => 0.0125 DN/e-, so ~1.3
// DN rms at mid-grey and ~1.8 DN at white. No blur by default (the renderer's focus is ideal).
#include <cstdint>

#include "core/gray_image.hpp"
#include "core/pixel_rect.hpp"

namespace sm7::vision {

struct SensorModelParams {
  double read_noise_sigma_dn = 1.0;    // Gaussian, signal-independent (DN rms)
  double shot_noise_gain_dn = 0.0125;  // DN per electron; 0 = no shot noise
  double defocus_blur_sigma_px = 0.0;  // Gaussian PSF sigma (px); 0 = off

  // Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

class SensorModel {
 public:
  explicit SensorModel(const SensorModelParams& params = {});

  const SensorModelParams& params() const { return params_; }

  // The noise standard deviation (DN, before quantisation) at ideal signal s.
  double predicted_sigma_dn(double signal_dn) const;

  // The observed image. Same (image, seed) => identical bytes; pixels are independent draws.
  GrayImage apply(const GrayImage& ideal, std::uint64_t seed) const;
  void apply_in_place(GrayImage& image, std::uint64_t seed) const;

  // Only the pixels `region` (clipped to the image) of an image whose other pixels may hold
  // anything: each pixel gets the noise of its absolute position, as in a whole frame, and the
  // blur reflects at the region's edges. So the pixels of a window w are exactly the whole frame's
  // when the image holds the ideal pixels of region_for(w, ...) (the pixels outside it may be
  // anything).
  void apply_in_place(GrayImage& image, std::uint64_t seed, const PixelRect& region) const;

  // The pixels that must be exposed for `window`'s pixels to come out as in a whole
  // width x height frame: the window itself without blur; with blur, grown by the blur kernel's
  // radius and made of whole rows (OpenCV's row filter then runs over the same rows, the same
  // arithmetic for every pixel). Clipped to the image.
  PixelRect region_for(const PixelRect& window, int width, int height) const;

 private:
  SensorModelParams params_;
};

}  // namespace sm7::vision
