// The OOI model table (docs/protocols.md, "Ocean models and endpoints"). Trigger numbering is per model.
#include "spectrometer/ocean_model.hpp"

#include <array>

namespace ramanbench::instruments {
namespace {

using std::chrono::microseconds;

constexpr std::array<OceanModel, 2> k_models{{
    {"USB2000+",
     0x101E,
     2048,
     0x01,
     0x81,
     0x82,
     0x81,
     std::nullopt,
     0,
     1,
     microseconds(1000),
     microseconds(655'350'000),
     65535,
     {6, 20},
     0},
    {"USB4000",
     0x1022,
     3840,
     0x01,
     0x81,
     0x82,
     0x81,
     std::uint8_t{0x86},
     2048,
     1,
     microseconds(10),
     microseconds(65'535'000),
     65535,
     {5, 15},
     0},
}};

}  // namespace

std::span<const OceanModel> ocean_models() { return k_models; }

const OceanModel* find_ocean_model(std::uint16_t product_id) {
  for (const auto& m : k_models)
    if (m.product_id == product_id) return &m;
  return nullptr;
}

}  // namespace ramanbench::instruments
