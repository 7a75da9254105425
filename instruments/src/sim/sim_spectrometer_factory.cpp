// The simulated devices behind the sim: URIs, with their benches' default lasers, their
// serials and the units an EEPROM dump describes.
#include <cstdio>

#include "ramanbench/instruments/sim_spectro_device.hpp"

namespace ramanbench::instruments {

LaserIllumination default_sim_laser(std::string_view model) {
  if (model == "usb4000") return {true, 50, 532};
  if (model == "wasatch-785") return {false, 0, 785};  // it has its own laser
  return {true, 100, 785};
}

std::string default_sim_serial(std::string_view model, int index) {
  const char* prefix = model == "usb4000" ? "USB4C" : model == "usb2000plus" ? "USB2+F" : "WP-SIM";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%04d", prefix, index + 1);
  return buf;
}

Result<std::shared_ptr<SimUsbDevice>> make_sim_spectrometer_device(std::string_view model, SimScene scene,
                                                                   std::shared_ptr<SimSpectroClock> clock,
                                                                   const SimUnitOptions& o) {
  if (!clock) clock = make_steady_sim_clock();
  const std::string serial = !o.serial.empty() ? o.serial : default_sim_serial(model, o.index);
  if (const auto* variant = sim_ocean::find_variant(model)) {
    sim_ocean::Unit unit;
    if (!o.eeprom_dump.empty()) {
      auto u = sim_ocean::unit_from_dump(*variant, o.eeprom_dump, o.eeprom_source);
      if (!u) return tl::unexpected(u.error());
      unit = std::move(*u);
      if (!o.serial.empty()) unit.set_text(0, o.serial);
      if (scene.range_nm)
        return fail(Errc::invalid_argument, "range_nm and eeprom= both set the wavelength axis; give one");
    } else {
      unit = sim_ocean::make_unit(*variant, serial, scene.range_nm);
    }
    unit.full_speed = o.full_speed;
    if (!scene.laser) {
      const auto l = default_sim_laser(model);
      scene.laser = [l] { return l; };
    }
    return std::shared_ptr<SimUsbDevice>(
        std::make_shared<SimOceanDevice>(std::move(unit), std::move(scene), std::move(clock)));
  }
  if (model == "wasatch-785") {
    sim_wasatch::Unit unit;
    if (!o.eeprom_dump.empty()) {
      auto u = sim_wasatch::unit_from_dump(o.eeprom_dump, o.wasatch_product_id, o.eeprom_source);
      if (!u) return tl::unexpected(u.error());
      unit = std::move(*u);
    } else {
      auto f = sim_wasatch::wasatch_785_fields();
      f.serial_number = !o.serial.empty() ? o.serial : o.index == 0 ? f.serial_number : serial;
      unit = sim_wasatch::make_unit(f, o.wasatch_product_id);
    }
    return std::shared_ptr<SimUsbDevice>(
        std::make_shared<SimWasatchDevice>(std::move(unit), std::move(scene), std::move(clock)));
  }
  return fail(Errc::not_found,
              "unknown simulated spectrometer '" + std::string(model) + "' (usb2000plus, usb4000, wasatch-785)");
}

}  // namespace ramanbench::instruments
