// The actual read-out noise as a multiple of the filter's assumption, estimated from the
// cascade's innovations (docs/calibration.md, "Adaptive read-out noise").
//
// R = s R0, with R0 the assumed variance of the shot. A shot's innovation y has variance
// S = H P H^T + s R0, so w = (y^2 - H P H^T) / R0 is an unbiased estimate of s; its variance is
// 2 S^2 / R0^2, and weighting w by a = (s R0 / S)^2 (the shot's information about s) gives the
// minimum-variance combination. The prior is the assumption (s = s0) worth `prior_shots`
// shots. The estimate is (prior_shots s0 + sum a w) / (prior_shots + sum a), clamped to
// [1e-4, 1e4]; its sigma is s sqrt(2 / (prior_shots + sum a)).
#pragma once

namespace ramanbench::calibration {

class NoiseScaleEstimator {
 public:
  NoiseScaleEstimator(double s0, double prior_shots);

  // One shot: its innovation, H P H^T before the update, its assumed R0 and the scale used.
  void add(double innovation, double hph, double r0, double s_used);

  [[nodiscard]] double scale() const { return scale_; }             // variance ratio s
  [[nodiscard]] double scale_sigma() const;                         // of s
  [[nodiscard]] double effective_shots() const { return weight_; }  // prior + data weight
  // The ratio of standard deviations, sqrt(s), with its sigma: what reports show.
  [[nodiscard]] double sigma_ratio() const;
  [[nodiscard]] double sigma_ratio_sigma() const;

 private:
  double prior_shots_;
  double weight_;
  double weighted_sum_;
  double scale_;
};

// The NIS gate when the scale is estimated from `effective_shots`: the square of the Student-t
// quantile (Cornish-Fisher expansion, Abramowitz & Stegun 26.7.5, with nu = effective_shots)
// at the tail probability that chi2_gate has for a chi-square of one degree of freedom. It
// tends to chi2_gate as the estimate firms up and is wider while it is young.
double adaptive_nis_gate(double chi2_gate, double effective_shots);

}  // namespace ramanbench::calibration
