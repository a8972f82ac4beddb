// runs.csv, summary.md and the plots of a sweep.
#include "c3reg/sweep/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/chart.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/image_io.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"

namespace c3reg {

namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

std::string num(double v, int digits = 6) { return number_text(v, digits); }

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The finished runs of each cell, in grid order.
std::map<std::string, std::vector<const RunRecord*>> by_cell(const std::vector<RunRecord>& records) {
  std::map<std::string, std::vector<const RunRecord*>> out;
  for (const auto& r : records) out[r.run->cell_label].push_back(&r);
  return out;
}

std::vector<double> errors_of(const std::vector<const RunRecord*>& rs, bool rotation) {
  std::vector<double> v;
  for (const auto* r : rs)
    if (r->status == RunRecord::Status::Succeeded && r->has_errors)
      v.push_back(rotation ? r->rotation_error_deg : r->translation_error_mm);
  return v;
}

}  // namespace

const char* run_status_name(RunRecord::Status status) {
  switch (status) {
    case RunRecord::Status::Pending: return "pending";
    case RunRecord::Status::Succeeded: return "ok";
    case RunRecord::Status::Failed: return "failed";
  }
  return "?";
}

void read_run_result(const std::string& result_yaml, RunRecord* record) {
  const YAML::Node result = load_yaml_file(result_yaml, "run result");
  record->status = RunRecord::Status::Succeeded;
  record->loss_final = result["loss_final"].as<double>(kNaN);
  record->wall_time_s = result["wall_time_s"].as<double>(kNaN);
  record->evaluations = result["evaluations"].as<long>(0);
  const std::string gt = join_path(parent_dir(record->run->sequence_config), "gt.yaml");
  record->has_errors = path_exists(gt);
  if (!record->has_errors) return;
  const Eigen::Isometry3d T_gt = read_transform_file(gt, "ground_truth_transform");
  const TransformError e = transform_error(T_gt, read_transform_file(result_yaml, "final_transform"));
  const TransformError e0 = transform_error(T_gt, read_transform_file(result_yaml, "initial_transform"));
  record->rotation_error_deg = e.rotation_deg;
  record->translation_error_mm = e.translation_mm;
  record->initial_rotation_error_deg = e0.rotation_deg;
  record->initial_translation_error_mm = e0.translation_mm;
}

std::string runs_csv(const SweepSpec& spec, const std::vector<RunRecord>& records) {
  std::ostringstream out;
  out << "run";
  for (const auto& a : spec.axes) out << "," << csv_field(a.name);
  out << ",sequence,seed,status,rotation_error_deg,translation_error_mm,initial_rotation_error_deg,"
         "initial_translation_error_mm,loss_final,evaluations,wall_time_s,message\n";
  for (const auto& r : records) {
    out << csv_field(r.run->id);
    for (std::size_t a = 0; a < spec.axes.size(); ++a) out << "," << csv_field(spec.axes[a].values[r.run->cell[a]].label);
    out << "," << csv_field(r.run->sequence_name) << "," << r.run->seed << "," << run_status_name(r.status);
    if (r.status == RunRecord::Status::Succeeded) {
      if (r.has_errors)
        out << "," << num(r.rotation_error_deg) << "," << num(r.translation_error_mm) << ","
            << num(r.initial_rotation_error_deg) << "," << num(r.initial_translation_error_mm);
      else
        out << ",,,,";
      out << "," << num(r.loss_final, 8) << "," << r.evaluations << "," << num(r.wall_time_s, 4) << ",";
    } else {
      out << ",,,,,,,," << csv_field(r.message);
    }
    out << "\n";
  }
  return out.str();
}

