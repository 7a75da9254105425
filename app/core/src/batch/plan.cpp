// Loading and checking batch plans. ConfigTable gives typed, line-numbered access; the one
// key it cannot read — excitation_nm, a mixed array of numbers and "calibrated" — is read
// from a second toml++ parse of the same text, which also yields the normalised text the
// plan hash is taken over.
#include "ramanbench/core/batch/plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/base/config_table.hpp"
#include "ramanbench/calibration/result_file.hpp"

namespace ramanbench::core::batch {
namespace {

namespace fs = std::filesystem;

std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 1469598103934665603ULL) {
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

PlanLocation location(const ConfigTable& t, std::string_view key, const std::string& file) {
  return {file, t.line_of(key), t.path().empty() ? std::string(key) : t.path() + "." + std::string(key)};
}

template <class T>
Result<T> in_range(const ConfigTable& t, std::string_view key, T value, T lo, T hi, std::string_view unit) {
  if (value < lo || value > hi)
    return tl::unexpected(
        unit.empty() ? t.error_at(key, fmt::format("{} out of range {} ... {}", value, lo, hi))
                     : t.error_at(key, fmt::format("{} {} out of range {} ... {} {}", value, unit, lo, hi, unit)));
  return value;
}

Result<double> number_in(const ConfigTable& t, std::string_view key, double fallback, double lo, double hi,
                         std::string_view unit) {
  auto v = t.number_or(key, fallback);
  if (!v) return tl::unexpected(v.error());
  return in_range(t, key, *v, lo, hi, unit);
}

Result<int> int_in(const ConfigTable& t, std::string_view key, long long fallback, long long lo, long long hi) {
  auto v = t.integer_or(key, fallback);
  if (!v) return tl::unexpected(v.error());
  auto r = in_range(t, key, *v, lo, hi, "");
  if (!r) return tl::unexpected(r.error());
  return static_cast<int>(*r);
}

Result<std::chrono::milliseconds> ms_in(const ConfigTable& t, std::string_view key, long long fallback_ms,
                                        long long hi_ms) {
  auto v = number_in(t, key, static_cast<double>(fallback_ms), 0, static_cast<double>(hi_ms), "ms");
  if (!v) return tl::unexpected(v.error());
  return std::chrono::milliseconds(static_cast<long long>(std::llround(*v)));
}

bool safe_name(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) {
                       return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                              c == '_' || c == '.';
                     }) &&
         s.front() != '.';
}

Result<CalibrationInput> read_calibration(const ConfigTable& t, const fs::path& base_dir) {
  if (auto ok = t.allow_only({"result"}); !ok) return tl::unexpected(ok.error());
  auto rel = t.required_string("result");
  if (!rel) return tl::unexpected(rel.error());
  CalibrationInput c;
  c.result = fs::path(*rel).is_absolute() || base_dir.empty() ? fs::path(*rel) : base_dir / *rel;
  auto r = calibration::read_result(c.result);
  if (!r) return tl::unexpected(t.error_at("result", r.error().message));
  if (!r->lambda_opt_nm)
    return tl::unexpected(
        t.error_at("result", fmt::format("{}: no lambda_opt_nm.value (not a calibration result)", c.result.string())));
  if (!r->converged)
    return tl::unexpected(t.error_at(
        "result", fmt::format("{}: the calibration did not converge ({}): no usable lambda_opt", c.result.string(),
                              !r->reason.empty()   ? r->reason
                              : !r->status.empty() ? r->status
                                                   : std::string("unknown"))));
  c.lambda_opt_nm = r->lambda_opt_nm->value;
  c.lambda_opt_sigma_nm = r->lambda_opt_nm->sigma;
  c.plausible = r->lambda_plausible;
  c.plausibility_reason = r->lambda_plausible_reason;
  if (!(c.lambda_opt_nm > 100 && c.lambda_opt_nm < 5000))
    return tl::unexpected(t.error_at(
        "result", fmt::format("{}: lambda_opt {} nm is not a laser wavelength", c.result.string(), c.lambda_opt_nm)));
  return c;
}

