// The table of one instantiation of the lane kernels (banded_kernels.hpp): each ISA file
// includes this after the kernel templates, inside its target region, and names its vector
// type and interleave factors once.
#pragma once

#include "banded_kernels.hpp"

namespace ramanbench::spectra::detail {
namespace {

template <class V, int batch_g, int part_g>
LaneKernels make_lane_kernels(WhittakerBackend backend) {
  return {
      backend,
      V::width,
      V::width * batch_g,
      &batch_forward<V, batch_g>,
      &batch_backward<V, batch_g>,
      &batch_lapack<V, batch_g>,
      {V::width * part_g, &interior_forward<V, part_g>, &interior_tips<V, part_g>, &interior_solve<V, part_g>},
      &neg_stats<V>,
      &neg_moments<V>,
      &weights_asls<V>,
      &weights_logistic<V>,
      &weights_airpls<V>,
  };
}

}  // namespace
}  // namespace ramanbench::spectra::detail
