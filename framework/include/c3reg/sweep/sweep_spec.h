// A sweep: a grid of registrations for an ablation. SWEEP.yaml names the sequences (config files, or a synthetic
// set), overrides for every run (`set:`), axes whose values are crossed, and registration seeds; `quick:` is merged
// over the file for the --quick profile. Every run is one `c3reg register` of one sequence with its overrides.
//
//   name: table3_losses
//   sequences: {synth: {count: 10, frames: 200, trajectory: moderate, texture: heldout}}   # or a list of configs
//   set: {registration.scales: [0.125, 0.25]}
//   axes:
//     loss: [depth_l1, edge_product]                       # a config key and its values
//     synth.trajectory: [simple, moderate, complex]        # a field of the synthetic set
//     stages: [{label: cmaes, set: {optimizer: cmaes}}]    # labelled values, each a group of overrides
//   seeds: [1]
//   plots: [{type: bar, x: loss}]  |  [{type: line, x: keyframes.K, series: registration.domain}]
//   reference: {source: "...", cells: {edge_product: [0.159, 0.321]}}   # the paper's deg/mm beside ours
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "c3reg/synth/synth_set.h"

namespace c3reg {

struct AxisValue {
  std::string label;                                          // in folder names, runs.csv and plots
  std::vector<std::pair<std::string, std::string>> overrides;  // config key -> YAML text of the value
  std::vector<std::pair<std::string, std::string>> synth;      // synthetic-set field -> value
  std::string where;  // FILE:LINE of the value (of the axis, for a range A..B), for messages
};

struct SweepAxis {
  std::string name;  // as in SWEEP.yaml (a config key, synth.<field>, or a free name for labelled values)
  std::vector<AxisValue> values;
  std::string where;  // FILE:LINE of the axis, for messages
};

struct SweepPlot {
  std::string type;    // "bar" or "line"
  std::string x;       // axis along x (bar: the groups)
  std::string series;  // axis of the series (one bar or line per value); "" = one series
  std::string title;
  bool log_y = false;
};

struct SweepReference {
  std::string source;
  std::vector<std::pair<std::string, std::pair<double, double>>> cells;  // cell label -> (deg, mm)
};

struct SweepSpec {
  std::string path, dir, name, description;
  bool quick = false;
  YAML::Node resolved;  // the file after the quick profile was merged (recorded in sweep.yaml)
  std::vector<std::string> sequence_configs;  // given as a list (resolved against dir); empty when synthetic
  bool synthetic = false;
  synth::SynthSetSettings synth;
  std::vector<std::pair<std::string, std::string>> overrides;  // `set:` for every run
  std::map<std::string, std::string> override_where;           // `set:` key -> FILE:LINE of its value
  std::vector<SweepAxis> axes;
  std::vector<long> seeds;
  std::vector<SweepPlot> plots;
  SweepReference reference;
};

// Reads and checks SWEEP.yaml (Error naming FILE:LINE and what was expected: an unknown key, an empty axis, a bad
// value). Config keys are checked against the components later, by plan_sweep.
SweepSpec load_sweep_spec(const std::string& path, bool quick);

// One registration of the grid.
struct SweepRun {
  std::string id;                   // folder under runs/: <axis>=<label>/.../<sequence>-seed<seed>
  std::vector<std::size_t> cell;    // value index per axis
  std::string cell_label;           // "label, label" in axis order ("all" without axes)
  int sequence = 0;                 // index in its sequence list
  std::string sequence_name;        // e.g. seed101
  std::string sequence_config;      // config.yaml of the sequence
  long seed = 1;
  std::vector<std::string> overrides;  // "key=value" in order: set:, then each axis, then seed
};

// The synthetic set of a cell (the set's settings with the cell's synth.* values applied).
synth::SynthSetSettings cell_synth_settings(const SweepSpec& spec, const std::vector<std::size_t>& cell);
// Every cell × sequence × seed. sequence_configs(cell) gives a cell's sequence configs.
std::vector<SweepRun> expand_sweep(const SweepSpec& spec,
                                   const std::function<std::vector<std::string>(const std::vector<std::size_t>&)>&
                                       sequence_configs);
// A text fit for a file or folder name: letters, digits and . _ - stay, everything else becomes _.
std::string file_safe(const std::string& text);
// Label of a cell, as used in runs.csv, summary tables and reference cells.
std::string cell_label(const SweepSpec& spec, const std::vector<std::size_t>& cell);
// Every distinct cell, in grid order.
std::vector<std::vector<std::size_t>> sweep_cells(const SweepSpec& spec);

}  // namespace c3reg
