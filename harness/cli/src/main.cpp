// shadecheck: the command line. Each subcommand is a file of cli/src (commands.h); this only
// dispatches.
//   shadecheck run [PATH...] [--filter GLOB] [--out DIR] [--target rgba8|rgba32f|all] [--backend osmesa|egl]
//   shadecheck cases [PATH...] [--markdown | --sensitivity]
//   shadecheck check VERT FRAG [--profile NAME|FILE] [--cases PATH...] [--filter GLOB] [--backend egl|osmesa]
//   shadecheck grade --assignment FILE --check
//   shadecheck grade --assignment FILE SUBMISSION... [--out DIR] | --gradescope [SUBMISSION]
//   shadecheck run ... --shard K/N;  shadecheck merge --out FILE RESULTS...
//   shadecheck run ... [--baseline FILE] [--flakes FILE] [--history DB | --no-history] [--label TEXT]
//   shadecheck history [CASE] [--history DB] [--last N] [--record RESULTS...] [--keep N]
//   shadecheck diff RUN_A [RUN_B] [--history DB] [--factor F] [--all] [--fail-on-drift] [--json FILE]
//   shadecheck bench accuracy [--cases DIR] [--out DIR] [--backend osmesa|egl]
// Exit codes: 0 all good, 1 some case failed (or a mutant was not caught), 2 bad input or environment.
#include <string>
#include <vector>

#include "commands.h"
#include "shadecheck/process.h"

int main(int argc, char** argv) {
  namespace cli = shadecheck::cli;
  shadecheck::keep_freed_memory();
  CLI::App app{"shadecheck: conformance harness for Phong lighting shaders"};
  app.set_version_flag("--version", std::string("shadecheck ") + SHADECHECK_VERSION);
  app.require_subcommand(1);
  const std::vector<cli::Command> commands = {cli::add_run(app),   cli::add_cases(app),   cli::add_bench(app),
                                              cli::add_grade(app), cli::add_merge(app),   cli::add_history(app),
                                              cli::add_diff(app),  cli::add_check(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  for (const cli::Command& c : commands)
    if (c.app->parsed()) return c.run();
  return 2;
}