// sample[i].excitation_nm: a number, "calibrated", or an array of those.
Result<std::vector<Excitation>> read_excitations(const ConfigTable& s, const toml::node* node,
                                                 const std::optional<CalibrationInput>& cal, const std::string& file) {
  const auto where = location(s, "excitation_nm", file);
  if (!node) return tl::unexpected(s.error_at("excitation_nm", "is required"));
  std::vector<const toml::node*> items;
  if (const auto* a = node->as_array()) {
    for (const auto& e : *a) items.push_back(&e);
  } else {
    items.push_back(node);
  }
  if (items.empty()) return tl::unexpected(s.error_at("excitation_nm", "is empty"));
  std::vector<Excitation> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto* e = items[i];
    Excitation x;
    x.where = where;
    if (e->source().begin.line > 0) x.where.line = static_cast<int>(e->source().begin.line);
    if (const auto* str = e->as_string()) {
      if (str->get() != "calibrated")
        return tl::unexpected(s.error_at(
            "excitation_nm", fmt::format("element {} is \"{}\": a wavelength in nm or \"calibrated\"", i, str->get())));
      if (!cal)
        return tl::unexpected(s.error_at("excitation_nm", "\"calibrated\" needs [calibration] result = \"R.json\""));
      x.calibrated = true;
      x.requested_nm = cal->lambda_opt_nm;
      x.lambda_sigma_nm = cal->lambda_opt_sigma_nm;
    } else if (const auto f = e->value<double>()) {
      if (!(*f >= 200 && *f <= 2000))
        return tl::unexpected(
            s.error_at("excitation_nm", fmt::format("element {}: {} nm out of range 200 ... 2000 nm", i, *f)));
      x.requested_nm = *f;
    } else {
      return tl::unexpected(
          s.error_at("excitation_nm", fmt::format("element {} must be a number (nm) or \"calibrated\"", i)));
    }
    x.wavelength_nm = x.requested_nm;
    for (const auto& prev : out)
      if (std::abs(prev.wavelength_nm - x.wavelength_nm) < 1e-6)
        return tl::unexpected(s.error_at("excitation_nm", fmt::format("{:.3f} nm is listed twice", x.wavelength_nm)));
    out.push_back(std::move(x));
  }
  return out;
}

Result<OutputSettings> read_output(const ConfigTable& t) {
  if (auto ok = t.allow_only({"formats", "process", "peaks_csv"}); !ok) return tl::unexpected(ok.error());
  OutputSettings o;
  auto formats = t.string_array("formats");
  if (!formats) return tl::unexpected(formats.error());
  if (*formats) {
    o.csv = o.jcamp = o.json = o.png = false;
    for (const auto& f : **formats) {
      if (f == "csv")
        o.csv = true;
      else if (f == "jdx" || f == "jcamp")
        o.jcamp = true;
      else if (f == "json")
        o.json = true;
      else if (f == "png")
        o.png = true;
      else
        return tl::unexpected(t.error_at("formats", fmt::format("unknown format '{}' (csv, jdx, json, png)", f)));
    }
    if (!o.csv && !o.jcamp && !o.json)
      return tl::unexpected(t.error_at("formats", "needs at least one of csv, jdx, json"));
  }
  auto process = t.boolean_or("process", true);
  if (!process) return tl::unexpected(process.error());
  o.process = *process;
  auto peaks = t.boolean_or("peaks_csv", o.process);
  if (!peaks) return tl::unexpected(peaks.error());
  o.peaks_csv = *peaks && o.process;
  return o;
}