ErrorStats error_stats(std::vector<double> v) {
  ErrorStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0;
  // Linear interpolation between order statistics (the usual "type 7" quantile).
  auto quantile = [&](double q) {
    const double h = q * (s.n - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min<std::size_t>(lo + 1, v.size() - 1);
    return v[lo] + (h - lo) * (v[hi] - v[lo]);
  };
  s.median = quantile(0.5);
  s.q25 = quantile(0.25);
  s.q75 = quantile(0.75);
  s.min = v.front();
  s.max = v.back();
  return s;
}

std::string summary_markdown(const SweepSpec& spec, const std::vector<RunRecord>& records, const SweepRecordInfo& info,
                             const std::vector<std::string>& plot_files) {
  std::ostringstream out;
  out << "# Sweep " << spec.name << (spec.quick ? " (quick profile)" : "") << "\n\n";
  if (!spec.description.empty()) out << spec.description << "\n\n";
  out << "- c3reg " << info.version << ", commit " << info.commit << "\n";
  out << "- " << info.date_utc << " on " << info.machine << "\n";
  if (info.slurm_submission > 0)
    out << "- " << records.size() << " runs, as Slurm array tasks of " << info.threads_per_run
        << " CPU(s) each; submission " << info.slurm_submission << " took " << num(info.wall_time_s, 4)
        << " s from sbatch to this merge, the finished runs " << num(info.run_time_s, 4)
        << " s of registration in all\n";
  else
    out << "- " << records.size() << " runs, " << info.jobs << " at once with " << info.threads_per_run
        << " thread(s) each; this invocation took " << num(info.wall_time_s, 4) << " s, the finished runs "
        << num(info.run_time_s, 4) << " s of registration in all\n";
  if (spec.synthetic)
    out << "- sequences: " << spec.synth.count << " synthetic, " << spec.synth.frames << " frames, trajectory "
        << spec.synth.trajectory << ", texture " << spec.synth.texture << ", image scale " << num(spec.synth.image_scale)
        << " (first seed " << spec.synth.first_seed << "), unless an axis changes them\n";
  if (info.max_sequences > 0)
    out << "- **partial:** only the first " << info.max_sequences << " sequences of the sweep (`--max-sequences`)\n";
  out << "\nErrors are the paper's equation 8 against the ground truth: rotation in degrees, translation in mm. "
         "Mean, median and standard deviation over the cell's finished runs; [min, max] beside.\n\n";
  const bool has_ref = !spec.reference.cells.empty();
  out << "| cell | runs | rotation mean (deg) | median | std | [min, max] | translation mean (mm) | median | std | "
         "[min, max] | registration (s) |"
      << (has_ref ? " reference (deg / mm) |" : "") << "\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|" << (has_ref ? "---|" : "") << "\n";
  const auto cells = by_cell(records);
  for (const auto& cell : sweep_cells(spec)) {
    const std::string label = cell_label(spec, cell);
    auto it = cells.find(label);
    if (it == cells.end()) continue;
    const ErrorStats r = error_stats(errors_of(it->second, true)), t = error_stats(errors_of(it->second, false));
    int ok = 0, failed = 0;
    double wall = 0;
    for (const auto* rec : it->second) {
      if (rec->status == RunRecord::Status::Succeeded) {
        ++ok;
        wall += rec->wall_time_s;
      }
      if (rec->status == RunRecord::Status::Failed) ++failed;
    }
    out << "| " << label << " | " << ok << "/" << it->second.size() << (failed ? " (" + std::to_string(failed) + " failed)" : "");
    if (r.n > 0)
      out << " | " << num(r.mean, 3) << " | " << num(r.median, 3) << " | " << num(r.std, 3) << " | [" << num(r.min, 3)
          << ", " << num(r.max, 3) << "] | " << num(t.mean, 3) << " | " << num(t.median, 3) << " | " << num(t.std, 3)
          << " | [" << num(t.min, 3) << ", " << num(t.max, 3) << "]";
    else
      out << " | – | – | – | – | – | – | – | –";
    out << " | " << (ok ? num(wall / ok, 4) : "–") << " |";
    if (has_ref) {
      std::string ref = "–";
      for (const auto& [l, v] : spec.reference.cells)
        if (l == label) ref = num(v.first, 4) + " / " + num(v.second, 4);
      out << " " << ref << " |";
    }
    out << "\n";
  }
  if (has_ref && !spec.reference.source.empty()) out << "\nReference: " << spec.reference.source << "\n";
  bool any_failed = false;
  for (const auto& r : records) any_failed |= r.status == RunRecord::Status::Failed;
  if (any_failed) {
    out << "\n## Failed runs\n\n";
    for (const auto& r : records)
      if (r.status == RunRecord::Status::Failed) out << "- `" << r.run->id << "`: " << r.message << "\n";
  }
  if (!plot_files.empty()) {
    out << "\n## Plots\n\n";
    for (const auto& p : plot_files) out << "![" << p << "](" << p << ")\n\n";
  }
  return out.str();
}

std::vector<std::string> write_sweep_plots(const SweepSpec& spec, const std::vector<RunRecord>& records,
                                           const std::string& dir) {
  std::vector<std::string> files;
  auto axis_index = [&](const std::string& name) {
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      if (spec.axes[a].name == name) return a;
    fail("internal error: plot names no axis " + name);
  };
  for (std::size_t p = 0; p < spec.plots.size(); ++p) {
    const SweepPlot& plot = spec.plots[p];
    const std::size_t ax = axis_index(plot.x);
    const bool has_series = !plot.series.empty();
    const std::size_t as = has_series ? axis_index(plot.series) : 0;
    const std::size_t n_series = has_series ? spec.axes[as].values.size() : 1;
    // Runs of (x value, series value), pooled over the other axes, sequences and seeds.
    std::vector<std::vector<std::vector<const RunRecord*>>> groups(
        spec.axes[ax].values.size(), std::vector<std::vector<const RunRecord*>>(n_series));
    for (const auto& r : records) groups[r.run->cell[ax]][has_series ? r.run->cell[as] : 0].push_back(&r);
    cv::Mat panels[2];
    for (int which = 0; which < 2; ++which) {
      const bool rotation = which == 0;
      std::vector<chart::Series> series(n_series);
      for (std::size_t s = 0; s < n_series; ++s) {
        series[s].label = has_series ? plot.series + " = " + spec.axes[as].values[s].label : "";  // one series: no legend
        for (std::size_t x = 0; x < groups.size(); ++x) {
          const ErrorStats st = error_stats(errors_of(groups[x][s], rotation));
          series[s].y.push_back(st.n ? st.median : kNaN);
          series[s].y_low.push_back(st.n ? st.q25 : kNaN);
          series[s].y_high.push_back(st.n ? st.q75 : kNaN);
        }
      }
      // The median with the quartiles: a few failed registrations of a cell must not hide how the rest did.
      const std::string y_label = rotation ? "rotation error (deg), median + quartiles"
                                           : "translation error (mm), median + quartiles";
      const std::string title = plot.title + (rotation ? ": rotation" : ": translation");
      if (plot.type == "bar") {
        chart::BarChart c;
        c.title = title;
        c.y_label = y_label;
        for (const auto& v : spec.axes[ax].values) c.groups.push_back(v.label);
        c.series = series;
        c.log_y = plot.log_y;
        panels[which] = chart::draw(c);
      } else {
        chart::LineChart c;
        c.title = title;
        c.x_label = plot.x;
        c.y_label = y_label;
        for (std::size_t x = 0; x < spec.axes[ax].values.size(); ++x) {
          char* end = nullptr;
          const std::string& l = spec.axes[ax].values[x].label;
          double v = std::strtod(l.c_str(), &end);
          c.x.push_back(*end == '\0' && !l.empty() ? v : static_cast<double>(x + 1));
        }
        c.series = series;
        c.log_y = plot.log_y;
        panels[which] = chart::draw(c);
      }
    }
    cv::Mat both;
    cv::hconcat(panels[0], panels[1], both);
    const std::string safe = file_safe("plot" + std::to_string(p + 1) + "_" + plot.type + "_" + plot.x + ".png");
    write_image(join_path(dir, safe), both);
    files.push_back(safe);
  }
  return files;
}

}  // namespace c3reg
