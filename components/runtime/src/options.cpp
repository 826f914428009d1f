#include "dynavoid/runtime/options.hpp"

#include <cstdlib>
#include <iostream>

namespace dynavoid::runtime {

namespace {
const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v && *v) ? v : nullptr;
}
}  // namespace

void add_common_options(CLI::App& app, CommonOptions& o) {
  if (const char* d = env("DYNAVOID_DOMAIN")) o.domain = std::atoi(d);
  if (const char* l = env("DYNAVOID_LOG_LEVEL")) o.log_level = l;
  if (const char* s = env("DYNAVOID_USE_SIM_TIME")) o.use_sim_time = std::string(s) == "1" || std::string(s) == "true";
  if (const char* p = env("DYNAVOID_DDS_PROFILE")) o.dds_profile = p;
  app.add_option("--config", o.config, "YAML configuration file (default: built-in defaults)");
  app.add_option("--domain", o.domain, "DDS domain id (default: $DYNAVOID_DOMAIN or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error|critical|off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--dds-profiles", o.dds_profiles,
                 "Fast DDS XML profiles file (default: $FASTRTPS_DEFAULT_PROFILES_FILE or the "
                 "installed config/dds/profiles.xml)");
  app.add_option("--dds-profile", o.dds_profile,
                 "participant profile in that file: default|loopback|udp|discovery_client");
  app.add_flag("--use-sim-time", o.use_sim_time,
               "follow the `clock` topic instead of the system clock");
  app.add_option("--set", o.sets, "override a parameter: key=value (repeatable)");
}

int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints help, 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << " (see --help)\n";
    return 2;
  }
  return -1;
}

}  // namespace dynavoid::runtime
