// One declaration per setting of a framework config section: its key, the member of the settings struct it fills,
// its range and its documentation. The section's schema (the ParamSpecs a config is checked against and
// `c3reg plugins` lists) and the code that fills the struct both come from that one declaration, and the default
// is the struct's own member initializer, so code that builds a struct and a config that leaves a key out cannot
// disagree (EdgeSettings::sigma_px was once 2.0 in code and 3.0 in the schema).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "c3reg/params.h"

namespace c3reg {

template <class Settings>
struct SettingBinding {
  ParamSpec spec;
  std::function<void(const Params&, Settings*)> fill;  // validated params -> the member, in the member's type
};

template <class Settings>
using SettingBindings = std::vector<SettingBinding<Settings>>;

template <class S>
SettingBinding<S> bind_double(double S::*member, const std::string& key, double min, double max, std::string unit,
                              std::string doc) {
  return {ParamSpec::Double(key, S{}.*member, min, max, std::move(unit), std::move(doc)),
          [member, key](const Params& p, S* s) { s->*member = p.get_double(key); }};
}

template <class S>
SettingBinding<S> bind_int(int S::*member, const std::string& key, long min, long max, std::string doc) {
  return {ParamSpec::Int(key, S{}.*member, min, max, std::move(doc)),
          [member, key](const Params& p, S* s) { s->*member = static_cast<int>(p.get_int(key)); }};
}

template <class S>
SettingBinding<S> bind_bool(bool S::*member, const std::string& key, std::string doc) {
  return {ParamSpec::Bool(key, S{}.*member, std::move(doc)),
          [member, key](const Params& p, S* s) { s->*member = p.get_bool(key); }};
}

template <class S>
SettingBinding<S> bind_string(std::string S::*member, const std::string& key, std::string doc) {
  return {ParamSpec::String(key, S{}.*member, std::move(doc)),
          [member, key](const Params& p, S* s) { s->*member = p.get_string(key); }};
}

template <class S>
SettingBinding<S> bind_choice(std::string S::*member, const std::string& key, std::vector<std::string> choices,
                              std::string doc) {
  return {ParamSpec::Choice(key, S{}.*member, std::move(choices), std::move(doc)),
          [member, key](const Params& p, S* s) { s->*member = p.get_string(key); }};
}

// A list's default is given as config text: it may be computed elsewhere (registration.scales comes from the stage
// schedule, stage_schedule.h), and the struct then holds no list of its own until filled.
template <class S>
SettingBinding<S> bind_doubles(std::vector<double> S::*member, const std::string& key, std::string default_text,
                               int size, std::string unit, std::string doc) {
  return {ParamSpec::DoubleList(key, std::move(default_text), size, std::move(unit), std::move(doc)),
          [member, key](const Params& p, S* s) { s->*member = p.get_doubles(key); }};
}

template <class S>
std::vector<ParamSpec> binding_specs(const SettingBindings<S>& bindings) {
  std::vector<ParamSpec> specs;
  for (const auto& b : bindings) specs.push_back(b.spec);
  return specs;
}

// Fills every bound member of *settings from params validated against binding_specs(bindings).
template <class S>
void fill_settings(const Params& params, const SettingBindings<S>& bindings, S* settings) {
  for (const auto& b : bindings) b.fill(params, settings);
}

}  // namespace c3reg