Result<AcquisitionSettings> read_acquisition(const ConfigTable& t) {
  if (auto ok = t.allow_only({"integration_ms", "accumulations", "dark_frames", "throwaway_frames", "laser_warmup_ms",
                              "settle_timeout_ms", "wavelength_tolerance_nm", "power_tolerance_rel", "repeat_delay_ms",
                              "sample_delay_ms", "electric_dark", "nonlinearity"});
      !ok)
    return tl::unexpected(ok.error());
  AcquisitionSettings a;
  auto integration = number_in(t, "integration_ms", a.integration_ms, 0.001, 600000, "ms");
  auto acc = int_in(t, "accumulations", 1, 1, 10000);
  auto darks = int_in(t, "dark_frames", 0, 0, 10000);
  auto throwaway = int_in(t, "throwaway_frames", 0, 0, 1000);
  auto warmup = ms_in(t, "laser_warmup_ms", 0, 3600000);
  auto settle = ms_in(t, "settle_timeout_ms", 30000, 3600000);
  auto wl_tol = number_in(t, "wavelength_tolerance_nm", a.wavelength_tolerance_nm, 1e-4, 10, "nm");
  auto p_tol = number_in(t, "power_tolerance_rel", a.power_tolerance_rel, 1e-4, 0.5, "");
  auto rep = ms_in(t, "repeat_delay_ms", 0, 86400000);
  auto smp = ms_in(t, "sample_delay_ms", 0, 86400000);
  auto edark = t.boolean_or("electric_dark", false);
  auto nl = t.boolean_or("nonlinearity", false);
  for (const Error* e :
       {integration ? nullptr : &integration.error(), acc ? nullptr : &acc.error(), darks ? nullptr : &darks.error(),
        throwaway ? nullptr : &throwaway.error(), warmup ? nullptr : &warmup.error(),
        settle ? nullptr : &settle.error(), wl_tol ? nullptr : &wl_tol.error(), p_tol ? nullptr : &p_tol.error(),
        rep ? nullptr : &rep.error(), smp ? nullptr : &smp.error(), edark ? nullptr : &edark.error(),
        nl ? nullptr : &nl.error()})
    if (e) return tl::unexpected(*e);
  a.integration_ms = *integration;
  a.accumulations = *acc;
  a.dark_frames = *darks;
  a.throwaway_frames = *throwaway;
  a.laser_warmup = *warmup;
  if (*settle < std::chrono::milliseconds(1)) return tl::unexpected(t.error_at("settle_timeout_ms", "must be > 0 ms"));
  a.settle_timeout = *settle;
  a.wavelength_tolerance_nm = *wl_tol;
  a.power_tolerance_rel = *p_tol;
  a.delay_between_repeats = *rep;
  a.delay_between_samples = *smp;
  a.electric_dark = *edark;
  a.nonlinearity = *nl;
  return a;
}

// [[...spectrometers]]: one unit per excitation range (instruments, or one sample's own).
Result<std::vector<SpectrometerChoice>> read_spectrometer_ranges(const ConfigTable& t, const std::string& file) {
  std::vector<SpectrometerChoice> out;
  auto ranges = t.table_array("spectrometers");
  if (!ranges) return tl::unexpected(ranges.error());
  for (const auto& r : *ranges) {
    if (auto ok = r.allow_only({"uri", "min_excitation_nm", "max_excitation_nm"}); !ok)
      return tl::unexpected(ok.error());
    SpectrometerChoice c;
    auto uri = r.required_string("uri");
    auto lo = number_in(r, "min_excitation_nm", 0, 0, 5000, "nm");
    auto hi = number_in(r, "max_excitation_nm", 5000, 0, 5000, "nm");
    if (!uri) return tl::unexpected(uri.error());
    if (!lo) return tl::unexpected(lo.error());
    if (!hi) return tl::unexpected(hi.error());
    if (*hi < *lo)
      return tl::unexpected(
          r.error_at("max_excitation_nm", fmt::format("{} nm is below min_excitation_nm {} nm", *hi, *lo)));
    c.uri = *uri;
    c.min_excitation_nm = *lo;
    c.max_excitation_nm = *hi;
    c.where = location(r, "uri", file);
    out.push_back(std::move(c));
  }
  return out;
}

Result<Instruments> read_instruments(const ConfigTable& t, const std::string& file) {
  if (auto ok = t.allow_only({"laser", "spectrometer", "spectrometers", "power_meter"}); !ok)
    return tl::unexpected(ok.error());
  Instruments in;
  auto laser = t.required_string("laser");
  if (!laser) return tl::unexpected(laser.error());
  in.laser_uri = *laser;
  auto meter = t.string_or("power_meter", "");
  if (!meter) return tl::unexpected(meter.error());
  in.power_meter_uri = *meter;
  auto ranges = read_spectrometer_ranges(t, file);
  if (!ranges) return tl::unexpected(ranges.error());
  in.spectrometers = std::move(*ranges);
  auto single = t.string("spectrometer");
  if (!single) return tl::unexpected(single.error());
  if (*single) {
    SpectrometerChoice c;
    c.uri = **single;
    c.min_excitation_nm = 0;
    c.max_excitation_nm = 1e9;
    c.where = location(t, "spectrometer", file);
    in.spectrometers.push_back(std::move(c));  // last: the fallback after the ranges
  }
  if (in.spectrometers.empty())
    return tl::unexpected(t.error_at("", "needs spectrometer = URI or [[instruments.spectrometers]] entries"));
  return in;
}

