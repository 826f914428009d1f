// Command-line options every dynavoid binary shares (DESIGN.md 5), and config
// loading with --set overrides. No DDS here: usable by any app.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::runtime {

struct CommonOptions {
  std::string config;                    ///< --config FILE ("" = built-in defaults)
  int domain = 0;                        ///< --domain N, default DYNAVOID_DOMAIN or 0
  std::string log_level = "info";        ///< --log-level
  std::string dds_profiles;              ///< --dds-profiles FILE (XML)
  std::string dds_profile = "default";   ///< --dds-profile NAME
  bool use_sim_time = false;             ///< --use-sim-time or DYNAVOID_USE_SIM_TIME=1
  std::vector<std::string> sets;         ///< --set key=value (repeatable)
};

/// Adds the common options to app (reading DYNAVOID_DOMAIN, DYNAVOID_LOG_LEVEL,
/// DYNAVOID_USE_SIM_TIME, DYNAVOID_DDS_PROFILE for defaults).
void add_common_options(CLI::App& app, CommonOptions& o);

/// Parses argv; returns -1 to go on, else the exit code (0 after --help, 2 on bad
/// usage, with the reason on stderr).
int parse_command_line(CLI::App& app, int argc, char** argv);

/// Loads a params struct: the YAML file of o.config (or nothing: defaults), with
/// o.sets applied on top, read by `read`, unknown keys rejected, then validated.
/// Throws ConfigError naming file and key.
template <class P>
P load_params(const CommonOptions& o, const std::function<void(ParamReader&, P&)>& read,
              const std::function<Validation(const P&)>& validate) {
  YAML::Node root;
  const std::string file = o.config.empty() ? std::string("<defaults>") : o.config;
  if (!o.config.empty()) {
    ParamReader r0 = ParamReader::from_file(o.config);
    root = r0.node();
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& s : o.sets) apply_override(root, s);
  ParamReader r(root, file);
  P p;
  read(r, p);
  r.finish();
  throw_if_invalid(validate(p), file);
  return p;
}

}  // namespace dynavoid::runtime
