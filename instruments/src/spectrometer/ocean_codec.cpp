// OOI byte layouts (frames, EEPROM slot replies) and the dark / nonlinearity corrections of
// docs/protocols.md, "Ocean frames and corrections", independent of any transport.
#include <charconv>
#include <cmath>

#include "spectrometer/ocean_spectrometer.hpp"

namespace ramanbench::instruments {

Result<std::vector<std::uint16_t>> decode_ocean_frame(std::span<const std::uint8_t> frame, std::size_t pixels) {
  const std::size_t expected = pixels * 2 + 1;
  if (frame.size() != expected)
    return fail(Errc::device, "ocean frame has " + std::to_string(frame.size()) + " bytes, the model expects " +
                                  std::to_string(expected) + " (" + std::to_string(pixels) + " pixels + sync)");
  if (frame.back() != k_ocean_sync_byte)
    return fail(Errc::device,
                "ocean frame out of synchronization: last byte is " + std::to_string(frame.back()) + ", not 0x69");
  std::vector<std::uint16_t> px(pixels);
  for (std::size_t i = 0; i < pixels; ++i) px[i] = static_cast<std::uint16_t>(frame[2 * i] | (frame[2 * i + 1] << 8));
  return px;
}

Result<std::string> decode_ocean_slot(std::span<const std::uint8_t> reply, int slot) {
  if (reply.size() < 3)
    return fail(Errc::device, "eeprom slot " + std::to_string(slot) + ": reply of " + std::to_string(reply.size()) +
                                  " bytes is too short");
  if (reply[0] != ocean_op::query_eeprom || reply[1] != slot)
    return fail(Errc::device, "eeprom slot " + std::to_string(slot) + ": reply echoes opcode " +
                                  std::to_string(reply[0]) + " slot " + std::to_string(reply[1]));
  std::string text;
  for (std::size_t i = 2; i < reply.size() && reply[i] != 0; ++i) text += static_cast<char>(reply[i]);
  return text;
}

Result<double> parse_ocean_slot_number(std::string_view text, int slot) {
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t' || t.back() == '\r' || t.back() == '\n'))
    t.remove_suffix(1);
  double v = 0;
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc{} || ptr != t.data() + t.size() || !std::isfinite(v))
    return fail(Errc::parse_error,
                "eeprom slot " + std::to_string(slot) + ": '" + std::string(text) + "' is not a number");
  return v;
}

OceanCorrection correct_ocean_counts(std::vector<double>& counts, std::pair<std::size_t, std::size_t> dark_pixels,
                                     std::span<const double> nl, bool dark, bool linearise) {
  OceanCorrection r;
  if (!dark && !linearise) return r;
  double edark = 0;
  if (dark_pixels.second < counts.size() && dark_pixels.first <= dark_pixels.second) {
    for (std::size_t i = dark_pixels.first; i <= dark_pixels.second; ++i) edark += counts[i];
    edark /= static_cast<double>(dark_pixels.second - dark_pixels.first + 1);
  }
  // (1) subtract the electric dark
  for (auto& c : counts) c -= edark;
  if (linearise) {
    // (2) divide by P(x) at the dark-corrected value, only if P is usable over the whole frame
    std::vector<double> p(counts.size());
    bool usable = !nl.empty();
    for (std::size_t i = 0; i < counts.size() && usable; ++i) {
      p[i] = spectra::evaluate_polynomial(nl, counts[i]);
      usable = std::isfinite(p[i]) && p[i] > 0;
    }
    if (usable) {
      for (std::size_t i = 0; i < counts.size(); ++i) counts[i] /= p[i];
      r.nonlinearity_applied = true;
    } else {
      r.warning = "nonlinearity polynomial is not positive and finite over the frame; correction skipped";
    }
  }
  // (3) only linearity was requested: add the dark back
  if (!dark) {
    for (auto& c : counts) c += edark;
  } else {
    r.dark_applied = true;
  }
  return r;
}

}  // namespace ramanbench::instruments