std::string stem_of(const Sample& s, const Excitation& e, int repeat) {
  return fmt::format("{}_ex{:.2f}nm_r{:03d}", s.name, e.wavelength_nm, repeat);
}

}  // namespace

std::vector<Step> plan_steps(const Plan& plan) {
  std::vector<Step> steps;
  for (std::size_t si = 0; si < plan.samples.size(); ++si) {
    const auto& s = plan.samples[si];
    for (std::size_t ei = 0; ei < s.excitations.size(); ++ei)
      for (int r = 1; r <= s.repeats; ++r) steps.push_back({steps.size(), si, ei, r, stem_of(s, s.excitations[ei], r)});
  }
  return steps;
}

const std::string& spectrometer_for(const Plan& plan, const Step& step) {
  const auto& s = plan.samples[step.sample];
  if (!s.spectrometer_uri.empty()) return s.spectrometer_uri;
  const double ex = s.excitations[step.excitation].wavelength_nm;
  for (const auto& c : s.spectrometers)
    if (ex >= c.min_excitation_nm && ex <= c.max_excitation_nm) return c.uri;
  for (const auto& c : plan.instruments.spectrometers)
    if (ex >= c.min_excitation_nm && ex <= c.max_excitation_nm) return c.uri;
  return plan.instruments.spectrometers.back().uri;
}

