// The options of `srblab serve`, each declared once with CLI11 (serve_options.cc): its flag, its
// environment variable, its default (ServerOptions' own), its range or check, and its help
// line. `srblab serve --help`, the configuration table of docs/CONFIGURATION.md (`srblab
// config-table` prints it; a test compares the two) and the parsing all come from those
// declarations.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "srblab/cli/cli.h"

namespace srblab::server {

// The values the flags bind to, before they become a ServerOptions (durations in whole
// seconds); their initial values are ServerOptions' defaults.
struct ServeFlags {
  ServerOptions o;
  int queue = 0;
  int drain_timeout_s = 0, read_timeout_s = 0, write_timeout_s = 0;
  int header_timeout_s = 0, body_timeout_s = 0, keep_alive_timeout_s = 0;
  bool quiet = false;
  std::string durability = "strict";  // run_store.h Durability: "strict" or "relaxed"
  std::string test_hold_jobs{};       // test only: HoldJobsWhileFileExists(this file)

  ServeFlags();
  ServerOptions ToServerOptions() const;
};

// Declares every serve option on `app`, bound to `flags`.
void DeclareServeOptions(CLI::App& app, ServeFlags& flags);

// One row of the configuration table, as CLI11 holds the declaration.
struct OptionRow {
  std::string flag;          // "--port"
  std::string env;           // "SRBLAB_PORT"
  std::string default_text;  // "8080"; "" for none
  std::string check;         // "INT in [0 - 65535]"
  std::string help;
};
std::vector<OptionRow> ServeOptionRows();

// The table as Markdown (docs/CONFIGURATION.md between its generated-table markers).
std::string ServeOptionsMarkdown();

// `srblab serve --help`.
std::string ServeHelp();

}  // namespace srblab::server
