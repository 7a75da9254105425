// Test helpers: owned snapshots turned into UiInputs, and a harness that runs the operator
// UI under the headless driver and collects the commands.
#pragma once

#include <cmath>
#include <vector>

#include "ramanbench/core/ui_model.hpp"
#include "ramanbench/gui/operator_ui.hpp"
#include "ramanbench/gui_test/headless_driver.hpp"

namespace ramanbench::gui::testing {

inline core::SpectrumSnapshot make_spectrum(std::uint64_t seq, double peak_at_px = 500, std::size_t n = 1024) {
  core::SpectrumSnapshot s;
  s.sequence = seq;
  s.x.resize(n);
  s.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = static_cast<double>(i);
    const double d = (static_cast<double>(i) - peak_at_px) / 4.0;
    s.y[i] = 100 + 1000 / (1 + d * d);
  }
  s.wavelength_coeffs = {795.0, 0.25, -1.0e-5};
  s.excitation_nm = 785.0;
  s.integration_ms = 10;
  s.peaks = {{peak_at_px, 1100, {}}};
  return s;
}

inline core::StatusSnapshot connected_status() {
  core::StatusSnapshot st;
  st.device.connection = core::Connection::connected;
  st.device.uri = "sim:laser, sim:wasatch-785";
  st.device.laser.connection = core::Connection::connected;
  st.device.laser.state = core::LaserState::off;
  st.device.laser.interlock = core::InterlockState::closed;
  // What a connected RBL-1 reports.
  st.device.laser.max_power_mw = 500;
  st.device.laser.min_wavelength_nm = 770;
  st.device.laser.max_wavelength_nm = 800;
  st.device.laser.wavelength_setpoint_nm = st.device.laser.actual_wavelength_nm = 785;
  st.device.laser.diode_temperature_c = st.device.laser.tec_temperature_c = 25;
  st.device.spectrometer.connection = core::Connection::connected;
  return st;
}

struct Harness {
  core::SpectrumSnapshot spectrum = make_spectrum(1);
  core::StatusSnapshot status = connected_status();
  bool has_spectrum = true;
  UiState state;
  std::vector<core::UiCommand> commands;
  gui_test::HeadlessDriver driver{[this] { frame(); }};

  void frame() {
    const auto in = core::make_ui_inputs(has_spectrum ? &spectrum : nullptr, &status, 0.0);
    for (auto& c : draw_operator_ui(state, in)) commands.push_back(std::move(c));
  }
  template <class C>
  [[nodiscard]] int count() const {
    int n = 0;
    for (const auto& c : commands) n += core::holds<C>(c) ? 1 : 0;
    return n;
  }
  void set_laser(core::LaserState s, bool operator_armed) {
    status.device.laser.state = s;
    status.device.laser.operator_armed = operator_armed;
  }
  // The plot's data x at a screen x, with the view of the last frame.
  [[nodiscard]] double data_x_at(float px) const {
    const auto& v = state.plot;
    return px_to_data(px, v.x, v.area_x0, v.area_x1);
  }
};

}  // namespace ramanbench::gui::testing
