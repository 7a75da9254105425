// Processing, Calibration and Batch panels: settings become commands, progress and results
// come from UiInputs (the work itself runs on the device/worker side).
#include <fmt/format.h>

#include "ui_widgets.hpp"

namespace ramanbench::gui::detail {

void processing_panel(UiState& s, const core::UiInputs& in, Commands& out) {
  auto& p = s.processing;
  bool changed = false;
  changed |= ImGui::Checkbox("Baseline", &p.baseline);
  track("proc/baseline");
  ImGui::SetNextItemWidth(180);
  float lam = static_cast<float>(p.baseline_lambda_log10);
  if (ImGui::SliderFloat("log10 lambda", &lam, 2.0f, 9.0f, "%.1f")) p.baseline_lambda_log10 = static_cast<double>(lam);
  track("proc/lambda");
  changed |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SetNextItemWidth(180);
  ImGui::SliderInt("Max iterations", &p.baseline_max_iterations, 1, 500);
  changed |= ImGui::IsItemDeactivatedAfterEdit();
  changed |= ImGui::Checkbox("Peaks", &p.peaks);
  ImGui::SetNextItemWidth(180);
  float thr = static_cast<float>(p.peak_threshold_sigma);
  if (ImGui::SliderFloat("Threshold (sigma)", &thr, 2.0f, 50.0f, "%.1f"))
    p.peak_threshold_sigma = static_cast<double>(thr);
  track("proc/threshold");
  changed |= ImGui::IsItemDeactivatedAfterEdit();
  if (changed) out.emplace_back(core::cmd::SetProcessing{p});

  const auto& pr = in.processing;
  ImGui::Text("Baseline: %d iterations, %s", pr.iterations, pr.converged ? "converged" : "NOT converged");
  if (!pr.convergence.empty()) {
    std::vector<float> c;
    for (double v : pr.convergence) c.push_back(static_cast<float>(std::log10(std::max(v, 1e-12))));
    ImGui::PlotLines("##conv", c.data(), static_cast<int>(c.size()), 0, "log10 change / iteration", -12.0f, 0.0f,
                     {-1, 40});
  }
  ImGui::Text("%zu peaks", pr.peaks.size());
  if (!pr.source.empty()) ImGui::TextColored(k_grey, "%.*s", static_cast<int>(pr.source.size()), pr.source.data());
}

void calibration_panel(UiState& s, const core::UiInputs& in, Commands& out) {
  static const core::CalibrationStatus none;
  const auto& c = in.calibration != nullptr ? *in.calibration : none;
  ImGui::SetNextItemWidth(-90);
  input_text("Trajectory", s.trajectory_path, "cal/trajectory");
  ImGui::SetNextItemWidth(-90);
  input_text("Scenario", s.scenario_path, "cal/scenario");
  if (!c.running) {
    if (button("Start run", "cal/start"))
      out.emplace_back(core::cmd::StartCalibration{s.trajectory_path, s.scenario_path});
  } else if (button("Cancel run", "cal/start")) {
    out.emplace_back(core::cmd::CancelCalibration{});
  }
  ImGui::ProgressBar(static_cast<float>(c.progress), {-1, 0}, c.stage.c_str());
  track("cal/progress");
  if (!c.error.empty()) ImGui::TextColored(k_red, "%s", c.error.c_str());
  const float w = ImGui::GetContentRegionAvail().x;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const auto& p = c.parameters[i];
    if (p.estimate.empty()) continue;
    ImGui::Text("%s = %.4g ± %.2g %s", p.name.c_str(), p.estimate.back(), p.sigma.back(), p.unit.c_str());
    const std::string id = fmt::format("##conv{}", i);
    convergence_plot(id.c_str(), p.t_s, p.estimate, p.sigma, p.truth ? &*p.truth : nullptr, w, 60);
  }
  if (c.lambda_opt_nm) {
    ImGui::Text("λ_opt = %.3f ± %.3f nm", *c.lambda_opt_nm, c.lambda_sigma_nm);
    track("cal/lambda");
    ImGui::TextColored(c.plausible ? k_green : k_amber, "%s", c.verdict.c_str());
    // Goes through the same laser-safety path as any other wavelength setpoint.
    if (button("Apply λ_opt to laser", "cal/apply", c.plausible, "not plausible"))
      out.emplace_back(core::cmd::ApplyLambdaOpt{*c.lambda_opt_nm});
  }
}

void batch_panel(UiState& s, const core::UiInputs& in, Commands& out) {
  static const core::BatchStatus none;
  const auto& b = in.batch != nullptr ? *in.batch : none;
  ImGui::SetNextItemWidth(-70);
  const bool enter = input_text("Plan", s.plan_path, "batch/plan");
  if (button("Load", "batch/load") || enter) out.emplace_back(core::cmd::LoadPlan{s.plan_path});
  ImGui::SameLine();
  if (button("Validate", "batch/validate", !b.plan_path.empty())) out.emplace_back(core::cmd::ValidatePlan{});
  ImGui::SameLine();
  if (!b.running) {
    if (button("Run", "batch/run", b.valid, b.validated ? "plan not valid" : "validate first"))
      out.emplace_back(core::cmd::RunPlan{});
  } else if (button("Cancel", "batch/run")) {
    out.emplace_back(core::cmd::CancelPlan{});
  }
  if (b.validated) ImGui::TextColored(b.valid ? k_green : k_amber, "%s", b.validation_message.c_str());
  const float frac = b.total_steps > 0 ? static_cast<float>(b.done_steps) / static_cast<float>(b.total_steps) : 0.0f;
  const auto label = fmt::format("{}/{} {}", b.done_steps, b.total_steps, b.current_step);
  ImGui::ProgressBar(frac, {-1, 0}, label.c_str());
  track("batch/progress");
  if (!b.error.empty()) ImGui::TextColored(k_red, "%s", b.error.c_str());
  if (!b.results_dir.empty() && button("Open results", "batch/open"))
    out.emplace_back(core::cmd::OpenResults{b.results_dir});
}

}  // namespace ramanbench::gui::detail