Result<Plan> load_plan_text(std::string_view text, std::string source_name, const fs::path& base_dir,
                            std::span<const spectra::ReferenceStandard> standards) {
  auto doc = ConfigDocument::parse(text, source_name);
  if (!doc) return tl::unexpected(doc.error());
  toml::table raw;
  try {
    raw = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    return fail(Errc::parse_error, fmt::format("{}: {}", source_name, e.description()));
  }
  const ConfigTable root = (*doc)->root();
  if (auto ok =
          root.allow_only({"plan", "instruments", "acquisition", "calibration", "sample", "processing", "output"});
      !ok)
    return tl::unexpected(ok.error());
  Plan plan;
  plan.source = source_name;
  auto meta = root.table("plan");
  if (!meta) return tl::unexpected(meta.error());
  if (*meta) {
    if (auto ok = (*meta)->allow_only({"name", "description"}); !ok) return tl::unexpected(ok.error());
    auto name = (*meta)->string_or("name", "");
    if (!name) return tl::unexpected(name.error());
    plan.name = *name;
    if (auto d = (*meta)->string("description"); !d) return tl::unexpected(d.error());
  }
  if (plan.name.empty()) plan.name = fs::path(source_name).stem().string();

  auto inst = root.table("instruments");
  if (!inst) return tl::unexpected(inst.error());
  if (!*inst)
    return tl::unexpected(root.error_at("instruments", "is required ([instruments] laser = URI, spectrometer = URI)"));
  auto instruments = read_instruments(**inst, source_name);
  if (!instruments) return tl::unexpected(instruments.error());
  plan.instruments = std::move(*instruments);

  auto acq = root.table("acquisition");
  if (!acq) return tl::unexpected(acq.error());
  if (*acq) {
    auto a = read_acquisition(**acq);
    if (!a) return tl::unexpected(a.error());
    plan.acquisition = *a;
  }
  auto cal = root.table("calibration");
  if (!cal) return tl::unexpected(cal.error());
  if (*cal) {
    auto c = read_calibration(**cal, base_dir);
    if (!c) return tl::unexpected(c.error());
    plan.calibration = std::move(*c);
    if (!plan.calibration->plausible)
      plan.warnings.push_back(fmt::format("{}: calibrated lambda_opt {:.6f} nm is flagged implausible: {}",
                                          plan.calibration->result.string(), plan.calibration->lambda_opt_nm,
                                          plan.calibration->plausibility_reason));
  }
  auto out = root.table("output");
  if (!out) return tl::unexpected(out.error());
  if (*out) {
    auto o = read_output(**out);
    if (!o) return tl::unexpected(o.error());
    plan.output = *o;
  }
  auto proc = root.table("processing");
  if (!proc) return tl::unexpected(proc.error());
  if (*proc) {
    auto p = spectra::parse_pipeline(**proc, standards);
    if (!p) return tl::unexpected(p.error());
    plan.processing = std::move(*p);
  }
  if (plan.processing.dark && plan.acquisition.dark_frames > 0)
    return tl::unexpected((*proc)->error_at("dark", "a stored dark and acquisition.dark_frames exclude each other"));

  auto samples = root.table_array("sample");
  if (!samples) return tl::unexpected(samples.error());
  if (samples->empty()) return tl::unexpected(root.error_at("sample", "the plan has no [[sample]]"));
  const auto* raw_samples = raw["sample"].as_array();
  std::size_t total = 0;
  for (std::size_t i = 0; i < samples->size(); ++i) {
    const auto& t = (*samples)[i];
    if (auto ok = t.allow_only({"name", "spectrometer", "spectrometers", "excitation_nm", "power_mw",
                                "target_power_at_sample_mw", "repeats", "integration_ms", "accumulations",
                                "series_frames", "series_format"});
        !ok)
      return tl::unexpected(ok.error());
    Sample s;
    s.where = location(t, "name", source_name);
    auto name = t.required_string("name");
    if (!name) return tl::unexpected(name.error());
    if (!safe_name(*name))
      return tl::unexpected(
          t.error_at("name", fmt::format("'{}': use letters, digits, '-', '_' and '.' (it names files)", *name)));
    for (const auto& prev : plan.samples)
      if (prev.name == *name)
        return tl::unexpected(t.error_at("name", fmt::format("sample '{}' is defined twice", *name)));
    s.name = *name;
    auto spectro = t.string_or("spectrometer", "");
    if (!spectro) return tl::unexpected(spectro.error());
    s.spectrometer_uri = *spectro;
    auto own_ranges = read_spectrometer_ranges(t, source_name);
    if (!own_ranges) return tl::unexpected(own_ranges.error());
    s.spectrometers = std::move(*own_ranges);
    const toml::node* ex_node = nullptr;
    if (raw_samples && i < raw_samples->size())
      if (const auto* tt = (*raw_samples)[i].as_table()) ex_node = tt->get("excitation_nm");
    auto ex = read_excitations(t, ex_node, plan.calibration, source_name);
    if (!ex) return tl::unexpected(ex.error());
    s.excitations = std::move(*ex);
    // power_mw: one number, or one per excitation (a sweep from UV to NIR spans orders of
    // magnitude in scattering, so each wavelength gets the power that keeps it unsaturated).
    const toml::node* power_node = nullptr;
    if (raw_samples && i < raw_samples->size())
      if (const auto* tt = (*raw_samples)[i].as_table()) power_node = tt->get("power_mw");
    if (power_node == nullptr) return tl::unexpected(t.error_at("power_mw", "is required"));
    s.power_where = location(t, "power_mw", source_name);
    std::vector<double> powers;
    if (const auto* arr = power_node->as_array()) {
      if (arr->size() != s.excitations.size())
        return tl::unexpected(t.error_at(
            "power_mw", fmt::format("has {} values for {} excitation wavelengths", arr->size(), s.excitations.size())));
      for (std::size_t k = 0; k < arr->size(); ++k) {
        const auto v = (*arr)[k].value<double>();
        if (!v) return tl::unexpected(t.error_at("power_mw", fmt::format("element {} must be a number (mW)", k)));
        powers.push_back(*v);
      }
    } else if (const auto v = power_node->value<double>()) {
      powers.assign(s.excitations.size(), *v);
    } else {
      return tl::unexpected(t.error_at("power_mw", "expected a number (mW) or an array of them, one per excitation"));
    }
    for (std::size_t k = 0; k < powers.size(); ++k) {
      if (!(powers[k] > 0 && powers[k] <= 10000))
        return tl::unexpected(t.error_at("power_mw", fmt::format("{} mW out of range (0, 10000] mW", powers[k])));
      s.excitations[k].power_mw = powers[k];
      s.excitations[k].power_where = s.power_where;
    }
    s.power_mw = powers.front();
    auto target = t.number("target_power_at_sample_mw");
    if (!target) return tl::unexpected(target.error());
    if (*target && !(**target > 0 && **target <= 10000))
      return tl::unexpected(
          t.error_at("target_power_at_sample_mw", fmt::format("{} mW out of range (0, 10000] mW", **target)));
    s.target_power_at_sample_mw = *target;
    auto repeats = int_in(t, "repeats", 1, 1, 1000000);
    if (!repeats) return tl::unexpected(repeats.error());
    s.repeats = *repeats;
    auto integ = t.number("integration_ms");
    if (!integ) return tl::unexpected(integ.error());
    if (*integ) {
      auto r = in_range(t, "integration_ms", **integ, 0.001, 600000.0, "ms");
      if (!r) return tl::unexpected(r.error());
      s.integration_ms = *r;
    }
    if (t.has("accumulations")) {
      auto acc = int_in(t, "accumulations", 1, 1, 10000);
      if (!acc) return tl::unexpected(acc.error());
      s.accumulations = *acc;
    }
    if (t.has("series_frames")) {
      auto n = int_in(t, "series_frames", 1, 1, 10000000);
      if (!n) return tl::unexpected(n.error());
      s.series_frames = *n;
      if (s.accumulations.value_or(plan.acquisition.accumulations) != 1)
        return tl::unexpected(t.error_at("series_frames", "records single exposures: accumulations must be 1"));
    }
    auto sfmt = t.string_or("series_format", "h5");
    if (!sfmt) return tl::unexpected(sfmt.error());
    if (*sfmt != "h5" && *sfmt != "csv")
      return tl::unexpected(t.error_at("series_format", fmt::format("'{}': \"h5\" (HDF5) or \"csv\"", *sfmt)));
    s.series_format = *sfmt;
    total += s.excitations.size() * static_cast<std::size_t>(s.repeats);
    plan.samples.push_back(std::move(s));
  }
  if (total > 10000000)
    return tl::unexpected(root.error_at("sample", fmt::format("{} spectra planned: more than 10 million", total)));

  // The hash covers everything that decides which spectra are taken and how, but not the
  // instrument URIs: a resumed run may find the spectrometer on another port.
  toml::table hashed = raw;
  hashed.erase("instruments");
  std::ostringstream normal;
  normal << toml::toml_formatter(hashed);
  std::uint64_t h = fnv1a(normal.str());
  for (const auto& s : plan.samples)
    for (const auto& e : s.excitations) h = fnv1a(fmt::format("{}:{:.9f};", s.name, e.requested_nm), h);
  plan.hash = h;
  return plan;
}

