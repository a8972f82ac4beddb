// generations.csv and frame_scores.csv, read back for the report, and the convergence chart (see the header).
#include "c3reg/report/result_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include "../text_fields.h"
#include "c3reg/chart.h"
#include "c3reg/error.h"

namespace c3reg::report {

namespace {

// Lines of a CSV whose first line is one of `headers` (checked), each with as many numbers as that header has
// columns: a file of an older layout is read as that layout, and on_row sees its shorter rows.
void read_csv(const std::string& path, const std::string& kind, const std::vector<std::string>& headers,
                     const std::function<void(int, const std::vector<double>&)>& on_row) {
  std::string first;
  {
    std::ifstream in(path);
    if (!in) throw Error("cannot open the " + kind + " " + path);
    std::getline(in, first);
    if (!first.empty() && first.back() == '\r') first.pop_back();
  }
  const auto found = std::find(headers.begin(), headers.end(), first);
  if (found == headers.end()) {
    std::string expected = "'" + headers.front() + "'";
    for (std::size_t i = 1; i < headers.size(); ++i) expected += " (or, older, '" + headers[i] + "')";
    throw Error(path + ":1: expected the header " + expected + ", found '" + first + "'");
  }
  const std::string& header = *found;
  const int count = 1 + static_cast<int>(std::count(header.begin(), header.end(), ','));
  // Rows are parsed here rather than by read_number_lines, which refuses inf and nan: a candidate that rendered no
  // edges scores inf, and frame_scores.csv writes it so (its frame is the one the report must show as suspect).
  read_number_lines(path, kind, count, header, on_row, [&](int line, const std::vector<std::string>& tokens) {
    if (line == 1) return true;
    if (static_cast<int>(tokens.size()) != count) return false;  // read_number_lines names the count
    std::vector<double> values(count);
    for (int k = 0; k < count; ++k) {
      char* end = nullptr;
      values[k] = std::strtod(tokens[k].c_str(), &end);
      if (tokens[k].empty() || end != tokens[k].c_str() + tokens[k].size()) return false;  // and a bad value
    }
    on_row(line, values);
    return true;
  });
}

int whole(double v, const std::string& path, int line, const char* what) {
  if (v != std::floor(v) || v < 0 || v > 1e12)
    throw Error(path + ":" + std::to_string(line) + ": " + what + " must be a whole number >= 0");
  return static_cast<int>(v);
}

}  // namespace

std::vector<GenerationRow> read_generations_csv(const std::string& path) {
  const std::string header = "stage,generation,evaluations,best_loss,mean_loss,sigma,d_alpha_rad,d_beta_rad,"
                             "d_gamma_rad,d_tx_mm,d_ty_mm,d_tz_mm";
  std::vector<GenerationRow> rows;
  read_csv(path, "generations table", {header}, [&](int line, const std::vector<double>& v) {
    GenerationRow r;
    r.stage = whole(v[0], path, line, "stage");
    r.generation = whole(v[1], path, line, "generation");
    r.evaluations = whole(v[2], path, line, "evaluations");
    r.best_loss = v[3];
    r.mean_loss = v[4];
    if (r.stage < 1) throw Error(path + ":" + std::to_string(line) + ": stage must be >= 1");
    rows.push_back(r);
  });
  return rows;
}

FrameScores read_frame_scores_csv(const std::string& path) {
  // Results written before the per-frame probes have only the first four columns; a report still reads them.
  FrameScores s;
  read_csv(path, "frame scores table", {kFrameScoresHeader, "frame,loss,is_keyframe,suspect"},
           [&](int line, const std::vector<double>& v) {
             s.frames.push_back(whole(v[0], path, line, "frame"));
             s.loss.push_back(v[1]);
             s.is_keyframe.push_back(whole(v[2], path, line, "is_keyframe") != 0);
             s.suspect.push_back(whole(v[3], path, line, "suspect") != 0);
             if (v.size() == 4) return;
             FrameOwnMinimum m;
             for (int a = 0; a < 6; ++a) m.shift[a] = v[4 + a];
             m.drop = v[10];
             s.own_minimum.push_back(m);
           });
  return s;
}

cv::Mat convergence_chart(const std::vector<GenerationRow>& rows, const std::string& loss_name) {
  chart::LineChart c;
  c.title = "Convergence: best " + loss_name + " loss so far, per stage (each at its own image scale)";
  c.x_label = "loss evaluations, summed over the stages (count)";
  c.y_label = "best loss (dimensionless)";
  // x of each row: evaluations since the first stage began. Within a stage a row's count grows; a smaller count
  // is a re-run (a recentre or a restart) that counts from 0 again.
  std::map<int, int> series_of_stage;
  long total = 0, previous = 0;
  int previous_stage = -1;
  for (const auto& r : rows) {
    if (r.stage != previous_stage || r.evaluations < previous) previous = 0;
    total += r.evaluations - previous;
    previous = r.evaluations;
    previous_stage = r.stage;
    c.x.push_back(static_cast<double>(total));
    if (!series_of_stage.count(r.stage)) {
      series_of_stage[r.stage] = static_cast<int>(c.series.size());
      c.series.push_back({"stage " + std::to_string(r.stage), {}, {}, {}});
    }
  }
  for (auto& s : c.series) s.y.assign(rows.size(), std::nan(""));
  for (std::size_t i = 0; i < rows.size(); ++i) c.series[series_of_stage[rows[i].stage]].y[i] = rows[i].best_loss;
  // A generation that spent no evaluation would repeat an x; chart::LineChart needs increasing x.
  for (std::size_t i = 1; i < c.x.size(); ++i)
    if (c.x[i] <= c.x[i - 1]) throw Error("generations.csv: row " + std::to_string(i + 2) + " adds no evaluation");
  return chart::draw(c, 960, 480);
}

}  // namespace c3reg::report