Result<Plan> load_plan(const fs::path& path, std::span<const spectra::ReferenceStandard> standards) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return load_plan_text(*text, path.string(), path.parent_path(), standards);
}

Result<void> check_reachable(Plan& plan, const instruments::LaserIdentity& laser) {
  const double lo = laser.tune_min_nm, hi = laser.tune_max_nm;
  const auto at = [](const PlanLocation& w, const std::string& msg) {
    return fail(Errc::invalid_argument, fmt::format("{}:{}: key '{}': {}", w.file, w.line, w.key, msg));
  };
  for (auto& s : plan.samples) {
    for (auto& e : s.excitations) {
      if (laser.max_power_mw > 0 && e.power_mw > laser.max_power_mw + 1e-9)
        return at(e.power_where, fmt::format("{} mW above the laser's maximum {} mW ({})", e.power_mw,
                                             laser.max_power_mw, laser.model));
      const double want = e.requested_nm;
      if (want >= lo - 1e-9 && want <= hi + 1e-9) {
        e.wavelength_nm = want;
        continue;
      }
      if (!e.calibrated)
        return at(e.where,
                  fmt::format("{} nm is not reachable: the laser ({}) tunes {} ... {} nm", want, laser.model, lo, hi));
      e.wavelength_nm = std::clamp(want, lo, hi);
      e.note = fmt::format(
          "calibrated lambda_opt {:.6f} nm is outside the laser's {} ... {} nm; using the nearest reachable {:.3f} nm",
          want, lo, hi, e.wavelength_nm);
      plan.warnings.push_back(fmt::format("{}:{}: sample '{}': {}", e.where.file, e.where.line, s.name, e.note));
    }
    for (std::size_t i = 0; i < s.excitations.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (std::abs(s.excitations[i].wavelength_nm - s.excitations[j].wavelength_nm) < 1e-6)
          return at(s.excitations[i].where, fmt::format("sample '{}': two excitations end up at {:.3f} nm", s.name,
                                                        s.excitations[i].wavelength_nm));
  }
  return {};
}

}  // namespace ramanbench::core::batch
